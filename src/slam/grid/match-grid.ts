/**
 * The read-only view scan matchers need: a row-major field of values (occupancy probability
 * or an upper bound of it) on a regular grid. Cell (ix, iy) covers world
 * [originX + ix·res, …); its value is taken at the cell centre for interpolation.
 */
import type { Pose2 } from '../../core/pose.js';
import type { GridExtent } from '../../core/types.js';

/** Half-widths of a pose search window around a prediction: translation [m], rotation [rad]. */
export interface SearchWindow {
  linear: number;
  angular: number;
}

/** Prior weights pulling Gauss-Newton toward the prediction [1/m²], [1/rad²] (matcher cost units). */
export interface PriorWeights {
  translation: number;
  rotation: number;
}

export interface MatchGrid extends GridExtent {
  values: Float32Array;
  /** Value read outside the grid. */
  outside: number;
  /** Optional: NaN where a cell was never observed (for overlap); without it, values ≠ outside count as seen. */
  seen?: Float32Array;
}

/**
 * Bilinear interpolation of the grid at world (x, y) with its gradient [1/m], written into
 * out[0..2] = (M, dM/dx, dM/dy). Returns M.
 */
export function sampleBilinear(g: MatchGrid, x: number, y: number, out: Float64Array): number {
  const inv = 1 / g.resolution;
  const u = (x - g.originX) * inv - 0.5;
  const v = (y - g.originY) * inv - 0.5;
  const i0 = Math.floor(u);
  const j0 = Math.floor(v);
  const fu = u - i0;
  const fv = v - j0;
  const w = g.width;
  const vals = g.values;
  let m00: number, m10: number, m01: number, m11: number;
  if (i0 >= 0 && j0 >= 0 && i0 + 1 < w && j0 + 1 < g.height) {
    const k = j0 * w + i0;
    m00 = vals[k]!;
    m10 = vals[k + 1]!;
    m01 = vals[k + w]!;
    m11 = vals[k + w + 1]!;
  } else {
    const at = (i: number, j: number): number =>
      i >= 0 && j >= 0 && i < w && j < g.height ? vals[j * w + i]! : g.outside;
    m00 = at(i0, j0);
    m10 = at(i0 + 1, j0);
    m01 = at(i0, j0 + 1);
    m11 = at(i0 + 1, j0 + 1);
  }
  const a = (1 - fu) * m00 + fu * m10;
  const b = (1 - fu) * m01 + fu * m11;
  const m = (1 - fv) * a + fv * b;
  out[0] = m;
  out[1] = ((1 - fv) * (m10 - m00) + fv * (m11 - m01)) * inv;
  out[2] = (b - a) * inv;
  return m;
}

/** Mean bilinear value of the points (robot frame, packed) placed at pose (x, y, θ). */
export function meanScore(g: MatchGrid, pts: Float64Array, x: number, y: number, theta: number): number {
  const c = Math.cos(theta);
  const s = Math.sin(theta);
  const tmp = new Float64Array(3);
  let sum = 0;
  const n = pts.length >> 1;
  for (let k = 0; k < n; k++) {
    const px = pts[2 * k]!;
    const py = pts[2 * k + 1]!;
    sum += sampleBilinear(g, x + c * px - s * py, y + s * px + c * py, tmp);
  }
  return n > 0 ? sum / n : 0;
}

export interface MatchResult {
  pose: Pose2;
  /** Share of the points on observed cells that touch walls (GaussNewtonResult.knownScore). */
  score: number;
  /** Share of the points that fell on observed cells. */
  overlap: number;
  /** Gauss-Newton from the prediction sufficed (no correlative search). */
  quick: boolean;
  /**
   * The hypothesis the match started from (predict.ts's HypothesisKind), or 'wide-search' for a
   * relocalisation that the next scan must confirm.
   */
  from?: string;
  /** How well the map pins each direction of the pose ((1/N) JᵀJ of the map term, local frame, row-major 3×3). */
  information?: Float64Array;
  /** Where the correlative search put the scan before any prior pulled it (the map's own answer). */
  mapOnly?: Pose2;
}
