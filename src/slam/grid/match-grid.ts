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

/** Cell (i, j)'s value, `outside` off the grid. */
function valueAt(g: MatchGrid, i: number, j: number): number {
  return i >= 0 && j >= 0 && i < g.width && j < g.height ? g.values[j * g.width + i]! : g.outside;
}

/**
 * Bilinear interpolation of the grid, with its gradient [1/m], at the points (robot frame,
 * packed [x, y, …]) placed at pose (x, y, θ): out[3k..3k+3) = (M, ∂M/∂x, ∂M/∂y) of point k.
 * All the points in one call: called per point, the sampler was left un-inlined and every call
 * boxed its coordinates on the heap (a third of the bytes a GridSlam run allocated, on fr079).
 */
export function sampleBilinear(g: MatchGrid, pts: Float64Array, x: number, y: number, th: number, out: Float64Array): void {
  const c = Math.cos(th);
  const s = Math.sin(th);
  const inv = 1 / g.resolution;
  const w = g.width;
  const h = g.height;
  const vals = g.values;
  const n = pts.length >> 1;
  for (let p = 0; p < n; p++) {
    const px = pts[2 * p]!;
    const py = pts[2 * p + 1]!;
    const u = (x + c * px - s * py - g.originX) * inv - 0.5;
    const v = (y + s * px + c * py - g.originY) * inv - 0.5;
    const i0 = Math.floor(u);
    const j0 = Math.floor(v);
    const fu = u - i0;
    const fv = v - j0;
    let m00: number, m10: number, m01: number, m11: number;
    if (i0 >= 0 && j0 >= 0 && i0 + 1 < w && j0 + 1 < h) {
      const k = j0 * w + i0;
      m00 = vals[k]!;
      m10 = vals[k + 1]!;
      m01 = vals[k + w]!;
      m11 = vals[k + w + 1]!;
    } else {
      m00 = valueAt(g, i0, j0);
      m10 = valueAt(g, i0 + 1, j0);
      m01 = valueAt(g, i0, j0 + 1);
      m11 = valueAt(g, i0 + 1, j0 + 1);
    }
    const a = (1 - fu) * m00 + fu * m10;
    const b = (1 - fu) * m01 + fu * m11;
    out[3 * p] = (1 - fv) * a + fv * b;
    out[3 * p + 1] = ((1 - fv) * (m10 - m00) + fv * (m11 - m01)) * inv;
    out[3 * p + 2] = (b - a) * inv;
  }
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
