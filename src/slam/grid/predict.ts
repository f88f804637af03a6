/**
 * GridSlam's predict stage: where the robot may be at this scan before any matching.
 *
 * Real odometry lies in ways a smooth drift model never does (bench faults): it freezes for a
 * few scans and then reports the whole motion in one step, wheels spin or the robot is pushed,
 * the base turns 10 % more than it says. So the stage does not make one prediction but a few
 * hypotheses, and the match stage lets the scan decide between them:
 *  - odometry: the increment since the previous scan (scaled by the online calibration), its
 *    prior weight and search window from how wrong the odometry has been lately
 *    (OdometryErrorModel);
 *  - since-anchor: the odometry's motion since the last scan where it agreed with the match,
 *    applied to that scan's pose — right after a stall's catch-up, whose one big step repeats
 *    motion already tracked while the odometry was frozen (offered only after such a freeze or jump);
 *  - constant velocity: the last trusted matched step again (the robot kept doing what it did);
 *  - stationary: where the robot was (a wheel spinning in place reports motion that is not);
 *  - moved while frozen: a frozen report's place searched without the pull of "it stood still",
 *    counting only when the scan fits it clearly (a turn on the spot the odometry never reported).
 * Alternatives are only offered where the odometry gives reason to doubt it (frozen, or an
 * implausible step): where it looks sane it is the prediction, searched in its window.
 * A step faster than the robot can go (jumpSpeed, or far beyond the steps it has been making)
 * is implausible: it is tried last, with a weak prior. Without odometry (an LDS on its own, or
 * odometry that never moved): constant velocity, then stationary.
 */
import { between, compose, type Pose2 } from '../../core/pose.js';
import type { Odometry } from '../../core/types.js';
import type { Pivot } from './gauss-newton-matcher.js';
import type { PriorWeights, SearchWindow } from './match-grid.js';
import { OdometryErrorModel, type OdometryErrorParams, type StepSigma } from './odometry-error.js';
import { measuredStep, OdometryGuard, type OdometryStep } from '../odometry-guard.js';
import type { GridSlamParams } from './params.js';

export type PredictParams = Pick<
  GridSlamParams,
  | 'odometry'
  | 'odomTravel'
  | 'jumpSpeed'
  | 'jumpAngularSpeed'
  | 'jumpDistance'
  | 'odomCalibrationMax'
  | 'odomCalibrationDecay'
  | 'searchLinearNoOdom'
  | 'searchAngularNoOdom'
  | 'priorTranslationWeightNoOdom'
  | 'priorRotationWeightNoOdom'
  | 'quickMatchScore'
> &
  OdometryErrorParams;

export type { OdometryStep } from '../odometry-guard.js';

export interface Prediction {
  pose: Pose2;
  /** Calibration factors applied to the odometry's distance and turn (1 = none). */
  scale: number;
  turnScale: number;
}

export type HypothesisKind = 'odometry' | 'since-anchor' | 'constant-velocity' | 'stationary' | 'relocalised' | 'moved-while-frozen';

/** One place the robot may be, with how hard to pull toward it and how far around it to search. */
export interface Hypothesis {
  kind: HypothesisKind;
  pose: Pose2;
  window: SearchWindow;
  prior: PriorWeights;
  /** Gauss-Newton from here alone may confirm it (a plausible odometry prediction). */
  tryQuick: boolean;
  /** Expected error of the prediction [m], [rad] when its prior is a real belief (odometry); absent for weak guesses. */
  sigma?: StepSigma;
  /** Where the measured odometry motion behind the prediction began: its travel turns with the matched heading (gauss-newton-matcher.ts). */
  pivot?: Pivot;
  /**
   * A match from here counts only from this score, and is not looked for when one already
   * reached it: a guess that a carry would explain as well (the frozen report's place, searched
   * without its pull) must fit clearly.
   */
  needs?: number;
}

/**
 * Odometry calibration starts once its least-squares information (decayed Σ of squared odometry
 * increments) reaches this [m²], [rad²]: a few hundred ~10 cm steps or a dozen 0.7 m ones. With
 * small steps and decay 0.999 (Σ tends to 1000·d²) it needs steps ≳ 6 cm / 2° per matched scan, so
 * slow robots (the sims' 5 Hz × 0.3 m/s) keep raw odometry. A lower threshold (10 m or 6 rad of
 * path) starts it on ACES before the estimate settles, at +0.9 mm of local error.
 */
const CALIBRATION_MIN_METRES2 = 4;
const CALIBRATION_MIN_RADIANS2 = 1;

function clampScale(s: number, max: number): number {
  return Number.isFinite(s) ? Math.min(1 + max, Math.max(1 - max, s)) : 1;
}

/**
 * Online odometry calibration: the least-squares scale of matched increments over raw odometry
 * ones, translation and rotation apart (wheel radius → distance, wheel base → turn), with an
 * exponential memory because a wheel's error is steady.
 */
