/**
 * How wrong the odometry has been lately, learnt online from confident scan matches.
 *
 * The expected error of an odometry step grows with its motion m = |Δxy| + |Δθ| (metres plus
 * radians): σ = base + c·m, with one rate c for translation [m per unit of motion] and one for
 * rotation [rad per unit of motion]. Both start at `odomPriorSigmaPerMetre` (a drive with ~5 %
 * error) and follow the residuals between what odometry said and what the scan matched, with an
 * exponential memory of `odomErrorDecay` per learnt step. A robot whose wheels turn badly thus
 * ends up steered by its scans in rotation while keeping a firm prior on travel; a good one
 * keeps its scans from jittering. The prior weight pulling the matcher toward the odometry, and
 * the window it searches, are both read from this model.
 *
 * A residual is odometry error plus matching noise, and on small steps (a 5 Hz scanner at walking
 * pace: a few centimetres) the noise dominates. So the rate is fitted, not averaged: e² = s₀ + c²·m²
 * by decayed least squares over the recent steps, s₀ the matching noise (not odometry's fault), c
 * the rate. Residuals are winsorised at a few σ: one slip (a wheel spinning on a carpet edge) widens
 * the model a little; a run of them widens it a lot, which is what should happen.
 */
import { between, type Pose2 } from '../../core/pose.js';
import type { PriorWeights, SearchWindow } from './match-grid.js';
import type { GridSlamParams } from './params.js';

export type OdometryErrorParams = Pick<
  GridSlamParams,
  | 'odomPriorSigmaBase'
  | 'odomPriorSigmaPerMetre'
  | 'odomPriorGain'
  | 'odomPriorMaxWeight'
  | 'priorTranslationWeight'
  | 'priorRotationWeight'
  | 'odomErrorDecay'
  | 'searchLinear'
  | 'searchAngular'
  | 'searchLinearMax'
  | 'searchAngularMax'
>;

/** Steps with less motion than this [m + rad] are not learnt from (a standstill says nothing of the rate). */
const MIN_LEARN_MOTION = 0.01;
/** The fit starts once this much decayed Σ m⁴ [(m + rad)⁴] is in: a few dozen 0.3 m steps, or a few hundred 5 cm ones. */
const MIN_FIT_M4 = 2e-4;
/** A residual counts at most this many current σ (winsorised): outliers widen the model, they do not blow it up. */
const CLIP_SIGMAS = 3;
/** A residual within this many σ is "odometry agreed with the scan". */
const AGREE_SIGMAS = 3;
/**
 * The learnt rates stay within these multiples of the configured one. Never below it: the fit can
 * only say that odometry is worse than assumed (a fit through few, similar steps puts everything
 * in the noise term and claims perfect odometry; believing it bakes odometry's errors into the map).
 */
const MIN_RATE_SHARE = 1;
const MAX_RATE_SHARE = 12;
/** The search window covers this many σ of the expected odometry error. */
const WINDOW_SIGMAS = 3;

export interface StepSigma {
  /** Expected translation error of the step [m]. */
  translation: number;
  /** Expected rotation error of the step [rad]. */
  rotation: number;
}

export function stepMotion(step: Pose2): number {
  return Math.hypot(step.x, step.y) + Math.abs(step.theta);
}

export class OdometryErrorModel {
  /** Learnt σ per unit of motion: translation [m], rotation [rad]. */
  rateT: number;
  rateR: number;
  /** Steps learnt from so far. */
  learnt = 0;
  /** Decayed sums of the fit e² = s₀ + c²m², per component: Σ1, Σm², Σm⁴, Σe², Σe²m². */
  private readonly sums = { t: new Float64Array(5), r: new Float64Array(5) };

  constructor(private readonly P: OdometryErrorParams) {
    this.rateT = P.odomPriorSigmaPerMetre;
    this.rateR = P.odomPriorSigmaPerMetre;
  }

  sigma(step: Pose2): StepSigma {
    const m = stepMotion(step);
    const b = this.P.odomPriorSigmaBase;
    return { translation: b + this.rateT * m, rotation: b + this.rateR * m };
  }

