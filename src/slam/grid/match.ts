/**
 * GridSlam's match stage: aligns a scan with the older active submap, starting from the
 * prediction.
 *
 *  - tracking: Gauss-Newton from the prediction alone when odometry put it in the right basin
 *    (the quick path); else a coarse correlative search over a window, then Gauss-Newton on
 *    the coarse and the fine grid, with priors pulling toward the prediction; one retry over
 *    a wider window, trusting the prediction less, when that scores badly;
 *  - relocalising (after an odometry jump, or when lost): branch and bound over a wide window.
 *
 * Then `judgeMatch` says whether the result may go into the map, and `LostDetector` counts
 * the rejected scans in a row.
 */
import { compose, type Pose2 } from '../../core/pose.js';
import { branchAndBound, Precomputation } from './branch-and-bound.js';
import { correlativeSearch } from './correlative-search.js';
import { gaussNewtonMatch } from './gauss-newton-matcher.js';
import type { MatchGrid, SearchWindow } from './match-grid.js';
import type { GridSlamParams } from './params.js';
import type { OdometryStep } from './predict.js';
import { COARSE, UNKNOWN_MATCH_PROB, type ProbabilityGrid } from './probability-grid.js';
import { subsample } from './scan-points.js';
import type { Submap } from './submap.js';

export type MatchParams = Pick<
  GridSlamParams,
  | 'searchLinear'
  | 'searchAngular'
  | 'searchLinearNoOdom'
  | 'searchAngularNoOdom'
  | 'gaussNewtonIterations'
  | 'priorTranslationWeight'
  | 'priorRotationWeight'
  | 'priorTranslationWeightNoOdom'
  | 'priorRotationWeightNoOdom'
  | 'odomPriorGain'
  | 'odomPriorSigmaBase'
  | 'odomPriorSigmaPerMetre'
  | 'odomPriorMaxWeight'
  | 'correlativeTieBreak'
  | 'quickMatchScore'
  | 'quickMaxCorrection'
  | 'quickMaxCorrectionAngle'
  | 'minMatchScore'
  | 'minOverlap'
  | 'closureMinScore'
>;

export interface MatchResult {
  pose: Pose2;
  /** Share of the points on observed cells that touch walls (GaussNewtonResult.knownScore). */
  score: number;
  /** Share of the points that fell on observed cells. */
  overlap: number;
  /** Gauss-Newton from the prediction sufficed (no correlative search). */
  quick: boolean;
}

/** Prior weights pulling Gauss-Newton toward the prediction [1/m²], [1/rad²] (matcher cost units). */
export interface PriorWeights {
  translation: number;
  rotation: number;
}

export interface LocalMatchOptions {
  predicted: Pose2;
  window: SearchWindow;
  prior: PriorWeights;
  /** Try Gauss-Newton from the prediction alone first. */
  tryQuick: boolean;
}

export interface MatchRequest {
  /** The predict stage's pose for this scan. */
  predicted: Pose2;
  /** The previous scan's pose (the local frame), for relocalising around it after a jump. */
  local: Pose2;
  step: OdometryStep;
  /** The engine is lost (LostDetector): relocalise instead of tracking. */
  lost: boolean;
}

export interface MatchOutcome {
  /** Null when nothing matched at all. */
  result: MatchResult | null;
  /** The first tracking attempt took the quick path (false when relocalising). */
  quick: boolean;
  /** What the stage had to do beyond plain tracking, for the update's notes. */
  note?: string;
}

/** Points used by the coarse correlative search (it only has to find the basin). */
const CORRELATIVE_POINTS = 90;
/** Points used by branch-and-bound loop search and relocalisation. */
export const CLOSURE_POINTS = 80;
/** Fewer points than this (x, y pairs) and a match is not tried: three unknowns need three points. */
const MIN_MATCH_POINTS = 3;
/** The quick path also needs half the points on seen cells: a scan looking into new space gets the full search. */
const QUICK_MIN_OVERLAP = 0.5;
/** Correlative candidates every two fine cells (half a coarse cell): finer offsets look alike on the coarse grid. */
const CORRELATIVE_STEP_CELLS = 2;
/**
 * The correlative angular step moves the farthest point (its range clamped to these [m]) by about
 * one coarse cell, within these bounds [rad]: near points alone would allow huge steps, far ones tiny.
 */
