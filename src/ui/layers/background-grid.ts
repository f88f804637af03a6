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

/**
 * The grid lines' positions k·step [m] from `min` to `max`, counted by a bounded index: an
 * added step stops advancing far from the origin (at 1e19 m, 1e19 + 100 === 1e19) and would
 * freeze the tab. At most `maxLines` (none when the view holds more: they would merge anyway).
 */
export function gridLines(min: number, max: number, step: number, maxLines: number): number[] {
  const k0 = Math.ceil(min / step);
  const n = Math.floor(max / step) - k0 + 1;
  if (!Number.isFinite(n) || n > maxLines) return [];
  // Counted by i, not by k: far out, k + 1 === k too.
  const out: number[] = [];
  for (let i = 0; i < n; i++) out.push((k0 + i) * step);
  return out;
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
      // Lines are ≥ MIN_GRID_SPACING_PX apart, so a canvas holds at most this many (plus the ends).
      const most = Math.ceil(Math.max(view.width, view.height) / MIN_GRID_SPACING_PX) + 2;
      for (const x of gridLines(v.minX, v.maxX, st, most)) {
        const sx = Math.round(view.toScreen(x, 0).x) + 0.5;
        ctx.moveTo(sx, 0);
        ctx.lineTo(sx, view.height);
      }
      for (const y of gridLines(v.minY, v.maxY, st, most)) {
        const sy = Math.round(view.toScreen(0, y).y) + 0.5;
        ctx.moveTo(0, sy);
        ctx.lineTo(view.width, sy);
      }
      ctx.stroke();
    }
  },
};
