/**
 * The map's own opinion of a prediction, free of the prior's pull: how far the odometry was from
 * where the map alone puts the scan (for learning its error), and the robust prior (the odometry
 * as an outlier when the map clearly disagrees).
 */
import { angleDiff } from '../../core/angle.js';
import type { Pose2 } from '../../core/pose.js';
import { gaussNewtonMatch, qualityAt, type GaussNewtonResult } from './gauss-newton-matcher.js';
import type { GridSlamParams } from './params.js';
import type { Hypothesis } from './predict.js';
import type { ProbabilityGrid } from './probability-grid.js';
import type { MatchResult } from './match-grid.js';
import { matchFields } from './probability-grid.js';

type OpinionParams = Pick<GridSlamParams, 'gaussNewtonIterations' | 'minMatchScore' | 'minOverlap' | 'priorTranslationWeightNoOdom' | 'priorRotationWeightNoOdom' | 'searchLinear' | 'searchAngular'>;

/** The weaker translation direction counts in a residual only when pinned at least this share of the stronger. */
const PINNED_SHARE = 0.3;
/** A whisper of a prior keeps the prior-free refinement regular along a corridor's free axis. */
const FREE_PRIOR_WEIGHT = 1e-3;
const FREE_ITERATIONS = 4;

/**
 * How far an odometry prediction was from where the map alone puts the scan: translation along
 * the directions the map pins (a corridor's axis does not count) [m], and rotation [rad]. The
 * accepted match itself is pulled toward the prediction by the prior, which would make the
 * odometry look better than it is and the prior stronger still; this refinement has no prior.
 */
export function odometryResidual(grid: ProbabilityGrid, pts: Float64Array, matched: Pose2, odomPose: Pose2, P: Pick<GridSlamParams, 'gaussNewtonIterations'>): { translation: number; rotation: number } {
  const { fine } = matchFields(grid);
  const iterations = Math.min(FREE_ITERATIONS, P.gaussNewtonIterations);
  const g = gaussNewtonMatch(fine, pts, matched, { prior: matched, translationWeight: FREE_PRIOR_WEIGHT, rotationWeight: FREE_PRIOR_WEIGHT, iterations });
  return pinnedResidual(g, odomPose);
}

/** The residual of a prediction against a match: translation along what the map pins [m], rotation [rad]. */
function pinnedResidual(g: GaussNewtonResult, odomPose: Pose2): { translation: number; rotation: number } {
  const dx = g.pose.x - odomPose.x;
  const dy = g.pose.y - odomPose.y;
  // Eigen-directions of the translation information: the best-pinned one always counts, the other
  // only when the map pins it comparably (a corridor's axis is free: what the match did there is noise).
  const a = g.information[0]!, b = g.information[1]!, d = g.information[4]!;
  const half = Math.sqrt(Math.max(0, ((a - d) * (a - d)) / 4 + b * b));
  const l1 = (a + d) / 2 + half;
  const l2 = (a + d) / 2 - half;
  let pinned = dx * dx + dy * dy;
  if (l1 > 0 && l2 < PINNED_SHARE * l1) {
    // v1 ∝ (b, l1 − a), or (1, 0) when b = 0 and a ≥ d.
    let vx = b, vy = l1 - a;
    if (Math.abs(vx) + Math.abs(vy) < 1e-12) [vx, vy] = a >= d ? [1, 0] : [0, 1];
    const n = Math.hypot(vx, vy);
    const along = (dx * vx + dy * vy) / n;
    pinned = along * along;
  }
  return { translation: Math.sqrt(pinned), rotation: Math.abs(angleDiff(g.pose.theta, odomPose.theta)) };
}

/**
 * A prediction's prior gives way once the map alone puts the scan more than this many σ of the
 * odometry's error from it, and more than the map's own noise: prior-free matches scatter by
 * ~2.5 cm and ~0.5° rms on real logs (fr079), so below 6 cm and 3° a disagreement proves nothing.
 */
const ROBUST_PRIOR_SIGMAS = 4;
export const ROBUST_MIN_TRANSLATION = 0.06;
export const ROBUST_MIN_ROTATION = (3 * Math.PI) / 180;
/** ...and only when the map's own answer fits clearly better: the points' mean map value up by this much. */
const ROBUST_MIN_GAIN = 0.05;

/**
 * The prior is a belief, not a constraint: where the map alone clearly disagrees with the
 * prediction (a push the wheels never saw, phantom travel of a spinning wheel: beyond
 * ROBUST_PRIOR_SIGMAS of the expected odometry error, in a direction the map pins), the odometry
 * is an outlier, its pull drops to a guess's and the fine match is redone from the map's own
 * answer — so a strong prior on a short step cannot drag the scan, and the map after it, along
 * with a wrong odometry.
 */
export function robustPrior(grid: ProbabilityGrid, pts: Float64Array, r: MatchResult, h: Hypothesis, P: OpinionParams): MatchResult {
  // A refinement of a match the map accepts, never a rescue of one it rejects (that is the retry's and the wide search's job).
  if (!h.sigma || !r.mapOnly || r.score < P.minMatchScore || r.overlap < P.minOverlap) return r;
  const { fine } = matchFields(grid);
  const iterations = Math.min(FREE_ITERATIONS, P.gaussNewtonIterations);
  // The map's own answer: the correlative search's pose (no prior), refined on the fine grid without one.
  const free = gaussNewtonMatch(fine, pts, r.mapOnly, { prior: r.mapOnly, translationWeight: FREE_PRIOR_WEIGHT, rotationWeight: FREE_PRIOR_WEIGHT, iterations });
  const e = pinnedResidual(free, h.pose);
  const outT = e.translation > Math.max(ROBUST_PRIOR_SIGMAS * h.sigma.translation, ROBUST_MIN_TRANSLATION);
  const outR = e.rotation > Math.max(ROBUST_PRIOR_SIGMAS * h.sigma.rotation, ROBUST_MIN_ROTATION);
  if (!outT && !outR) return r;
  // A refinement stays within the ordinary search window: a map answer further off than that
  // re-places the robot, and that is what the verified wide search is for.
  if (e.translation > P.searchLinear || e.rotation > P.searchAngular) return r;
  // An outlier of the odometry, not a noisy reading of it: only a guess's weak pull stays.
  const gn = {
    prior: h.pose,
    translationWeight: outT ? Math.min(h.prior.translation, P.priorTranslationWeightNoOdom) : h.prior.translation,
    rotationWeight: outR ? Math.min(h.prior.rotation, P.priorRotationWeightNoOdom) : h.prior.rotation,
    iterations: P.gaussNewtonIterations,
  };
  const g = gaussNewtonMatch(fine, pts, free.pose, gn);
  // Only a clearly better fit overrules the odometry (mean map value at the points, finer than the hit share).
  const before = qualityAt(fine, pts, r.pose.x, r.pose.y, r.pose.theta).score;
  return g.score >= before + ROBUST_MIN_GAIN ? { pose: g.pose, score: g.knownScore, overlap: g.overlap, quick: false, from: r.from, information: g.information } : r;
}

