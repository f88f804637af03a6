import { COLORS, type DrawContext, type Layer2D, setScreenTransform } from './draw-context.js';

/** Picks a grid step that keeps lines ≥ 12 px apart: 5 cm … 50 m in 1-2-5 steps. */
export function gridStep(scalePxPerM: number): number {
  const steps = [0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50];
  for (const s of steps) if (s * scalePxPerM >= 12) return s;
  return 100;
}

/** The metric grid behind everything, with a major line every 5 steps. */
export const backgroundGridLayer: Layer2D = {
  id: 'grid-lines',
  label: 'Grid',
  defaultOn: true,
  draw(dc: DrawContext) {
    const { ctx, view } = dc;
    setScreenTransform(dc);
    const step = gridStep(view.scale);
    const v = view.visible();
    ctx.lineWidth = 1;
    for (const major of [false, true]) {
      ctx.beginPath();
      ctx.strokeStyle = major ? COLORS.gridMajor : COLORS.grid;
      const st = major ? step * 5 : step;
      for (let x = Math.ceil(v.minX / st) * st; x <= v.maxX; x += st) {
        const sx = Math.round(view.toScreen(x, 0).x) + 0.5;
        ctx.moveTo(sx, 0);
        ctx.lineTo(sx, view.height);
      }
      for (let y = Math.ceil(v.minY / st) * st; y <= v.maxY; y += st) {
        const sy = Math.round(view.toScreen(0, y).y) + 0.5;
        ctx.moveTo(0, sy);
        ctx.lineTo(view.width, sy);
      }
      ctx.stroke();
    }
  },
};