export class OdometryCalibration {
  /** Decayed Σ matched·odometry and Σ odometry², translation [m²] and rotation [rad²]. */
  private numT = 0;
  private denT = 0;
  private numR = 0;
  private denR = 0;

  /** Distance and turn factors to apply, clamped to 1 ± max (1 until enough information, or max = 0). */
  scales(max: number): { scale: number; turnScale: number } {
    const scale = max > 0 && this.denT >= CALIBRATION_MIN_METRES2 ? clampScale(this.numT / this.denT, max) : 1;
    const turnScale = max > 0 && this.denR >= CALIBRATION_MIN_RADIANS2 ? clampScale(this.numR / this.denR, max) : 1;
    return { scale, turnScale };
  }

  /** Adds one pair of increments: `matched` as scan matching found it, `odom` as odometry said. */
  learn(matched: Pose2, odom: Pose2, decay: number): void {
    this.numT = decay * this.numT + matched.x * odom.x + matched.y * odom.y;
    this.denT = decay * this.denT + odom.x * odom.x + odom.y * odom.y;
    this.numR = decay * this.numR + matched.theta * odom.theta;
    this.denR = decay * this.denR + odom.theta * odom.theta;
  }
}

/** The predict stage's state from one scan to the next: the odometry guard, the error model, the calibration. */
export class MotionPredictor {
  readonly calibration = new OdometryCalibration();
  readonly error: OdometryErrorModel;
  readonly guard: OdometryGuard;

  constructor(private readonly P: PredictParams) {
    this.error = new OdometryErrorModel(P);
    this.guard = new OdometryGuard(P);
  }

  /** Reads this scan's odometry: whether to use it, its increment, and whether it is plausible. */
  observe(odometry: Odometry | null | undefined, stamp: number): OdometryStep {
    return this.guard.observe(odometry, stamp);
  }

  /** The odometry prediction for this scan, from `local` (the previous scan's pose). */
  predict(local: Pose2, step: OdometryStep): Prediction {
    const { scale, turnScale } = this.calibration.scales(this.P.odomCalibrationMax);
    const { delta, dt } = step;
    const v = this.guard.velocity;
    let pose: Pose2;
    if (delta && !step.jumped) pose = compose(local, { x: delta.x * scale, y: delta.y * scale, theta: delta.theta * turnScale });
    else if (!step.useOdom && dt > 0) pose = compose(local, { x: v.x * dt, y: v.y * dt, theta: v.theta * dt });
    else pose = { ...local };
    return { pose, scale, turnScale };
  }

