/**
 * Verifying a loop-closure candidate: is this scan really at this place of that submap?
 * A wrong closure is worse than none, so a candidate must pass every check:
 *  1. branch and bound finds a pose in the window scoring ≥ closureMinScore (mean probability);
 *  2. after Gauss-Newton refinement most points touch walls (closureMinHitShare) and most
 *     land on seen cells (closureMinOverlap);
 *  3. the match is well constrained (a corridor leaves its axis free: rejected);
 *  4. there is no second peak of similar score elsewhere in the window (identical rooms,
 *     periodic doors: rejected as ambiguous).
 */
import type { Pose2 } from '../../core/pose.js';
import { branchAndBound, type Precomputation } from './branch-and-bound.js';
import { gaussNewtonMatch, minTranslationEigen } from './gauss-newton-matcher.js';
import type { MatchGrid } from './match-grid.js';

export interface ClosureCheckParams {
  closureMinScore: number;
  closureMinHitShare: number;
  closureMinOverlap: number;
  closureMinConstraint: number;
  closureAmbiguityRatio: number;
  closureExclusion: number;
  priorTranslationWeight: number;
  priorRotationWeight: number;
  gaussNewtonIterations: number;
}

export type ClosureVerdict =
  | { accepted: true; pose: Pose2; score: number }
  | { accepted: false; reason: 'no-match' | 'low-score' | 'degenerate' | 'ambiguous'; score: number };

/**
 * Branch and bound starts from this share of the refined prediction's score: it then only
 * explores poses that could beat it (the two scores differ slightly: nearest vs bilinear).
 */
const BNB_BOUND_SHARE = 0.95;

/**
 * points: robot frame; predicted: where the graph believes the scan is, in the submap frame;
 * window / angularWindow: search half-widths [m], [rad] sized by the uncertainty.
 */
export function verifyClosure(
  precomp: Precomputation,
  field: MatchGrid,
  points: Float64Array,
  predicted: Pose2,
  window: number,
  angularWindow: number,
  P: ClosureCheckParams,
): ClosureVerdict {
  // Refining the prediction first gives branch and bound a good bound to prune with.
  const g0 = gaussNewtonMatch(field, points, predicted, predicted, P.priorTranslationWeight, P.priorRotationWeight, P.gaussNewtonIterations);
  const bound = Math.max(P.closureMinScore, g0.score * BNB_BOUND_SHARE);
  const hit = branchAndBound(precomp, points, predicted, window, angularWindow, bound) ?? (g0.score >= P.closureMinScore ? { pose: g0.pose, score: g0.score } : null);
  if (!hit) return { accepted: false, reason: 'no-match', score: g0.score };
  const gn = gaussNewtonMatch(field, points, hit.pose, hit.pose, P.priorTranslationWeight, P.priorRotationWeight, P.gaussNewtonIterations);
  if (gn.knownScore < P.closureMinHitShare || gn.overlap < P.closureMinOverlap) return { accepted: false, reason: 'low-score', score: gn.knownScore };
  if (minTranslationEigen(gn.information) < P.closureMinConstraint) return { accepted: false, reason: 'degenerate', score: gn.knownScore };
  const ex = P.closureExclusion;
  const second = branchAndBound(precomp, points, predicted, window, angularWindow, hit.score * P.closureAmbiguityRatio, (x, y) =>
    Math.hypot(x - gn.pose.x, y - gn.pose.y) < ex,
  );
  if (second) return { accepted: false, reason: 'ambiguous', score: gn.knownScore };
  return { accepted: true, pose: gn.pose, score: gn.knownScore };
}
