/**
 * GridSlam's match stage: aligns a scan with the older active submap; the scan decides between
 * the predict stage's hypotheses.
 *
 *  - tracking: Gauss-Newton from the first hypothesis alone when it is a plausible odometry
 *    prediction in the right basin (the quick path); else, for each hypothesis, a coarse
 *    correlative search over its window, then Gauss-Newton on the coarse and the fine grid with
 *    its prior (a hypothesis that `needs` a clear fit counts only from that score, and is skipped
 *    when one already has it); the best score wins, a near tie goes to the more likely hypothesis, unless the
 *    previous scan agrees with another good match and not with it (scan-consistency.ts). One retry
 *    over a wider window, trusting the prediction less, when even the best scores badly;
 *  - relocalising (when lost, or when no hypothesis matched): branch and bound over a wide
 *    window, accepted only when the match is verified like a loop closure (most points on walls,
 *    well constrained, no second peak) and scores clearly better than every hypothesis.
 *
 * Then `judgeMatch` says whether the result may go into the map, and `LostDetector` counts
 * the rejected scans in a row.
 */
import { angleDiff } from '../../core/angle.js';
import type { Pose2 } from '../../core/pose.js';
import { Precomputation } from './branch-and-bound.js';
import { correlativeSearch } from './correlative-search.js';
import { gaussNewtonMatch, type Pivot } from './gauss-newton-matcher.js';
import { verifyClosure } from './loop-closure.js';
import { robustPrior } from './map-opinion.js';
import { matchFields } from './probability-grid.js';
export { matchFields } from './probability-grid.js';
import type { PriorWeights, SearchWindow } from './match-grid.js';
import type { GridSlamParams } from './params.js';
import type { Hypothesis, OdometryStep } from './predict.js';
import type { ProbabilityGrid } from './probability-grid.js';
import { witness, witnessed, type PreviousScan } from './scan-consistency.js';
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
  | 'closureWindowMax'
  | 'closureMinHitShare'
  | 'closureMinOverlap'
  | 'closureMinConstraint'
  | 'closureAmbiguityRatio'
  | 'closureExclusion'
>;

export type { MatchResult } from './match-grid.js';
import type { MatchResult } from './match-grid.js';

export type { PriorWeights } from './match-grid.js';

export interface LocalMatchOptions {
  predicted: Pose2;
  window: SearchWindow;
  prior: PriorWeights;
  /** Where the odometry step behind the prediction began (gauss-newton-matcher.ts cost). */
  pivot?: Pivot;
  /** Try Gauss-Newton from the prediction alone first. */
  tryQuick: boolean;
}