  /** The places the robot may be, most likely first (see the module comment). */
  hypotheses(local: Pose2, step: OdometryStep): Hypothesis[] {
    const P = this.P;
    const weak: PriorWeights = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
    const out: Hypothesis[] = [];
    const cvHyp: Hypothesis = { kind: 'constant-velocity', pose: this.guard.constantVelocity(local, step.dt), window: this.motionWindow(), prior: weak, tryQuick: false };
    const other = this.guard.constantVelocityOther(local, step.dt);
    // Constant velocity per scan and per second, when the stamps leave both plausible.
    const cv: Hypothesis[] = other ? [cvHyp, { ...cvHyp, pose: other }] : [cvHyp];
    const still: Hypothesis = { kind: 'stationary', pose: { ...local }, window: { linear: P.searchLinear, angular: P.searchAngular }, prior: weak, tryQuick: false };
    const reloc = this.guard.takePending(step);
    if (reloc) out.push({ kind: 'relocalised', pose: reloc.pose, window: this.error.window(reloc.motion), prior: this.error.prior(reloc.motion), tryQuick: false });
    if (!step.useOdom || !step.delta || !step.odom) {
      out.push(...cv, still);
      return out;
    }
    const { scale, turnScale } = this.calibration.scales(P.odomCalibrationMax);
    const d = step.delta;
    const scaled = { x: d.x * scale, y: d.y * scale, theta: d.theta * turnScale };
    // A frozen report says little of the motion: "it stood still" is then searched as widely
    // as having no odometry at all.
    const learnt = this.error.window(d);
    const turned = P.odomTravel === 'turned';
    const odo: Hypothesis = {
      kind: 'odometry',
      pose: compose(local, scaled),
      window: step.frozen ? { linear: Math.max(learnt.linear, P.searchLinearNoOdom), angular: Math.max(learnt.angular, P.searchAngularNoOdom) } : learnt,
      prior: step.jumped ? weak : this.error.prior(d),
      tryQuick: !step.jumped && !step.frozen,
      ...(step.jumped ? {} : { sigma: this.error.sigma(d), ...(turned ? { pivot: { x: local.x, y: local.y } } : {}) }),
    };
    // The motion since the anchor spans several steps: its travel turns with the heading only
    // within 3σ of its rotation error, as a multi-metre lever turned further holds nothing (ACES
    // stall seed 2's catch-up: a lookalike 5 m off at 0.61; uncapped it took it, 8 m revisits).
    const since = this.guard.sinceAnchor(step);
    let sinceHyp: Hypothesis | null = null;
    if (since) {
      const sigma = this.error.sigma(since.motion);
      const pivot = turned ? { pivot: { x: since.from.x, y: since.from.y, sigma: sigma.rotation } } : {};
      sinceHyp = { kind: 'since-anchor', pose: since.pose, window: this.error.window(since.motion), prior: this.error.prior(since.motion), tryQuick: false, sigma, ...pivot };
    }
    if (step.estimated && !step.jumped) {
      // A guessed increment (a stall spread by time): where it puts the robot is one place the
      // scan may confirm, held no more tightly than the robot keeping on as it did. At the
      // catch-up scan (a measured pose after guessed ones) the odometry's own motion since the
      // last scan it agreed on comes first: it is measured, the guess before it is not.
      const { sigma: _measured, pivot: _from, ...guess } = odo;
      if (sinceHyp && !step.estimatedPose) out.push(sinceHyp);
      out.push({ ...guess, prior: weak, tryQuick: false }, ...cv);
      return out;
    }
    if (!step.jumped) out.push(odo);
    if (sinceHyp) out.push(sinceHyp);
    if (step.frozen || step.jumped) out.push(...cv);
    // A frozen report pulls the match to "it stood still" as tightly as a step that barely moved,
    // yet the scans said the robot moves (or the stall smoother would not have held them): the
    // same window searched without that pull finds a turn on the spot that reversed, which
    // neither standing still nor constant velocity is (Intel stall seed 1, scans 392–395: 87°
    // off at 0.58 from constant velocity, while the scans fit 1.00 within the frozen window).
    // Not after a gap: the robot may have been carried, a lookalike near the old place would
    // fit as well (a lane alike along its axis: 0.81), and the verified wide search decides.
    if (step.frozen && !step.jumped && !step.gap) out.push({ kind: 'moved-while-frozen', pose: odo.pose, window: odo.window, prior: weak, tryQuick: false, needs: P.quickMatchScore });
    // Alternatives compete only where the odometry gives reason to doubt it: along a corridor's
    // axis every pose scores alike, and a match would wander if standing still were always a candidate.
    if (step.jumped) out.push(odo, still);
    return out;
  }

  /** A wide search placed this scan at `local`: offer that place, moved by odometry, to the next scan. */
  relocalised(local: Pose2, step: OdometryStep): void {
    this.guard.relocalised(local, step);
  }

  /** Feeds the calibration with a confident match from `from` to `to` over odometry increment `odom`. */
  calibrate(from: Pose2, to: Pose2, odom: Pose2): void {
    this.calibration.learn(between(from, to), odom, this.P.odomCalibrationDecay);
  }

  /**
   * A match was trusted: the tracked pose went from `from` to `to`. Constant velocity follows,
   * the odometry's error is learnt from a confident match (`odometryError`, null when not
   * confident), and the anchor moves to this scan when the odometry's own step agreed with the match.
   */
  trusted(from: Pose2, to: Pose2, step: OdometryStep, odometryError: { translation: number; rotation: number } | null, kind?: string): void {
    const agrees = step.delta !== null && this.error.agrees(step.delta, between(from, to));
    if (odometryError && measuredStep(step)) this.error.learn(step.delta!, odometryError);
    this.guard.trusted(from, to, step, agrees, kind === 'since-anchor' && this.sinceAnchorAgrees(to, step));
  }

  /**
   * The scan confirmed the odometry's measured motion since the anchor (this scan's report is
   * measured, not a stall's guess): the odometry is back in step with the scans here, whatever
   * its last increment looked like (a catch-up is implausible as one step by design).
   */
  private sinceAnchorAgrees(to: Pose2, step: OdometryStep): boolean {
    if (step.estimatedPose) return false;
    const since = this.guard.sinceAnchor(step);
    if (!since) return false;
    return this.error.agrees(since.motion, between(since.from, to));
  }

  /** No trusted match this scan (kept a prediction): constant velocity stops; the anchor stays where odometry last agreed. */
  untrusted(): void {
    this.guard.untrusted();
  }

  /** The scan is done: the next one's dt counts from this stamp. */
  endScan(stamp: number): void {
    this.guard.endScan(stamp);
  }

  /** Constant velocity errs by a share of the step itself (the robot accelerates, turns): at least the no-odometry window. */
  private motionWindow(): SearchWindow {
    const P = this.P;
    const s = this.guard.lastStep;
    return { linear: Math.max(P.searchLinearNoOdom, 0.5 * Math.hypot(s.x, s.y)), angular: Math.max(P.searchAngularNoOdom, 0.5 * Math.abs(s.theta)) };
  }
}
