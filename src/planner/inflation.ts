/**
 * Obstacle inflation: the clearance of every planning cell (distance from its centre to the
 * nearest obstacle point) and the traversal cost derived from it. A cell whose clearance is
 * below the robot radius plus a margin is blocked; a band beyond it costs more, so paths keep
 * off walls when there is room; unknown cells are passable at a premium so the robot explores
 * but prefers what it has seen.
 *
 * Clearance is exact to the obstacle points: the exact Euclidean distance transform
 * (src/core/distance-transform.ts) gives the distance to the nearest occupied cell's centre,
 * which is exact where an obstacle stands for its cell centre (the SLAM map); near cells that
 * hold measured points (the latest scans' returns, PlanningGrid.points) it is corrected by a
 * search of the points around, so a gap between two measured wall ends keeps its width.
 */
import { distanceTransform } from '../core/distance-transform.js';
import { OCCUPIED, UNKNOWN, type PlanningGrid } from './planning-grid.js';

export interface InflationOptions {
  /** Clearance below which a cell is blocked [m]: robot body radius + safety margin. */
  blockedRadius: number;
  /** Clearance up to which the proximity cost applies [m]. */
  costRadius: number;
  /** Extra cost factor at the blocked edge, falling quadratically to 0 at costRadius. */
  proximityWeight: number;
  /** Extra cost factor of an unknown cell (0 = as cheap as free space). */
  unknownPenalty: number;
  /**
   * Optional relaxation for looking at possible passages: a cell below blockedRadius but
   * with at least `radius` of clearance is passable at `penalty` extra cost unless `settled(i)`
   * says it has been looked at closely already (then blockedRadius holds).
   */
  relaxed?: { radius: number; penalty: number; settled: (cell: number) => boolean };
}

export interface CostMap {
  grid: PlanningGrid;
  /** Clearance [m] of each cell centre to the nearest obstacle point (0 in occupied cells). */
  clearance: Float32Array;
  /** Traversal cost factor per cell (≥ 1), or Infinity when blocked. */
  cost: Float32Array;
  /** 1 where the cell is passable only through `relaxed` (below blockedRadius). */
  relaxed: Uint8Array;
  options: InflationOptions;
}

/** Clearances below this [m] are exact to measured points; above, within half a cell diagonal. Every decision that needs centimetres (blocked, tight, narrow) lies below it. */
const EXACT_BELOW = 0.25;
/** A point lies within half a cell diagonal of its cell's centre [cells]. */
const HALF_DIAGONAL = Math.SQRT1_2;

function seedsWhere(grid: PlanningGrid, test: (i: number) => boolean): Uint8Array {
  const n = grid.width * grid.height;
  const seeds = new Uint8Array(n);
  for (let i = 0; i < n; i++) seeds[i] = test(i) ? 1 : 0;
  return seeds;
}

