/**
 * GridSlam's odometry error model: the expected error of an odometry step, σ = base + c·m for a
 * step of motion m = |Δxy| + |Δθ| (metres plus radians), with one rate c for translation [m per
 * unit of motion] and one for rotation [rad per unit of motion]. The prior weight pulling the
 * matcher toward the odometry, and the window it searches, are both read from it.
 *
 * The rotation rate is learnt online (error-rate.ts) from the prior-free residual of confident
 * matches (match.ts odometryResidual): a robot whose wheels turn badly is steered by its scans.
 * The translation rate stays as configured: on small steps its residuals are mostly matching
 * noise (fr079's 13 cm steps: 2.5 cm rms against 6 mm of odometry error), and a weaker prior
 * there only adds jitter (fr079 local 0.6 → 1.4 cm when it was learnt).
 */
import { between, type Pose2 } from '../../core/pose.js';
import { ErrorRate } from '../error-rate.js';
import { stepMotion } from '../odometry-guard.js';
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

/** A residual within this many σ is "odometry agreed with the scan". */
const AGREE_SIGMAS = 3;
/** The search window covers this many σ of the expected odometry error. */
const WINDOW_SIGMAS = 3;

export interface StepSigma {
  /** Expected translation error of the step [m]. */
  translation: number;
  /** Expected rotation error of the step [rad]. */
  rotation: number;
}

export { stepMotion };

export class OdometryErrorModel {
  private readonly rotation: ErrorRate;

  constructor(private readonly P: OdometryErrorParams) {
    this.rotation = new ErrorRate(P.odomPriorSigmaPerMetre, P.odomErrorDecay, P.odomPriorSigmaBase);
  }

  /** σ per unit of motion: translation [m] (as configured), rotation [rad] (learnt). */
  get rateT(): number {
    return this.P.odomPriorSigmaPerMetre;
  }

  get rateR(): number {
    return this.rotation.rate;
  }

  get learnt(): number {
    return this.rotation.learnt;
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
    // The rotation floor is for odometry as good as configured; found worse, the floor drops alike.
    const shareR = 1 / (this.rotation.share * this.rotation.share);
    return { translation: Math.max(P.priorTranslationWeight, wT), rotation: Math.max(P.priorRotationWeight * shareR, wR) };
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

  /** Learns from one confident match of an odometry step: its rotation error against the prior-free match [rad]. */
  learn(odomStep: Pose2, error: { translation: number; rotation: number }): void {
    this.rotation.learn(stepMotion(odomStep), error.rotation);
  }
}
