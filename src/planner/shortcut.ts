/**
 * Path shortcutting ("string pulling") of a grid path into an any-angle polyline: from
 * each waypoint, go straight to the farthest later cell of the path that is in line of
 * sight. A shortcut is taken only if it costs no more than the stretch of grid path it
 * replaces (so it neither hugs walls nor dives into unknown space the search avoided) and
 * never comes closer to an obstacle than that stretch did, up to `preferredClearance`.
 */
import type { Point2 } from '../core/pose.js';
import type { CostMap } from './inflation.js';
import { cellCentre } from './planning-grid.js';

/** Integral of the cost factor along the straight segment a→b [m], Infinity if blocked or too close. */
export function segmentCost(cm: CostMap, a: Point2, b: Point2, minClearance: number): number {
  const g = cm.grid;
  const len = Math.hypot(b.x - a.x, b.y - a.y);
  const steps = Math.max(1, Math.ceil(len / (g.resolution * 0.5)));
  const ds = len / steps;
  let total = 0;
  for (let s = 0; s <= steps; s++) {
    const t = s / steps;
    const x = a.x + (b.x - a.x) * t;
    const y = a.y + (b.y - a.y) * t;
    const cx = Math.floor((x - g.originX) / g.resolution);
    const cy = Math.floor((y - g.originY) / g.resolution);
    if (cx < 0 || cy < 0 || cx >= g.width || cy >= g.height) return Infinity;
    const i = cy * g.width + cx;
    const k = cm.cost[i]!;
    if (k === Infinity || cm.clearance[i]! < minClearance) return Infinity;
    total += (s === 0 || s === steps ? 0.5 : 1) * k * ds;
  }
  return total;
}

/** Cost factor a blocked cell of the grid path counts for: more than any free stretch, but finite. */
const BLOCKED_FACTOR = 1e6;

export function shortcutPath(cm: CostMap, cells: readonly number[], preferredClearance: number): Point2[] {
  const g = cm.grid;
  if (cells.length === 0) return [];
  const pts = cells.map((c) => cellCentre(g, c));
  if (pts.length <= 2) return pts;
  // Prefix cost and running clearance along the grid path. A blocked cell on the path (a start
  // or goal inside the inflation: the search may leave or enter it) costs BLOCKED_FACTOR, not
  // Infinity: with Infinity every stretch from the start cost Infinity, and any shortcut from it,
  // through walls too, cost "no more" (and stretches after it cost NaN).
  const factor = (cell: number): number => Math.min(cm.cost[cell]!, BLOCKED_FACTOR);
  const prefix = new Float64Array(pts.length);
  for (let k = 1; k < pts.length; k++) {
    const a = pts[k - 1]!;
    const b = pts[k]!;
    const step = Math.hypot(b.x - a.x, b.y - a.y);
    prefix[k] = prefix[k - 1]! + step * 0.5 * (factor(cells[k - 1]!) + factor(cells[k]!));
  }
  const out: Point2[] = [pts[0]!];
  let i = 0;
  while (i < pts.length - 1) {
    let best = i + 1;
    let minClear = Math.min(cm.clearance[cells[i]!]!, cm.clearance[cells[i + 1]!]!);
    for (let j = i + 2; j < pts.length; j++) {
      minClear = Math.min(minClear, cm.clearance[cells[j]!]!);
      const need = Math.min(preferredClearance, minClear);
      const c = segmentCost(cm, pts[i]!, pts[j]!, need - 1e-6);
      // A small tolerance: the straight line samples cells differently from the grid path.
      if (c !== Infinity && c <= (prefix[j]! - prefix[i]!) * 1.0001 + 1e-9) best = j;
      else if (c === Infinity) break;
    }
    out.push(pts[best]!);
    i = best;
  }
  return out;
}

export function pathLength(path: readonly Point2[]): number {
  let L = 0;
  for (let k = 1; k < path.length; k++) L += Math.hypot(path[k]!.x - path[k - 1]!.x, path[k]!.y - path[k - 1]!.y);
  return L;
}
