import { COLORS, type DrawContext, type Layer2D, setScreenTransform } from './draw-context.js';

/** Grid lines closer than this [px] would grey the view out. */
export const MIN_GRID_SPACING_PX = 12;
/** Grid steps [m] in 1-2-5 order, 5 cm to 100 m. */
const GRID_STEPS_M = [0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100];
/** Every 5th line is darker, so distances can be counted in fives at a glance. */
const MAJOR_EVERY = 5;

/** Picks a grid step that keeps lines ≥ MIN_GRID_SPACING_PX apart (the largest step when zoomed far out). */
export function gridStep(scalePxPerM: number): number {
  for (const s of GRID_STEPS_M) if (s * scalePxPerM >= MIN_GRID_SPACING_PX) return s;
  return GRID_STEPS_M[GRID_STEPS_M.length - 1]!;
}

/** The metric grid behind everything, with a major line every MAJOR_EVERY steps. */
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
      const st = major ? step * MAJOR_EVERY : step;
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
