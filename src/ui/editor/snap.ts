import type { Point2 } from '../../core/pose.js';

/** How a drawn point is snapped, in priority order: wall ends, then axis (Shift), then grid. */
export interface SnapOptions {
  /** Grid step [m]; 0 = no grid snapping. */
  gridM: number;
  /** Wall end points to snap to, packed walls [x1, y1, x2, y2]. */
  walls: readonly (readonly [number, number, number, number])[];
  /** Extra points to snap to (e.g. the polyline being drawn). */
  points?: readonly Point2[];
  /** Snap radius for end points, in world units [m] (the caller converts from pixels). */
  endRadiusM: number;
  /** Shift held: align with `anchor` horizontally or vertically. */
  axisLock: boolean;
  /** The previous point of the wall being drawn, for axis alignment. */
  anchor?: Point2;
}

export type SnapKind = 'end' | 'axis' | 'grid' | 'none';

export interface SnapResult {
  point: Point2;
  kind: SnapKind;
}

/** Grid steps offered in the UI [m] (5, 10, 50 cm). */
export const GRID_STEPS_M = [0.05, 0.1, 0.5] as const;

export function snapToGrid(v: number, step: number): number {
  if (!(step > 0)) return v;
  // Rounding through the step count and back avoids 0.30000000000000004-style drift.
  return Number((Math.round(v / step) * step).toFixed(6));
}

function nearestEnd(p: Point2, opts: SnapOptions): Point2 | null {
  let best: Point2 | null = null;
  let bestD = opts.endRadiusM;
  const consider = (x: number, y: number): void => {
    const d = Math.hypot(x - p.x, y - p.y);
    if (d <= bestD) {
      bestD = d;
      best = { x, y };
    }
  };
  for (const w of opts.walls) {
    consider(w[0], w[1]);
    consider(w[2], w[3]);
  }
  for (const q of opts.points ?? []) consider(q.x, q.y);
  return best;
}

export function snapPoint(raw: Point2, opts: SnapOptions): SnapResult {
  const end = nearestEnd(raw, opts);
  if (end) return { point: end, kind: 'end' };
  let p = { x: raw.x, y: raw.y };
  let kind: SnapKind = 'none';
  if (opts.gridM > 0) {
    p = { x: snapToGrid(p.x, opts.gridM), y: snapToGrid(p.y, opts.gridM) };
    kind = 'grid';
  }
  if (opts.axisLock && opts.anchor) {
    const a = opts.anchor;
    if (Math.abs(raw.x - a.x) >= Math.abs(raw.y - a.y)) p = { x: p.x, y: a.y };
    else p = { x: a.x, y: p.y };
    kind = 'axis';
  }
  return { point: p, kind };
}