const CORRELATIVE_STEP_RANGE_MIN = 1;
const CORRELATIVE_STEP_RANGE_MAX = 8;
const CORRELATIVE_ANGLE_STEP_MIN = (0.5 * Math.PI) / 180;
const CORRELATIVE_ANGLE_STEP_MAX = (2 * Math.PI) / 180;
/** Window growth of the retry after a failed match. */
const RETRY_WIDEN = 2.5;
/** The retry's angular half-window stops at a quarter turn (beyond, symmetric rooms alias). */
const RETRY_MAX_ANGULAR = Math.PI / 2;
/** The retry trusts the prediction this much less (it was off by more than the window). */
const RETRY_PRIOR_SHARE = 0.1;
/** Relocalisation after a jump or when lost: half-window [m], and any heading. */
const RELOCALIZE_WINDOW: SearchWindow = { linear: 2, angular: Math.PI };

/** The matcher's two views of a live submap grid: coarse (for correlative search) and fine. */
export function matchFields(g: ProbabilityGrid): { coarse: MatchGrid; fine: MatchGrid } {
  const coarse: MatchGrid = {
    resolution: g.resolution * COARSE,
    originX: g.originX,
    originY: g.originY,
    width: g.coarseWidth,
    height: g.coarseHeight,
    values: g.coarse,
    outside: UNKNOWN_MATCH_PROB,
  };
  const fine: MatchGrid = { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, values: g.prob, outside: UNKNOWN_MATCH_PROB, seen: g.logOdds };
  return { coarse, fine };
}

/**
 * The odometry prior is as strong as odometry is good for this step: a few millimetres when the
 * robot barely moved (matching noise would only add jitter), weak after a long step.
 */