/** Distance of every cell centre to the nearest obstacle point [m] (0 in occupied cells). */
export function clearanceField(grid: PlanningGrid): Float32Array {
  const { width: W, height: H, resolution: res, state, points } = grid;
  const n = W * H;
  const all = distanceTransform(seedsWhere(grid, (i) => state[i] === OCCUPIED), W, H);
  const clearance = new Float32Array(n);
  for (let i = 0; i < n; i++) clearance[i] = state[i] === OCCUPIED ? 0 : all[i]! * res;
  if (points.size === 0) return clearance;
  // Near cells holding measured points: the exact distance to those points, or to the nearest
  // centre of the other occupied cells, whichever is less (the latter from a distance
  // transform of the window around the points only: it is read only below EXACT_BELOW).
  const k = Math.ceil(EXACT_BELOW / res + HALF_DIAGONAL);
  const win = windowAround(grid, 2 * k);
  const ww = win.x1 - win.x0 + 1;
  const wh = win.y1 - win.y0 + 1;
  const sub = new Uint8Array(ww * wh);
  for (let y = 0; y < wh; y++) {
    for (let x = 0; x < ww; x++) {
      const i = (win.y0 + y) * W + win.x0 + x;
      sub[y * ww + x] = state[i] === OCCUPIED && !points.has(i) ? 1 : 0;
    }
  }
  const centres = distanceTransform(sub, ww, wh);
  const best2 = new Float32Array(ww * wh).fill(Infinity);
  for (const [j, pts] of points) {
    const jx = j % W;
    const jy = (j - jx) / W;
    const own = distinctPoints(pts);
    for (let cy = Math.max(0, jy - k); cy <= Math.min(H - 1, jy + k); cy++) {
      const py = grid.originY + (cy + 0.5) * res;
      for (let cx = Math.max(0, jx - k); cx <= Math.min(W - 1, jx + k); cx++) {
        if ((cx - jx) * (cx - jx) + (cy - jy) * (cy - jy) > k * k || state[cy * W + cx] === OCCUPIED) continue;
        const w = (cy - win.y0) * ww + cx - win.x0;
        const px = grid.originX + (cx + 0.5) * res;
        let b = best2[w]!;
        for (let m = 0; m < own.length; m += 2) {
          const dx = own[m]! - px;
          const dy = own[m + 1]! - py;
          const d2 = dx * dx + dy * dy;
          if (d2 < b) b = d2;
        }
        best2[w] = b;
      }
    }
  }
  for (let y = 0; y < wh; y++) {
    for (let x = 0; x < ww; x++) {
      const w = y * ww + x;
      if (best2[w] === Infinity) continue;
      const c = Math.min(centres[w]! * res, Math.sqrt(best2[w]!));
      if (c < EXACT_BELOW) clearance[(win.y0 + y) * W + win.x0 + x] = c;
    }
  }
  return clearance;
}

/** The bounding box of the cells holding points, grown by `grow` cells and clipped to the grid. */
function windowAround(grid: PlanningGrid, grow: number): { x0: number; y0: number; x1: number; y1: number } {
  const W = grid.width;
  let x0 = W;
  let y0 = grid.height;
  let x1 = -1;
  let y1 = -1;
  for (const i of grid.points.keys()) {
    const x = i % W;
    const y = (i - x) / W;
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
  }
  return { x0: Math.max(0, x0 - grow), y0: Math.max(0, y0 - grow), x1: Math.min(W - 1, x1 + grow), y1: Math.min(grid.height - 1, y1 + grow) };
}

/** A cell's kept points without repeats. */
function distinctPoints(pts: readonly number[]): number[] {
  const out: number[] = [];
  for (let m = 0; m < pts.length; m += 2) {
    let dup = false;
    for (let q = 0; q < out.length && !dup; q += 2) dup = out[q] === pts[m] && out[q + 1] === pts[m + 1];
    if (!dup) out.push(pts[m]!, pts[m + 1]!);
  }
  return out;
}

export function inflate(grid: PlanningGrid, options: InflationOptions, clearance: Float32Array = clearanceField(grid)): CostMap {
  const n = grid.width * grid.height;
  const cost = new Float32Array(n);
  const relaxed = new Uint8Array(n);
  const band = Math.max(1e-9, options.costRadius - options.blockedRadius);
  const rx = options.relaxed;
  for (let i = 0; i < n; i++) {
    const c = clearance[i]!;
    if (grid.state[i] === OCCUPIED) {
      cost[i] = Infinity;
      continue;
    }
    let k = 1;
    if (c < options.blockedRadius) {
      if (!rx || c < rx.radius || rx.settled(i)) {
        cost[i] = Infinity;
        continue;
      }
      relaxed[i] = 1;
      k += rx.penalty;
    }
    if (c < options.costRadius) {
      const t = Math.min(1, (options.costRadius - c) / band);
      k += options.proximityWeight * t * t;
    }
    if (grid.state[i] === UNKNOWN) k += options.unknownPenalty;
    cost[i] = k;
  }
  return { grid, clearance, cost, relaxed, options };
}
