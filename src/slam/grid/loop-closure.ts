/**
 * Verifying a loop-closure candidate: is this scan really at this place of that submap?
 * A wrong closure is worse than none, so a candidate must pass every check:
 *  1. branch and bound finds a pose in the window scoring ≥ closureMinScore (mean probability);
 *  2. after Gauss-Newton refinement most points touch walls (closureMinHitShare) and most
 *     land on seen cells (closureMinOverlap);
 *  3. the match is well constrained (a corridor leaves its axis free: rejected);
 *  4. the refined pose lies within the window's radius of the prediction: the window's
 *     half-width is the drift the graph can have accumulated, in any direction; the square
 *     is only what the search covers, and a best match in its corners (√2 farther) is the
 *     maze's other corridor, not this one. At the cap (closureWindowMax) the half-width is a
 *     bound on the work, not a drift estimate: the whole square counts;
 *  5. there is no second peak of similar score elsewhere in the window (identical rooms,
 *     periodic doors: rejected as ambiguous).
 */
import type { Pose2 } from '../../core/pose.js';
import { prepareSearch, searchPrepared, type PreparedSearch } from './branch-and-bound.js';
import { gaussNewtonMatch, minTranslationEigen, type GaussNewtonOptions, type GaussNewtonResult } from './gauss-newton-matcher.js';
import type { SearchWindow } from './match-grid.js';
import type { SubmapMatcher } from './submap.js';

export interface ClosureCheckParams {
  closureMinScore: number;
  closureMinHitShare: number;
  closureMinOverlap: number;
  closureMinConstraint: number;
  closureWindowMax: number;
  closureAmbiguityRatio: number;
  closureExclusion: number;
  /** A rival must also put nearly as many points on walls, refined (see hasRival); else branch and bound's score alone decides. */
  closureRivalMustMatch?: boolean;
  priorTranslationWeight: number;
  priorRotationWeight: number;
  gaussNewtonIterations: number;
}

export type ClosureVerdict =
  | { accepted: true; pose: Pose2; score: number }
  | { accepted: false; reason: 'no-match' | 'low-score' | 'degenerate' | 'too-far' | 'ambiguous'; score: number };

/**
 * Branch and bound starts from this share of the refined prediction's score: it then only
 * explores poses that could beat it (the two scores differ slightly: nearest vs bilinear).
 */
const BNB_BOUND_SHARE = 0.95;

/** Gauss-Newton refinement of a closure candidate: the weak default priors, pulling toward `prior`. */
function refineOptions(prior: Pose2, P: ClosureCheckParams): GaussNewtonOptions {
  return { prior, translationWeight: P.priorTranslationWeight, rotationWeight: P.priorRotationWeight, iterations: P.gaussNewtonIterations };
}

/**
 * A rival is another place (farther than closureExclusion from the best) that branch and bound
 * scores at least closureAmbiguityRatio of the best. With closureRivalMustMatch it must also,
 * refined, stay that far and put at least that share of the best's points on walls: branch and
 * bound's best pose outside the exclusion disc is often the flank of the same peak (0.5–0.6 m
 * along a corridor), and refined it puts far fewer points on walls (Intel `kidnap` seed 1:
 * 0.74–0.77 against 0.95–1.00). Up to MAX_RIVALS such poses are tried, each excluded from the
 * next search.
 */
const MAX_RIVALS = 3;

function hasRival(matcher: SubmapMatcher, points: Float64Array, search: PreparedSearch, bestScore: number, best: GaussNewtonResult, P: ClosureCheckParams): boolean {
  const ex = P.closureExclusion;
  const tried: Pose2[] = [];
  const near = (x: number, y: number) => tried.some((q) => Math.hypot(x - q.x, y - q.y) <= ex);
  for (let k = 0; k < MAX_RIVALS; k++) {
    const second = searchPrepared(search, {
      minScore: bestScore * P.closureAmbiguityRatio,
      excludeDisc: { x: best.pose.x, y: best.pose.y, r: ex },
      ...(tried.length > 0 ? { exclude: near } : {}),
    });
    if (!second) return false;
    if (!P.closureRivalMustMatch) return true;
    const g = gaussNewtonMatch(matcher.field, points, second.pose, refineOptions(second.pose, P));
    const elsewhere = Math.hypot(g.pose.x - best.pose.x, g.pose.y - best.pose.y) > ex;
    if (elsewhere && g.knownScore >= best.knownScore * P.closureAmbiguityRatio && g.overlap >= P.closureMinOverlap) return true;
    tried.push(second.pose);
  }
  return false;
}

/**
 * matcher: the submap's; points: robot frame; predicted: where the graph believes the scan is,
 * in the submap frame; window: search half-widths sized by the uncertainty.
 */
export function verifyClosure(
  matcher: SubmapMatcher,
  points: Float64Array,
  predicted: Pose2,
  window: SearchWindow,
  P: ClosureCheckParams,
): ClosureVerdict {
  const { precomp, field } = matcher;
  // Refining the prediction first gives branch and bound a good bound to prune with.
  const g0 = gaussNewtonMatch(field, points, predicted, refineOptions(predicted, P));
  const bound = Math.max(P.closureMinScore, g0.score * BNB_BOUND_SHARE);
  // The same lattice and top candidates serve the search for a second peak (hasRival).
  const search = prepareSearch(precomp, points, predicted, window);
  const hit = (search && searchPrepared(search, { minScore: bound })) ?? (g0.score >= P.closureMinScore ? { pose: g0.pose, score: g0.score } : null);
  if (!hit) return { accepted: false, reason: 'no-match', score: g0.score };
  const gn = gaussNewtonMatch(field, points, hit.pose, refineOptions(hit.pose, P));
  if (gn.knownScore < P.closureMinHitShare || gn.overlap < P.closureMinOverlap) return { accepted: false, reason: 'low-score', score: gn.knownScore };
  if (minTranslationEigen(gn.information) < P.closureMinConstraint) return { accepted: false, reason: 'degenerate', score: gn.knownScore };
  const capped = window.linear >= P.closureWindowMax;
  if (!capped && Math.hypot(gn.pose.x - predicted.x, gn.pose.y - predicted.y) > window.linear) return { accepted: false, reason: 'too-far', score: gn.knownScore };
  if (search && hasRival(matcher, points, search, hit.score, gn, P)) return { accepted: false, reason: 'ambiguous', score: gn.knownScore };
  return { accepted: true, pose: gn.pose, score: gn.knownScore };
}