export interface MatchRequest {
  /** The predict stage's hypotheses, most likely first. */
  hypotheses: Hypothesis[];
  /** The previous scan's pose (the local frame): relocalisation also searches around it. */
  local: Pose2;
  /** The engine is lost (LostDetector): relocalise instead of tracking. */
  lost: boolean;
  /** The odometry step was implausible: if no hypothesis matches, search wide at once. */
  implausible: boolean;
  /**
   * The robot may have been picked up and put down: scans were lost and the odometry did not
   * measure the motion across the gap (frozen, or a guess). A stall after a pause looks the
   * same, so the hypotheses are tracked first; but only a match on seen map counts, and if none
   * the wide search decides, over the loop-closure cap and any heading.
   */
  carried?: boolean;
  /** Odometry.unmeasured (a carry with no stamp gap?): a match short of clear competes with the verified wide search. */
  unmeasured?: boolean;
  /**
   * The previous scan was rejected, so the pose this scan is predicted from is a guess (a
   * hypothesis the scans did not confirm): a loosely anchored retry must match clearly well.
   */
  afterRejected?: boolean;
  /** The previous scan (its pose in the local frame, robot-frame points) when it was matched: hypotheses that compete must agree with it. */
  previous?: PreviousScan;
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
/** A retry's result counts from this score (true retries on the shared logs score 0.74–0.94). */
const RETRY_MIN_SCORE = 0.7;
/** The retry trusts the prediction this much less (it was off by more than the window). */
const RETRY_PRIOR_SHARE = 0.1;
/** Relocalisation when lost or when nothing matched: half-window [m], and any heading. */
const RELOCALIZE_WINDOW: SearchWindow = { linear: 2, angular: Math.PI };
/** A relocalisation must beat every tracked hypothesis by this much score: else the next scans decide. */
const RELOCALIZE_MARGIN = 0.15;
/** Scores within this of each other are a tie: the more likely hypothesis (earlier) wins. */
const HYPOTHESIS_TIE = 0.03;
/**
 * A hypothesis whose pose lies within this share of an already searched one's window adds
 * nothing: that search covered it.
 */
const COVERED_SHARE = 0.3;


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
  const gn = { prior: predicted, pivot: o.pivot, translationWeight: o.prior.translation, rotationWeight: o.prior.rotation, iterations: P.gaussNewtonIterations };
  if (o.tryQuick) {
    // A good prediction lands in the right basin; Gauss-Newton alone confirms it.
    const gq = gaussNewtonMatch(fine, pts, predicted, gn);
    const moved = Math.hypot(gq.pose.x - predicted.x, gq.pose.y - predicted.y);
    if (gq.knownScore >= P.quickMatchScore && gq.overlap >= QUICK_MIN_OVERLAP && moved < P.quickMaxCorrection && Math.abs(gq.pose.theta - predicted.theta) < P.quickMaxCorrectionAngle) {
      return { pose: gq.pose, score: gq.knownScore, overlap: gq.overlap, quick: true, information: gq.information };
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
  return { pose: gf.pose, score: gf.knownScore, overlap: gf.overlap, quick: false, information: gf.information, mapOnly: cs.pose };
}

/**
 * Wide search around each centre (branch and bound, then the loop-closure checks: most points on
 * walls and on seen cells, a well-constrained match, no second peak of similar score elsewhere).
 * The first centre that verifies wins; null when none does.
 */
export function relocalize(target: Submap, pts: Float64Array, centres: Pose2[], P: MatchParams, window: SearchWindow = RELOCALIZE_WINDOW): MatchResult | null {
  if (!target.grid || pts.length < 2 * MIN_MATCH_POINTS) return null;
  const matcher = { precomp: target.livePrecomputation((g) => new Precomputation(g)), field: matchFields(target.grid).fine };
  const few = subsample(pts, CLOSURE_POINTS);
  for (const centre of distinctCentres(centres, window)) {
    const v = verifyClosure(matcher, few, centre, window, P);
    if (!v.accepted) continue;
    const gn = { prior: v.pose, translationWeight: P.priorTranslationWeight, rotationWeight: P.priorRotationWeight, iterations: P.gaussNewtonIterations };
    const gf = gaussNewtonMatch(matchFields(target.grid).fine, pts, v.pose, gn);
    return { pose: gf.pose, score: gf.knownScore, overlap: gf.overlap, quick: false, from: 'wide-search', information: gf.information };
  }
  return null;
}

/**
 * The centres whose windows are not mostly searched already (hypotheses often lie close to the
 * last pose, and a wide window around one covers the others): each wide search costs.
 */
export function distinctCentres(centres: Pose2[], window: SearchWindow): Pose2[] {
  const out: Pose2[] = [];
  for (const c of centres) if (!out.some((o) => within(c, o, window))) out.push(c);
  return out;
}

/** `p` lies within COVERED_SHARE of the window around `centre` (a full turn covers every heading). */
function within(p: Pose2, centre: Pose2, window: SearchWindow): boolean {
  if (Math.hypot(p.x - centre.x, p.y - centre.y) > COVERED_SHARE * window.linear) return false;
  return window.angular >= Math.PI || Math.abs(angleDiff(p.theta, centre.theta)) <= COVERED_SHARE * window.angular;
}

/** `p` lies in the window searched around hypothesis `h` (a square of translations, an arc of headings). */
function withinWindow(p: Pose2 | undefined, h: Hypothesis): boolean {
  if (!p) return false;
  const inside = Math.max(Math.abs(p.x - h.pose.x), Math.abs(p.y - h.pose.y)) <= h.window.linear;
  return inside && Math.abs(angleDiff(p.theta, h.pose.theta)) <= h.window.angular;
}

function covered(h: Hypothesis, searched: Hypothesis[]): boolean {
  return searched.some((s) => within(h.pose, s.pose, s.window));
}

/**
 * Which of two results is better: one on enough seen map beats one looking into new space
 * (little overlap says nothing about where the scan is); else the higher score, by more than a
 * tie (a near tie goes to `a`, the more likely hypothesis).
 */
export function better(b: MatchResult, a: MatchResult | null, P: Pick<MatchParams, 'minOverlap'>): boolean {
  if (!a) return true;
  const aSeen = a.overlap >= P.minOverlap;
  const bSeen = b.overlap >= P.minOverlap;
  if (aSeen !== bSeen) return bSeen;
  return bSeen && b.score > a.score + HYPOTHESIS_TIE;
}

/**
 * The score a retry over the wider window must reach. A wide, loosely anchored search finds
 * something passable almost anywhere (0.57 in a cluttered room 1 m off): it must match well, and
 * clearly well after an implausible step or a rejected scan (ACES kidnap seed 3: 180° turned
 * round in a corridor at 0.72). Within the hypothesis's own window it is that search done better
 * (its correlative step missed the peak, or a local optimum held it): the usual score will do
 * (ACES turn seed 2: three scans in a row 0.2 m and 3° from their retries, each rejected at
 * 0.34–0.48, and the robot lost), unless the scan before was rejected. That scan was kept where
 * the prediction put it, so this one's prediction is chained from a pose no scan confirmed, and
 * a passable fit near it proves little (Intel kidnap seed 1: carried 1.96 m with no stamp gap,
 * scan 744 rejected, scan 745 retried at 0.54 about 1.9 m along the corridor from the truth,
 * and 45 scans followed it).
 */
function retryNeeds(inWindow: boolean, req: MatchRequest, P: MatchParams): number {
  if (inWindow) return req.afterRejected ? Math.max(P.minMatchScore, RETRY_MIN_SCORE) : P.minMatchScore;
  return req.implausible || req.afterRejected ? P.quickMatchScore : Math.max(P.minMatchScore, RETRY_MIN_SCORE);
}

/**
 * Tracking: each hypothesis searched in its window (the first may take the quick path); the best
 * result wins (see better).
 */
function track(grid: ProbabilityGrid, pts: Float64Array, hypotheses: Hypothesis[], P: MatchParams, previous?: PreviousScan): { best: MatchResult | null; bestOf: Hypothesis | null; quick: boolean } {
  let best: MatchResult | null = null;
  let bestOf: Hypothesis | null = null;
  const searched: Hypothesis[] = [];
  const good: { pose: Pose2; r: MatchResult; h: Hypothesis }[] = [];
  for (const h of hypotheses) {
    if (h.needs !== undefined ? best !== null && best.score >= h.needs : covered(h, searched)) continue;
    let r = matchLocal(grid, pts, { predicted: h.pose, window: h.window, prior: h.prior, pivot: h.pivot, tryQuick: searched.length === 0 && h.tryQuick }, P);
    searched.push(h);
    if (r && h.needs !== undefined && r.score < h.needs) r = null;
    if (r?.quick) return { best: { ...r, from: h.kind }, bestOf: h, quick: true };
    if (r && r.overlap >= P.minOverlap && r.score >= P.minMatchScore) good.push({ pose: r.pose, r: { ...r, from: h.kind }, h });
    if (r && better(r, best, P)) {
      best = { ...r, from: h.kind };
      bestOf = h;
    }
  }
  // Good matches at different places: the previous scan may say which (scan-consistency.ts).
  const agreed = previous && best ? witnessed(good, best.pose, witness(previous, pts)) : null;
  return agreed ? { best: agreed.r, bestOf: agreed.h, quick: false } : { best, bestOf, quick: false };
}

/** The whole stage: track the points (robot frame, packed) against the target submap, or relocalise. */
export function matchScan(target: Submap, pts: Float64Array, req: MatchRequest, P: MatchParams): MatchOutcome {
  const grid = target.grid!;
  let best: MatchResult | null = null;
  let quick = false;
  let note: string | undefined;
  // Lost: only a wide search's place, moved by odometry, is worth tracking (the next scan confirms it).
  const hypotheses = req.lost ? req.hypotheses.filter((h) => h.kind === 'relocalised') : req.hypotheses;
  const strict = req.lost || req.carried === true;
  if (hypotheses.length > 0) {
    const t = track(grid, pts, hypotheses, P, req.lost || req.afterRejected ? undefined : req.previous);
    best = t.best && t.bestOf ? robustPrior(grid, pts, t.best, t.bestOf, P) : t.best;
    quick = t.quick;
    const h = t.bestOf;
    if (!strict && best && h && best.overlap >= P.minOverlap && best.score < P.minMatchScore) {
      // Every hypothesis was off by more than its window (a slip): one retry over a wider one,
      // trusting it less. Not after a possible carry: the verified wide search does that job
      // (a loosely anchored retry took a corridor junction 86° off for the put-down place).
      const wide = { linear: h.window.linear * RETRY_WIDEN, angular: Math.min(RETRY_MAX_ANGULAR, h.window.angular * RETRY_WIDEN) };
      const weak = { translation: h.prior.translation * RETRY_PRIOR_SHARE, rotation: h.prior.rotation * RETRY_PRIOR_SHARE };
      const retry = matchLocal(grid, pts, { predicted: h.pose, window: wide, prior: weak, tryQuick: false }, P);
      const inWindow = withinWindow(retry?.pose, h);
      if (retry && retry.score > best.score && retry.score >= retryNeeds(inWindow, req, P) && retry.overlap >= P.minOverlap) {
        best = { ...retry, from: h.kind };
        note = inWindow ? 'matched on a wider search, within the first window (the first search stopped short of the peak)' : 'matched on a wider search (odometry off by more than the window)';
      }
    }
    if (best?.from === 'relocalised' && best.score >= P.minMatchScore) note ??= `re-localised in the map (score ${best.score.toFixed(2)}, confirmed by a second scan)`;
    else if (best && best.from !== 'odometry' && best.score >= P.minMatchScore) note ??= `matched from the ${best.from} hypothesis`;
  }
  const seen = best !== null && best.overlap >= P.minOverlap;
  // When lost, only a match on seen map counts: looking into new space says nothing of where the robot is.
  // After a possible carry a passable score is not enough: a wrong place scores 0.5–0.7 (bench faults).
  const needed = req.carried ? P.quickMatchScore : P.minMatchScore;
  const good = best !== null && (seen ? best.score >= needed : !strict);
  if (strict && !good) best = null;
  const unclear = req.unmeasured === true && (best?.score ?? 0) < P.quickMatchScore;
  if ((!good && (strict || req.implausible)) || unclear) {
    const centres = [...req.hypotheses.map((h) => h.pose), req.local];
    const window = req.carried || req.unmeasured ? { linear: P.closureWindowMax, angular: Math.PI } : RELOCALIZE_WINDOW;
    const r = relocalize(target, pts, centres, P, window);
    if (r && r.score >= (best?.score ?? 0) + RELOCALIZE_MARGIN) {
      return { result: r, quick: false, note: `a wide search found a verified place (score ${r.score.toFixed(2)}): the next scan must confirm it` };
    }
  }
  return { result: best, quick, note };
}

export interface MatchVerdict {
  /** The scan may be inserted and its pose trusted. */
  accepted: boolean;
  /** Too few points on seen cells to judge (new space): accepted, but the prediction weighs more. */
  littleOverlap: boolean;
}

/**
 * A bad match is not written into the map; one that barely overlaps the map is not judged by its
 * score, and is kept on its prediction only while tracking holds (`afterRejected` false). After a
 * rejected scan the prediction is unconfirmed, and a scan that misses the map from it is more
 * likely misplaced than looking into new space (ACES kidnap seed 3: a freeze hid a 1.1 m, 65°
 * carry; the scan after the rejected one fell 92 % on unseen cells and grew a wrong map there).
 */
export function judgeMatch(result: MatchResult | null, P: Pick<GridSlamParams, 'minOverlap' | 'minMatchScore'>, afterRejected = false): MatchVerdict {
  const littleOverlap = result !== null && result.overlap < P.minOverlap;
  const accepted = result !== null && (littleOverlap ? !afterRejected : !(result.score < P.minMatchScore));
  return { accepted, littleOverlap };
}

/** Rejected scans in a row, and whether the engine is lost (then it relocalises instead of tracking). */
export class LostDetector {
  failures = 0;
  lost = false;
  /** Lost since a scan that may have been carried: the wide search keeps the carry's window. */
  carried = false;

  matched(): void {
    this.failures = 0;
    this.lost = false;
    this.carried = false;
  }

  /** A scan after a possible carry was rejected: until a match, search as widely as for it. */
  carryRejected(): void {
    this.carried = true;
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
