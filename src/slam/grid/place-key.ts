/**
 * Place recognition for the global loop-closure search (closures.ts), which uses it to choose
 * where in the segments not joined yet to look (around the most alike node: each such search
 * costs 0.05–0.35 s); the search itself still verifies. A node's view profile is the range to
 * the nearest wall in each of 72 directions, seen from the node's place in its submap's map
 * (ray-cast); a scan is compared with it at every turn. The map holds what the robot saw all
 * round that place, coming and going, so a 180° laser that comes back the other way still finds
 * it. Ring keys after Scan Context (Kim & Kim, IROS 2018: per ring of range, the share of
 * sectors holding a return), compared scan with scan, did that only for a laser that sees all
 * round: a 180° scan turned round holds the other half of the place.
 */

import type { FrozenGrid } from './frozen-grid.js';
import type { Submap } from './submap.js';

/** Of the nodes in `submaps`, the one `unlike` (say, a view distance) says is nearest, with its submap; null when they hold none. */
export function mostAlike(submaps: readonly Submap[], unlike: (submap: Submap, node: number) => number): { submap: Submap; node: number } | null {
  let best: { submap: Submap; node: number } | null = null;
  let bestDistance = Infinity;
  for (const submap of submaps) {
    for (const node of submap.nodes) {
      const d = unlike(submap, node);
      if (d < bestDistance) [best, bestDistance] = [{ submap, node }, d];
    }
  }
  return best;
}

/** Directions of a view profile (5° each). */
const VIEW_SECTORS = 72;
/** Walls beyond this range [m] do not enter a view. */
const VIEW_RANGE = 12;
/** Per-direction difference cap [m]: one chair more or less costs no more than this. */
const VIEW_CAP = 1;
/** A ray that runs this far [m] through cells the submap never saw ends unknown (half a cap). */
const VIEW_UNKNOWN_RUN = 0.5;
/** A frozen cell at or above this byte (probability 0.55: one hit in a sparse log reads 0.59) is a wall for a view. */
const VIEW_WALL_BYTE = 1 + Math.round(0.55 * 254);

/** Sector of a direction in [−π, π), in 0..VIEW_SECTORS−1. */
const viewSector = (a: number): number => Math.min(VIEW_SECTORS - 1, Math.max(0, Math.floor(((a + Math.PI) / (2 * Math.PI)) * VIEW_SECTORS)));

/**
 * The view from (x, y) in a finished submap's frame: per direction the range to the first wall
 * cell, Infinity when none within VIEW_RANGE, NaN when the ray leaves what the submap saw.
 */
export function viewProfile(grid: FrozenGrid, x: number, y: number): Float32Array {
  const out = new Float32Array(VIEW_SECTORS);
  const step = grid.resolution / 2;
  for (let s = 0; s < VIEW_SECTORS; s++) {
    const a = ((s + 0.5) / VIEW_SECTORS) * 2 * Math.PI - Math.PI;
    const c = Math.cos(a), sn = Math.sin(a);
    let value = Infinity;
    let unknown = 0;
    for (let r = step; r <= VIEW_RANGE; r += step) {
      const ix = Math.floor((x + c * r - grid.originX) / grid.resolution);
      const iy = Math.floor((y + sn * r - grid.originY) / grid.resolution);
      const v = ix >= 0 && iy >= 0 && ix < grid.width && iy < grid.height ? grid.data[iy * grid.width + ix]! : 0;
      if (v >= VIEW_WALL_BYTE) {
        value = r;
        break;
      }
      unknown = v === 0 ? unknown + step : 0;
      if (unknown > VIEW_UNKNOWN_RUN) {
        value = NaN;
        break;
      }
    }
    out[s] = value;
  }
  return out;
}

/** A scan's own profile (points in the robot frame, packed): nearest return per direction, NaN where none, Infinity beyond VIEW_RANGE. */
export function scanProfile(points: Float64Array): Float32Array {
  const out = new Float32Array(VIEW_SECTORS).fill(NaN);
  for (let k = 0; k + 1 < points.length; k += 2) {
    const x = points[k]!, y = points[k + 1]!;
    const r = Math.hypot(x, y);
    const s = viewSector(Math.atan2(y, x));
    const v = r > VIEW_RANGE ? Infinity : r;
    if (!(out[s]! <= v)) out[s] = v;
  }
  return out;
}

/** One direction's cost [m]: capped difference; unknown in the view costs half a cap; both beyond reach cost nothing. */
function directionCost(q: number, v: number): number {
  if (Number.isNaN(v)) return VIEW_CAP / 2;
  if (q === Infinity || v === Infinity) return Math.min(q, v) > VIEW_RANGE - VIEW_CAP ? 0 : VIEW_CAP;
  return Math.min(VIEW_CAP, Math.abs(q - v));
}

/**
 * How unlike a scan's profile is a view [m per direction, 0 = the same], at the best turn, and
 * that turn (the scan's heading in the view's frame, rad). Directions the scan has no return in
 * do not count; Infinity when it has none.
 */
export function viewDistance(scan: Float32Array, view: Float32Array): { cost: number; heading: number } {
  let best = Infinity;
  let bestShift = 0;
  for (let shift = 0; shift < VIEW_SECTORS; shift++) {
    let sum = 0;
    let n = 0;
    for (let i = 0; i < VIEW_SECTORS; i++) {
      const q = scan[i]!;
      if (Number.isNaN(q)) continue;
      sum += directionCost(q, view[(i + shift) % VIEW_SECTORS]!);
      n++;
    }
    if (n > 0 && sum / n < best) [best, bestShift] = [sum / n, shift];
  }
  return { cost: best, heading: (bestShift * 2 * Math.PI) / VIEW_SECTORS };
}
