/**
 * Exhaustive correlative scan matching (Olson 2009, "Real-time correlative scan matching")
 * on a coarse grid: every rotation and translation of a window around the prediction is
 * scored by the sum of coarse map values under the points. It finds the right basin when the
 * prediction is off by more than Gauss-Newton could recover; Gauss-Newton then refines.
 */
import type { Pose2 } from '../../core/pose.js';
import type { MatchGrid, SearchWindow } from './match-grid.js';

export interface CorrelativeResult {
  pose: Pose2;
  /** Mean value under the points at the best candidate (0..1). */
  score: number;
  candidates: number;
}

export interface CorrelativeOptions {
  /** Search half-widths around the centre. */
  window: SearchWindow;
  /** Candidate spacing [m], [rad]. */
  linearStep: number;
  angularStep: number;
  /** Score handicap per window-width of offset from the centre: prefers the prediction among equals. */
  tieBreak?: number;
}

/** Without a tie-break given: a handicap well below any real score difference. */
const DEFAULT_TIE_BREAK = 0.01;

/** center: the predicted pose; points: robot frame, packed. */
export function correlativeSearch(g: MatchGrid, pts: Float64Array, center: Pose2, o: CorrelativeOptions): CorrelativeResult {
  const { window: { linear: linearWindow, angular: angularWindow }, linearStep, angularStep, tieBreak = DEFAULT_TIE_BREAK } = o;
  const n = pts.length >> 1;
  const inv = 1 / g.resolution;
  const w = g.width;
  const h = g.height;
  const vals = g.values;
  const nLin = Math.max(0, Math.round(linearWindow / linearStep));
  const nAng = Math.max(0, Math.round(angularWindow / angularStep));
  const side = 2 * nLin + 1;
  const u = new Float64Array(n);
  const v = new Float64Array(n);
  const row = new Int32Array(n);
  const outside = g.outside;
  let best = -Infinity;
  let bestScore = 0;
  let bx = center.x;
  let by = center.y;
  let bth = center.theta;
  let count = 0;
  const stepCells = linearStep * inv;
  // The offset's handicap, the same for every angle: computed once, not per candidate.
  const linPens = new Float64Array(side * side);
  for (let iy = 0; iy < side; iy++) for (let ix = 0; ix < side; ix++) linPens[iy * side + ix] = nLin > 0 ? Math.hypot(ix - nLin, iy - nLin) / nLin : 0;
  for (let a = -nAng; a <= nAng; a++) {
    const th = center.theta + a * angularStep;
    const c = Math.cos(th);
    const s = Math.sin(th);
    for (let k = 0; k < n; k++) {
      const px = pts[2 * k]!;
      const py = pts[2 * k + 1]!;
      u[k] = (center.x + c * px - s * py - g.originX) * inv;
      v[k] = (center.y + s * px + c * py - g.originY) * inv;
    }
    const angPen = nAng > 0 ? Math.abs(a) / nAng : 0;
    for (let iy = 0; iy < side; iy++) {
      const oy = (iy - nLin) * stepCells;
      // A point's row is the same for every translation along x: found once per row of candidates (−1: off the grid).
      for (let k = 0; k < n; k++) {
        const cy = Math.floor(v[k]! + oy);
        row[k] = cy >= 0 && cy < h ? cy * w : -1;
      }
      for (let ix = 0; ix < side; ix++) {
        const ox = (ix - nLin) * stepCells;
        let sum = 0;
        for (let k = 0; k < n; k++) {
          const cx = Math.floor(u[k]! + ox);
          const r = row[k]!;
          sum += r >= 0 && cx >= 0 && cx < w ? vals[r + cx]! : outside;
        }
        const score = n > 0 ? sum / n : 0;
        const linPen = linPens[iy * side + ix]!;
        const adj = score - tieBreak * (linPen + angPen);
        count++;
        if (adj > best) {
          best = adj;
          bestScore = score;
          bx = center.x + (ix - nLin) * linearStep;
          by = center.y + (iy - nLin) * linearStep;
          bth = th;
        }
      }
    }
  }
  return { pose: { x: bx, y: by, theta: bth }, score: bestScore, candidates: count };
}