export function priorWeights(step: OdometryStep, P: MatchParams): PriorWeights {
  if (!step.useOdom || !step.delta) return { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
  const motion = Math.hypot(step.delta.x, step.delta.y) + Math.abs(step.delta.theta);
  const sigma = P.odomPriorSigmaBase + P.odomPriorSigmaPerMetre * motion;
  const w = Math.min(P.odomPriorMaxWeight, P.odomPriorGain / (sigma * sigma));
  return { translation: Math.max(P.priorTranslationWeight, w), rotation: Math.max(P.priorRotationWeight, w) };
}

/** Tracking match: quick path, else coarse correlative search, then Gauss-Newton on the coarse and the fine grid. */
export function matchLocal(g: ProbabilityGrid, pts: Float64Array, o: LocalMatchOptions, P: MatchParams): MatchResult | null {
  if (pts.length < 2 * MIN_MATCH_POINTS) return null;
  const { coarse, fine } = matchFields(g);
  const { predicted } = o;
  // Priors pull toward the prediction: where the map is ambiguous (a corridor's axis) odometry decides.
  const gn = { prior: predicted, translationWeight: o.prior.translation, rotationWeight: o.prior.rotation, iterations: P.gaussNewtonIterations };
  if (o.tryQuick) {
    // A good prediction lands in the right basin; Gauss-Newton alone confirms it.
    const gq = gaussNewtonMatch(fine, pts, predicted, gn);
    const moved = Math.hypot(gq.pose.x - predicted.x, gq.pose.y - predicted.y);
    if (gq.knownScore >= P.quickMatchScore && gq.overlap >= QUICK_MIN_OVERLAP && moved < P.quickMaxCorrection && Math.abs(gq.pose.theta - predicted.theta) < P.quickMaxCorrectionAngle) {
      return { pose: gq.pose, score: gq.knownScore, overlap: gq.overlap, quick: true };
    }
  }
  const few = subsample(pts, CORRELATIVE_POINTS);
  let rMax = 0;
  for (let k = 0; k < few.length; k += 2) rMax = Math.max(rMax, Math.hypot(few[k]!, few[k + 1]!));
  const stepRange = Math.max(CORRELATIVE_STEP_RANGE_MIN, Math.min(rMax, CORRELATIVE_STEP_RANGE_MAX));
  const angularStep = Math.min(CORRELATIVE_ANGLE_STEP_MAX, Math.max(CORRELATIVE_ANGLE_STEP_MIN, coarse.resolution / stepRange));
  const linearStep = CORRELATIVE_STEP_CELLS * g.resolution;
  const cs = correlativeSearch(coarse, few, predicted, { window: o.window, linearStep, angularStep, tieBreak: P.correlativeTieBreak });
  const gc = gaussNewtonMatch(coarse, pts, cs.pose, gn);
  const gf = gaussNewtonMatch(fine, pts, gc.pose, gn);
  return { pose: gf.pose, score: gf.knownScore, overlap: gf.overlap, quick: false };
}

/** Wide search (branch and bound) around `centre` in the submap, for jumps and when lost. */
export function relocalize(target: Submap, pts: Float64Array, centre: Pose2, P: MatchParams): MatchResult | null {
  if (!target.grid || pts.length < 2 * MIN_MATCH_POINTS) return null;
  const pc = new Precomputation(target.bytes());
  const hit = branchAndBound(pc, subsample(pts, CLOSURE_POINTS), centre, { window: RELOCALIZE_WINDOW, minScore: P.closureMinScore });
  if (!hit) return null;
  const { fine } = matchFields(target.grid);
  const gn = { prior: hit.pose, translationWeight: P.priorTranslationWeight, rotationWeight: P.priorRotationWeight, iterations: P.gaussNewtonIterations };
  const gf = gaussNewtonMatch(fine, pts, hit.pose, gn);
  if (gf.score < P.closureMinScore) return null;
  return { pose: gf.pose, score: gf.knownScore, overlap: gf.overlap, quick: false };
}

/** The whole stage: relocalise or track the points (robot frame, packed) against the target submap. */
export function matchScan(target: Submap, pts: Float64Array, req: MatchRequest, P: MatchParams): MatchOutcome {
  const { step } = req;
  if (step.jumped || req.lost) {
    // After a jump: where odometry says (unscaled), else where the robot was; when lost: the prediction.
    const centres = step.jumped && step.delta ? [compose(req.local, step.delta), req.local] : [req.predicted];
    let result: MatchResult | null = null;
    for (const c of centres) {
      result = relocalize(target, pts, c, P);
      if (result) break;
    }
    return { result, quick: false, note: result ? `re-localised in the map (score ${result.score.toFixed(2)})` : undefined };
  }
  const window = step.useOdom ? { linear: P.searchLinear, angular: P.searchAngular } : { linear: P.searchLinearNoOdom, angular: P.searchAngularNoOdom };
  const prior = priorWeights(step, P);
  const first = matchLocal(target.grid!, pts, { predicted: req.predicted, window, prior, tryQuick: step.useOdom }, P);
  const out: MatchOutcome = { result: first, quick: first?.quick ?? false };
  if (first && first.overlap >= P.minOverlap && first.score < P.minMatchScore) {
    // Odometry can be off by more than the window (a slip): one retry over a wider one, trusting it less.
    const wide = { linear: window.linear * RETRY_WIDEN, angular: Math.min(RETRY_MAX_ANGULAR, window.angular * RETRY_WIDEN) };
    const weak = { translation: prior.translation * RETRY_PRIOR_SHARE, rotation: prior.rotation * RETRY_PRIOR_SHARE };
    const retry = matchLocal(target.grid!, pts, { predicted: req.predicted, window: wide, prior: weak, tryQuick: false }, P);
    if (retry && retry.score > first.score) {
      out.result = retry;
      if (retry.score >= P.minMatchScore) out.note = 'matched on a wider search (odometry off by more than the window)';
    }
  }
  return out;
}

export interface MatchVerdict {
  /** The scan may be inserted and its pose trusted. */
  accepted: boolean;
  /** Too few points on seen cells to judge (new space): accepted, but the prediction weighs more. */
  littleOverlap: boolean;
}

/** A bad match is not written into the map; one that barely overlaps the map is not judged by its score. */
export function judgeMatch(result: MatchResult | null, P: Pick<GridSlamParams, 'minOverlap' | 'minMatchScore'>): MatchVerdict {
  const littleOverlap = result !== null && result.overlap < P.minOverlap;
  const accepted = result !== null && (littleOverlap || !(result.score < P.minMatchScore));
  return { accepted, littleOverlap };
}

/** Rejected scans in a row, and whether the engine is lost (then it relocalises instead of tracking). */
export class LostDetector {
  failures = 0;
  lost = false;

  matched(): void {
    this.failures = 0;
    this.lost = false;
  }

  /**
   * Counts a rejected scan. Returns 'lost' when the engine just became lost (after a jump, or
   * lostAfter rejections), 'new-segment' when relocalising kept failing for as long again, else null.
   */
  rejected(jumped: boolean, lostAfter: number): 'lost' | 'new-segment' | null {
    this.failures++;
    if (!jumped && this.failures < lostAfter) return null;
    if (!this.lost) {
      this.lost = true;
      return 'lost';
    }
    return this.failures >= 2 * lostAfter ? 'new-segment' : null;
  }
}