  /** Prior weights (matcher cost units) for a prediction made from this odometry step. */
  prior(step: Pose2): PriorWeights {
    const P = this.P;
    const s = this.sigma(step);
    const wT = Math.min(P.odomPriorMaxWeight, P.odomPriorGain / (s.translation * s.translation));
    const wR = Math.min(P.odomPriorMaxWeight, P.odomPriorGain / (s.rotation * s.rotation));
    // The floors are for odometry as good as configured; odometry found worse lowers them alike.
    const shareT = (P.odomPriorSigmaPerMetre / this.rateT) ** 2;
    const shareR = (P.odomPriorSigmaPerMetre / this.rateR) ** 2;
    return { translation: Math.max(P.priorTranslationWeight * Math.min(1, shareT), wT), rotation: Math.max(P.priorRotationWeight * Math.min(1, shareR), wR) };
  }

  /** Search half-window for a prediction from this step: the configured one, widened to cover the expected error. */
  window(step: Pose2): SearchWindow {
    const P = this.P;
    const s = this.sigma(step);
    return {
      linear: Math.min(P.searchLinearMax, Math.max(P.searchLinear, WINDOW_SIGMAS * s.translation)),
      angular: Math.min(P.searchAngularMax, Math.max(P.searchAngular, WINDOW_SIGMAS * s.rotation)),
    };
  }

  /** Whether the matched step agrees with the odometry step within the model's error. */
  agrees(odomStep: Pose2, matchedStep: Pose2): boolean {
    const r = between(odomStep, matchedStep);
    const s = this.sigma(odomStep);
    return Math.hypot(r.x, r.y) <= AGREE_SIGMAS * s.translation && Math.abs(r.theta) <= AGREE_SIGMAS * s.rotation;
  }

  /**
   * Learns from one confident match of an odometry step: the translation error along the
   * directions the map pins and the rotation error [m], [rad] of the odometry's prediction
   * against the prior-free match (odometryResidual).
   */
  learn(odomStep: Pose2, error: { translation: number; rotation: number }): void {
    const P = this.P;
    const m = stepMotion(odomStep);
    if (m < MIN_LEARN_MOTION || P.odomErrorDecay >= 1) return;
    // Translation is not learnt: on small steps its residuals are mostly matching noise (fr079's
    // 13 cm steps: 2.5 cm rms against 6 mm of odometry error), and a weaker prior only adds jitter.
    void error.translation;
    this.rateR = this.fit(this.sums.r, m, error.rotation, this.rateR);
    this.learnt++;
  }

  /** Adds one residual to the decayed sums and returns the fitted rate (the current one until there is enough). */
  private fit(S: Float64Array, m: number, e: number, rate: number): number {
    const P = this.P;
    const k = P.odomErrorDecay;
    const m2 = m * m;
    // Winsorise against what the model expects now (noise plus rate): outliers count, but boundedly.
    const expected2 = this.noise2(S) + rate * rate * m2;
    const e2 = Math.min(e * e, CLIP_SIGMAS * CLIP_SIGMAS * Math.max(expected2, P.odomPriorSigmaBase * P.odomPriorSigmaBase));
    S[0] = k * S[0]! + 1;
    S[1] = k * S[1]! + m2;
    S[2] = k * S[2]! + m2 * m2;
    S[3] = k * S[3]! + e2;
    S[4] = k * S[4]! + e2 * m2;
    if (S[2]! < MIN_FIT_M4) return rate;
    // Least squares for (s₀, c²), s₀ ≥ 0: the 2×2 normal equations, else the fit through the origin.
    const det = S[0]! * S[2]! - S[1]! * S[1]!;
    let c2 = S[4]! / S[2]!;
    if (det > 1e-12 * S[0]! * S[2]!) {
      const s0 = (S[2]! * S[3]! - S[1]! * S[4]!) / det;
      if (s0 > 0) c2 = (S[0]! * S[4]! - S[1]! * S[3]!) / det;
    }
    const c = Math.sqrt(Math.max(0, c2));
    return Math.min(MAX_RATE_SHARE * P.odomPriorSigmaPerMetre, Math.max(MIN_RATE_SHARE * P.odomPriorSigmaPerMetre, c));
  }

  /** The fitted matching-noise variance s₀ [m²] or [rad²] (0 before any fit). */
  private noise2(S: Float64Array): number {
    const det = S[0]! * S[2]! - S[1]! * S[1]!;
    if (!(S[2]! >= MIN_FIT_M4) || !(det > 1e-12 * S[0]! * S[2]!)) return 0;
    return Math.max(0, (S[2]! * S[3]! - S[1]! * S[4]!) / det);
  }
}
