import { wrapAngle } from '../core/angle.js';
import type { Pose2 } from '../core/pose.js';

/**
 * Absolute trajectory error after the best rigid 2D alignment (rotation + translation, no
 * scale) of the estimate onto the truth, in the least-squares sense over positions (Horn 1987 /
 * Umeyama 1991 closed form, which in 2D reduces to one atan2).
 */

export interface Alignment {
  /** Rotation [rad] applied to the estimate. */
  theta: number;
  /** Translation [m] applied after the rotation. */
  x: number;
  y: number;
}

export interface AteResult {
  /** Root mean square position error after alignment [m]. */
  rmse: number;
  mean: number;
  max: number;
  count: number;
  alignment: Alignment;
}

/** The rigid transform T minimising Σ |T(est_i) − truth_i|² over positions. */
export function alignRigid2D(est: readonly Pose2[], truth: readonly Pose2[]): Alignment {
  const n = est.length;
  if (n !== truth.length) throw new Error(`estimate has ${n} poses, truth has ${truth.length}`);
  if (n === 0) return { theta: 0, x: 0, y: 0 };
  let mex = 0, mey = 0, mtx = 0, mty = 0;
  for (let i = 0; i < n; i++) {
    mex += est[i]!.x; mey += est[i]!.y; mtx += truth[i]!.x; mty += truth[i]!.y;
  }
  mex /= n; mey /= n; mtx /= n; mty /= n;
  // Cross-covariance terms: the optimal angle maximises Σ q_i · R p_i.
  let sc = 0, ss = 0;
  for (let i = 0; i < n; i++) {
    const px = est[i]!.x - mex, py = est[i]!.y - mey;
    const qx = truth[i]!.x - mtx, qy = truth[i]!.y - mty;
    sc += px * qx + py * qy;
    ss += px * qy - py * qx;
  }
  const theta = n > 1 ? Math.atan2(ss, sc) : 0;
  const c = Math.cos(theta), s = Math.sin(theta);
  return { theta, x: mtx - (c * mex - s * mey), y: mty - (s * mex + c * mey) };
}

export function applyAlignment(a: Alignment, p: Pose2): Pose2 {
  const c = Math.cos(a.theta), s = Math.sin(a.theta);
  return { x: a.x + c * p.x - s * p.y, y: a.y + s * p.x + c * p.y, theta: wrapAngle(p.theta + a.theta) };
}

export function absoluteTrajectoryError(est: readonly Pose2[], truth: readonly Pose2[]): AteResult {
  const alignment = alignRigid2D(est, truth);
  let sum2 = 0, sum = 0, max = 0;
  for (let i = 0; i < est.length; i++) {
    const p = applyAlignment(alignment, est[i]!);
    const e = Math.hypot(p.x - truth[i]!.x, p.y - truth[i]!.y);
    sum2 += e * e; sum += e; if (e > max) max = e;
  }
  const n = est.length;
  return { rmse: n ? Math.sqrt(sum2 / n) : NaN, mean: n ? sum / n : NaN, max, count: n, alignment };
}
