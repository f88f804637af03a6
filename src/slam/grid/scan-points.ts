/**
 * Turning a Scan into what the grid engine works with: hit points, clear-only rays, and a
 * thinned point set for matching. Robot frame, packed [x0, y0, x1, y1, …] in metres.
 */
import type { Scan } from '../../core/types.js';

export interface PreparedScan {
  /** End points of beams with a return inside [rangeMin, maxRange]. */
  hits: Float64Array;
  /** End points (at clearDistance) of beams without a usable return: they only clear. */
  clears: Float64Array;
  /** Hits thinned along the scan for matching (at most `matchPoints`). */
  match: Float64Array;
}

/**
 * A beam counts as "no return" when NaN, non-finite, ≥ rangeMax (CARMEN's 80 m), or beyond
 * maxRange; readings below rangeMin are the sensor's own housing and are dropped.
 */
export function prepareScan(scan: Scan, maxRange: number, clearDistance: number, matchPoints: number): PreparedScan {
  const n = scan.ranges.length;
  const hits = new Float64Array(2 * n);
  const clears = new Float64Array(2 * n);
  let h = 0;
  let c = 0;
  const hitMax = Math.min(maxRange, scan.rangeMax > 0 ? scan.rangeMax : Infinity);
  const rMin = Math.max(0, scan.rangeMin);
  for (let i = 0; i < n; i++) {
    const r = scan.ranges[i]!;
    const a = scan.angleMin + i * scan.angleIncrement;
    if (Number.isFinite(r) && r >= rMin && r < hitMax) {
      hits[h++] = r * Math.cos(a);
      hits[h++] = r * Math.sin(a);
    } else if (clearDistance > 0 && !(Number.isFinite(r) && r < rMin)) {
      // No return (or a return too far to trust): free space up to clearDistance, or to the reading
      // if nearer. A lone dropout between beams that hit something must not clear through that
      // wall: then it clears only to just short of its nearest neighbours' returns.
      let d = Number.isFinite(r) && r > rMin ? Math.min(r, clearDistance) : clearDistance;
      const near = neighbourRange(scan.ranges, i, rMin, hitMax);
      if (near < Infinity) d = Math.min(d, DROPOUT_CLEAR_SHARE * near);
      clears[c++] = d * Math.cos(a);
      clears[c++] = d * Math.sin(a);
    }
  }
  const hitArr = hits.slice(0, h);
  return { hits: hitArr, clears: clears.slice(0, c), match: thinPoints(hitArr, matchPoints) };
}

/** A dropout next to returns clears this share of their range (stays off the wall they hit). */
const DROPOUT_CLEAR_SHARE = 0.9;
/** How many beams either side are looked at for a dropout's neighbours. */
const DROPOUT_NEIGHBOURS = 2;

/** Smallest valid range among the beams within DROPOUT_NEIGHBOURS of i (Infinity if none). */
function neighbourRange(ranges: Float32Array, i: number, rMin: number, rMax: number): number {
  let best = Infinity;
  for (let k = -DROPOUT_NEIGHBOURS; k <= DROPOUT_NEIGHBOURS; k++) {
    if (k === 0) continue;
    const r = ranges[(i + k + ranges.length) % ranges.length]!;
    if (Number.isFinite(r) && r >= rMin && r < rMax && r < best) best = r;
  }
  return best;
}

/** Thinning starts at this spacing [m] (under half a 5 cm cell) and grows by THIN_GROWTH per try. */
const THIN_START_SPACING = 0.02;
const THIN_GROWTH = 1.3;
/** After this many tries (spacing ≈ 2.9 m) a uniform stride takes over. */
const THIN_TRIES = 20;

/**
 * Keeps a point only if it is at least `spacing` from the last kept one, growing the spacing
 * until at most maxPoints remain (an along-scan version of Cartographer's adaptive voxel
 * filter: dense near walls close by, so near and far structure weigh alike).
 */
export function thinPoints(pts: Float64Array, maxPoints: number): Float64Array {
  const n = pts.length >> 1;
  if (n <= maxPoints) return pts.slice();
  let spacing = THIN_START_SPACING;
  for (let iter = 0; iter < THIN_TRIES; iter++) {
    const out = thinOnce(pts, spacing);
    if (out.length >> 1 <= maxPoints) return out;
    spacing *= THIN_GROWTH;
  }
  // Fall back to a uniform stride.
  const stride = Math.ceil(n / maxPoints);
  const out = new Float64Array(2 * Math.ceil(n / stride));
  let k = 0;
  for (let i = 0; i < n; i += stride) {
    out[k++] = pts[2 * i]!;
    out[k++] = pts[2 * i + 1]!;
  }
  return out.slice(0, k);
}

function thinOnce(pts: Float64Array, spacing: number): Float64Array {
  const n = pts.length >> 1;
  const out = new Float64Array(pts.length);
  let k = 0;
  let lx = Infinity;
  let ly = Infinity;
  const s2 = spacing * spacing;
  for (let i = 0; i < n; i++) {
    const x = pts[2 * i]!;
    const y = pts[2 * i + 1]!;
    const dx = x - lx;
    const dy = y - ly;
    if (dx * dx + dy * dy >= s2) {
      out[k++] = x;
      out[k++] = y;
      lx = x;
      ly = y;
    }
  }
  return out.slice(0, k);
}

/** Every k-th point so that at most maxPoints remain. */
export function subsample(pts: Float64Array, maxPoints: number): Float64Array {
  const n = pts.length >> 1;
  if (n <= maxPoints) return pts;
  const out = new Float64Array(2 * maxPoints);
  for (let j = 0; j < maxPoints; j++) {
    const i = Math.floor((j * n) / maxPoints);
    out[2 * j] = pts[2 * i]!;
    out[2 * j + 1] = pts[2 * i + 1]!;
  }
  return out;
}
