/**
 * Point-to-line ICP of one scan onto the one before it: what the two scans alone say their
 * relative pose is. `rumbo bench reference` uses it to ask how well a trajectory — GridSlam's, or
 * a dataset's corrected reference — lines up consecutive scans, with no ground truth at all.
 */
import { angleDiff } from '../../src/core/angle.js';
import type { Pose2 } from '../../src/core/pose.js';
import type { Scan } from '../../src/core/types.js';

/** Returns farther than this [m] are left out (long beams of a 180° SICK add spread, not structure). */
const MAX_RANGE = 20;
/** Neighbouring returns farther apart than this plus a share of their range do not make a line. */
const LINE_GAP = 0.05;
const LINE_GAP_SHARE = 0.04;
/** Pairs farther apart than these [m] are outliers: the wide gate for the first iterations, then the narrow one. */
const GATE_WIDE = 0.3;
const GATE_NARROW = 0.1;
const WIDE_ITERATIONS = 5;
const ITERATIONS = 15;
/** Fewer pairs than this and the alignment says nothing. */
export const MIN_PAIRS = 40;

/** Scan returns in the robot frame (packed x, y), NaN where a beam has none. */
export function scanPoints(s: Scan): Float64Array {
  const out = new Float64Array(2 * s.ranges.length);
  for (let k = 0; k < s.ranges.length; k++) {
    const r = s.ranges[k]!;
    const ok = r > s.rangeMin && r < Math.min(s.rangeMax, MAX_RANGE);
    const a = s.angleMin + k * s.angleIncrement;
    out[2 * k] = ok ? r * Math.cos(a) : NaN;
    out[2 * k + 1] = ok ? r * Math.sin(a) : NaN;
  }
  return out;
}

interface Lines {
  pts: Float64Array;
  /** Unit normal of the line through each return's neighbours; NaN where they make none. */
  normals: Float64Array;
}

function lines(pts: Float64Array): Lines {
  const n = pts.length / 2;
  const normals = new Float64Array(pts.length).fill(NaN);
  for (let k = 1; k + 1 < n; k++) {
    const x0 = pts[2 * k - 2]!, y0 = pts[2 * k - 1]!, x1 = pts[2 * k + 2]!, y1 = pts[2 * k + 3]!;
    const x = pts[2 * k]!, y = pts[2 * k + 1]!;
    if (Number.isNaN(x0) || Number.isNaN(x1) || Number.isNaN(x)) continue;
    const tx = x1 - x0, ty = y1 - y0, len = Math.hypot(tx, ty);
    if (len < 1e-6 || len > LINE_GAP + LINE_GAP_SHARE * Math.hypot(x, y)) continue;
    normals[2 * k] = -ty / len;
    normals[2 * k + 1] = tx / len;
  }
  return { pts, normals };
}

export interface PairAlignment {
  /** The relative pose the two scans agree on (scan b in scan a's frame). */
  pose: Pose2;
  /** Mean point-to-line distance [m] at the starting pose, and at the last iteration's (before its final step). */
  residualAtStart: number;
  residual: number;
  /** Point pairs used in the last iteration. */
  pairs: number;
}

/** Solves the 3 × 3 system H d = −g (row-major H); null when it is singular. */
function solve3(H: number[], g: number[]): number[] | null {
  const [a, b, c, d, e, f, p, q, r] = H as [number, number, number, number, number, number, number, number, number];
  const det = a * (e * r - f * q) - b * (d * r - f * p) + c * (d * q - e * p);
  if (Math.abs(det) < 1e-12) return null;
  const inv = [e * r - f * q, c * q - b * r, b * f - c * e, f * p - d * r, a * r - c * p, c * d - a * f, d * q - e * p, b * p - a * q, a * e - b * d];
  return [0, 1, 2].map((i) => -(inv[3 * i]! * g[0]! + inv[3 * i + 1]! * g[1]! + inv[3 * i + 2]! * g[2]!) / det);
}

/** Aligns scan `b` onto scan `a` from `start` (b's pose in a's frame); null when too few pairs match. */
export function alignPair(a: Scan, b: Scan, start: Pose2): PairAlignment | null {
  const A = lines(scanPoints(a));
  const B = scanPoints(b);
  const nA = A.pts.length / 2;
  let { x, y, theta } = start;
  let residualAtStart = NaN, residual = NaN, pairs = 0;
  for (let it = 0; it < ITERATIONS; it++) {
    const gate = it < WIDE_ITERATIONS ? GATE_WIDE : GATE_NARROW;
    const c = Math.cos(theta), s = Math.sin(theta);
    const H = [0, 0, 0, 0, 0, 0, 0, 0, 0], g = [0, 0, 0];
    let sum = 0, n = 0;
    for (let j = 0; j < B.length / 2; j++) {
      const bx = B[2 * j]!, by = B[2 * j + 1]!;
      if (Number.isNaN(bx)) continue;
      const px = x + c * bx - s * by, py = y + s * bx + c * by;
      let best = -1, bestD = gate * gate;
      for (let k = 0; k < nA; k++) {
        if (Number.isNaN(A.normals[2 * k]!)) continue;
        const dx = px - A.pts[2 * k]!, dy = py - A.pts[2 * k + 1]!;
        const d = dx * dx + dy * dy;
        if (d < bestD) [bestD, best] = [d, k];
      }
      if (best < 0) continue;
      const nx = A.normals[2 * best]!, ny = A.normals[2 * best + 1]!;
      const res = nx * (px - A.pts[2 * best]!) + ny * (py - A.pts[2 * best + 1]!);
      const J = [nx, ny, nx * (-s * bx - c * by) + ny * (c * bx - s * by)];
      for (let u = 0; u < 3; u++) {
        g[u]! += J[u]! * res;
        for (let v = 0; v < 3; v++) H[3 * u + v]! += J[u]! * J[v]!;
      }
      sum += Math.abs(res);
      n++;
    }
    if (n < MIN_PAIRS) return null;
    if (it === 0) residualAtStart = sum / n;
    residual = sum / n;
    pairs = n;
    const d = solve3(H, g);
    if (!d) break;
    x += d[0]!;
    y += d[1]!;
    theta += d[2]!;
  }
  return { pose: { x, y, theta: start.theta + angleDiff(theta, start.theta) }, residualAtStart, residual, pairs };
}
