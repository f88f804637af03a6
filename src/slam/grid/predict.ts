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
 *  - stationary: where the robot was (a wheel spinning in place reports motion that is not).
 * Alternatives are only offered where the odometry gives reason to doubt it (frozen, or an
 * implausible step): where it looks sane it is the prediction, searched in its window.
 * A step faster than the robot can go (jumpSpeed, or far beyond the steps it has been making)
 * is implausible: it is tried last, with a weak prior. Without odometry (an LDS on its own, or
 * odometry that never moved): constant velocity, then stationary.
 */
import { between, compose, type Pose2 } from '../../core/pose.js';
import type { Odometry } from '../../core/types.js';
import type { PriorWeights, SearchWindow } from './match-grid.js';
import { OdometryErrorModel, stepMotion, type OdometryErrorParams } from './odometry-error.js';
import type { GridSlamParams } from './params.js';

export type PredictParams = Pick<
  GridSlamParams,
  | 'odometry'
  | 'jumpSpeed'
  | 'jumpAngularSpeed'
  | 'jumpDistance'
  | 'odomCalibrationMax'
  | 'odomCalibrationDecay'
  | 'searchLinearNoOdom'
  | 'searchAngularNoOdom'
  | 'priorTranslationWeightNoOdom'
  | 'priorRotationWeightNoOdom'
> &
  OdometryErrorParams;

/** What odometry says about the current scan. */
export interface OdometryStep {
  /** Odometry drives the prediction (params.odometry, and in 'auto' whether it ever moved). */
  useOdom: boolean;
  /** Odometry increment since the previous scan, in the previous odometry pose's frame; null without. */
  delta: Pose2 | null;
  /** The increment is too long or too fast to be wheel motion (implausible: tried last, weakly). */
  jumped: boolean;
  /** The odometry repeated its last report exactly while the robot had been moving (a stall, or a stop). */
  frozen: boolean;
  /** This scan's odometry pose (null without usable odometry). */
  odom: Pose2 | null;
  /** The time since the last scan is several typical scan periods (scans were lost). */
  gap: boolean;
  /** Time since the previous scan [s]; 0 for the first. */
  dt: number;
  /** One line describing the jump, when there was one. */
  warning?: string;
}

export interface Prediction {
  pose: Pose2;
  /** Calibration factors applied to the odometry's distance and turn (1 = none). */
  scale: number;
  turnScale: number;
}

export type HypothesisKind = 'odometry' | 'since-anchor' | 'constant-velocity' | 'stationary' | 'relocalised';

/** One place the robot may be, with how hard to pull toward it and how far around it to search. */
export interface Hypothesis {
  kind: HypothesisKind;
  pose: Pose2;
  window: SearchWindow;
  prior: PriorWeights;
  /** Gauss-Newton from here alone may confirm it (a plausible odometry prediction). */
  tryQuick: boolean;
}

/** Shortest time span [s] over which odometry speed is judged for jumps. */
const JUMP_MIN_DT = 0.2;
/**
 * An odometry step this many times longer (or turning more) than the longest trusted step of
 * late, plus a margin [m], [rad], is implausible: a 4-scan stall's catch-up is ~5 steps in one.
 */
const STEP_RATIO_LIMIT = 3;
const STEP_MARGIN = 0.05;
const TURN_MARGIN = 0.2;
/** Memory of "the longest trusted step of late", per scan. */
const RECENT_STEP_DECAY = 0.98;
/** The since-anchor hypothesis is offered for this many scans after odometry last agreed (stalls last ≤ 6). */
const MAX_ANCHOR_AGE = 8;
/** A scan this many typical periods after the last one comes after a gap (scans lost on the way). */
const GAP_PERIODS = 3;
/** Memory of the typical scan period, per scan; one sample counts at most this many times the current value. */
const PERIOD_DECAY = 0.9;
const PERIOD_CLIP = 3;
/**
 * Odometry calibration starts once its least-squares information (decayed Σ of squared odometry
 * increments) reaches this [m²], [rad²]: a few hundred ~10 cm steps or a dozen 0.7 m ones. With
 * small steps and decay 0.999 (Σ tends to 1000·d²) it needs steps ≳ 6 cm / 2° per matched scan, so
 * slow robots (the sims' 5 Hz × 0.3 m/s) keep raw odometry. A lower threshold (10 m or 6 rad of
 * path) starts it on ACES before the estimate settles, at +0.9 mm of local error.
 */
const CALIBRATION_MIN_METRES2 = 4;
const CALIBRATION_MIN_RADIANS2 = 1;

const ZERO: Pose2 = { x: 0, y: 0, theta: 0 };

function clampScale(s: number, max: number): number {
  return Number.isFinite(s) ? Math.min(1 + max, Math.max(1 - max, s)) : 1;
}

function isFinitePose(p: Pose2): boolean {
  return Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isFinite(p.theta);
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

/** Where the robot was when odometry last agreed with the scans: its pose and the odometry then. */
interface Anchor {
  local: Pose2;
  odom: Pose2;
  /** Scans since it was set. */
  age: number;
  /** The odometry froze or jumped since: a catch-up may repeat motion already tracked. */
  doubted: boolean;
}

/** The predict stage's state from one scan to the next: odometry, its error model, anchor, velocity, calibration. */
export class MotionPredictor {
  readonly calibration = new OdometryCalibration();
  readonly error: OdometryErrorModel;
  private lastOdom: Pose2 | null = null;
  private sawOdometryMotion = false;
  private lastStamp = NaN;
  /** Local motion per second of the last trusted match (robot frame), for constant-velocity prediction. */
  private velocity: Pose2 = ZERO;
  /** The last trusted matched step (robot frame) and the time it took (0 when unknown). */
  private lastStep: Pose2 = ZERO;
  private lastStepDt = 0;
  private anchor: Anchor | null = null;
  /** A wide search's verified place for the last scan, with the odometry then: the next scan confirms it or not. */
  private pending: { local: Pose2; odom: Pose2 | null } | null = null;
  /** Longest trusted step of late [m] and largest turn [rad] (decaying maxima). */
  private recentStep = 0;
  private recentTurn = 0;
  /** Typical time between scans [s] (0 until known). */
  private period = 0;

  constructor(private readonly P: PredictParams) {
    this.error = new OdometryErrorModel(P);
  }

  /** Reads this scan's odometry: whether to use it, its increment, and whether it is plausible. */
  observe(odometry: Odometry | null | undefined, stamp: number): OdometryStep {
    const P = this.P;
    const odomPose = odometry && odometry.pose && isFinitePose(odometry.pose) ? odometry.pose : null;
    if (odomPose && (odomPose.x !== 0 || odomPose.y !== 0 || odomPose.theta !== 0)) this.sawOdometryMotion = true;
    const useOdom = P.odometry === 'use' ? odomPose !== null : P.odometry === 'ignore' ? false : odomPose !== null && this.sawOdometryMotion;
    const dt = Number.isFinite(this.lastStamp) ? stamp - this.lastStamp : 0;
    const gap = this.period > 0 && dt > GAP_PERIODS * this.period;
    if (dt > 0) this.period = this.period === 0 ? dt : PERIOD_DECAY * this.period + (1 - PERIOD_DECAY) * Math.min(dt, PERIOD_CLIP * this.period);
    const step: OdometryStep = { useOdom, delta: null, jumped: false, frozen: false, dt, odom: useOdom ? odomPose : null, gap };
    if (useOdom && this.lastOdom && odomPose) {
      const delta = between(this.lastOdom, odomPose);
      step.delta = delta;
      const d = Math.hypot(delta.x, delta.y);
      const turn = Math.abs(delta.theta);
      step.frozen = d === 0 && delta.theta === 0 && stepMotion(this.lastStep) > 0;
      // Stamps of key-framed logs can be 10 ms apart for a whole step: judge speed over ≥ JUMP_MIN_DT.
      const span = Math.max(dt, JUMP_MIN_DT);
      const fast = dt >= 0 && (d / span > P.jumpSpeed || turn / span > P.jumpAngularSpeed);
      // Without a history of steps, a step this long is no wheel's (with one, "unlike" judges).
      const long = this.recentStep === 0 && d > P.jumpDistance;
      const unlike = this.recentStep > 0 && (d > STEP_RATIO_LIMIT * this.recentStep + STEP_MARGIN || turn > STEP_RATIO_LIMIT * this.recentTurn + TURN_MARGIN);
      if (fast || long || unlike) {
        step.jumped = true;
        step.warning = `odometry step of ${d.toFixed(2)} m, ${((delta.theta * 180) / Math.PI).toFixed(0)}° in ${dt.toFixed(2)} s is not plausible (stalled link catching up, robot picked up, or wheels slipping): the scan decides`;
      }
    }
    if (odomPose) this.lastOdom = { ...odomPose };
    return step;
  }

  /** The odometry prediction for this scan, from `local` (the previous scan's pose). */
  predict(local: Pose2, step: OdometryStep): Prediction {
    const { scale, turnScale } = this.calibration.scales(this.P.odomCalibrationMax);
    const { delta, dt } = step;
    let pose: Pose2;
    if (delta && !step.jumped) pose = compose(local, { x: delta.x * scale, y: delta.y * scale, theta: delta.theta * turnScale });
    else if (!step.useOdom && dt > 0) pose = compose(local, { x: this.velocity.x * dt, y: this.velocity.y * dt, theta: this.velocity.theta * dt });
    else pose = { ...local };
    return { pose, scale, turnScale };
  }

  /** The places the robot may be, most likely first (see the module comment). */
  hypotheses(local: Pose2, step: OdometryStep): Hypothesis[] {
    const P = this.P;
    const weak: PriorWeights = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
    const out: Hypothesis[] = [];
    const cv = this.constantVelocity(local, step.dt);
    const cvHyp: Hypothesis = { kind: 'constant-velocity', pose: cv, window: this.motionWindow(), prior: weak, tryQuick: false };
    const still: Hypothesis = { kind: 'stationary', pose: { ...local }, window: { linear: P.searchLinear, angular: P.searchAngular }, prior: weak, tryQuick: false };
    const reloc = this.pendingHypothesis(step);
    if (reloc) out.push(reloc);
    if (!step.useOdom || !step.delta || !step.odom) {
      out.push(cvHyp, still);
      return out;
    }
    const { scale, turnScale } = this.calibration.scales(P.odomCalibrationMax);
    const d = step.delta;
    const scaled = { x: d.x * scale, y: d.y * scale, theta: d.theta * turnScale };
    const odo: Hypothesis = {
      kind: 'odometry',
      pose: compose(local, scaled),
      window: this.error.window(d),
      prior: step.jumped ? weak : this.error.prior(d),
      tryQuick: !step.jumped,
    };
    const a = this.anchor;
    let sinceAnchor: Hypothesis | null = null;
    if (a && (step.frozen || step.jumped)) a.doubted = true;
    // Age 1: set at the previous scan, the same place as the odometry hypothesis.
    if (a && a.doubted && a.age > 1 && a.age <= MAX_ANCHOR_AGE) {
      const sinceOdom = between(a.odom, step.odom);
      sinceAnchor = { kind: 'since-anchor', pose: compose(a.local, sinceOdom), window: this.error.window(sinceOdom), prior: this.error.prior(sinceOdom), tryQuick: false };
    }
    if (!step.jumped) out.push(odo);
    if (sinceAnchor) out.push(sinceAnchor);
    if (step.frozen || step.jumped) out.push(cvHyp);
    // Alternatives compete only where the odometry gives reason to doubt it: along a corridor's
    // axis every pose scores alike, and a match would wander if standing still were always a candidate.
    if (step.jumped) out.push(odo, still);
    return out;
  }

  /** A wide search placed this scan at `local`: offer that place, moved by odometry, to the next scan. */
  relocalised(local: Pose2, step: OdometryStep): void {
    this.pending = { local: { ...local }, odom: step.odom ? { ...step.odom } : null };
  }

  private pendingHypothesis(step: OdometryStep): Hypothesis | null {
    const p = this.pending;
    this.pending = null;
    if (!p) return null;
    const moved = p.odom && step.odom ? between(p.odom, step.odom) : this.lastStep;
    return { kind: 'relocalised', pose: compose(p.local, moved), window: this.error.window(moved), prior: this.error.prior(moved), tryQuick: false };
  }

  /** Feeds the calibration with a confident match from `from` to `to` over odometry increment `odom`. */
  calibrate(from: Pose2, to: Pose2, odom: Pose2): void {
    this.calibration.learn(between(from, to), odom, this.P.odomCalibrationDecay);
  }

  /**
   * A match was trusted: the tracked pose went from `from` to `to`. Sets the constant velocity,
   * learns the odometry's error from a confident match (`odometryError`, null when not
   * confident), and moves the anchor to this scan when the odometry's own step agreed with the match.
   */
  trusted(from: Pose2, to: Pose2, step: OdometryStep, odometryError: { translation: number; rotation: number } | null): void {
    const moved = between(from, to);
    this.lastStep = moved;
    this.lastStepDt = step.dt > 0 ? step.dt : 0;
    if (step.dt > 0) this.velocity = { x: moved.x / step.dt, y: moved.y / step.dt, theta: moved.theta / step.dt };
    this.recentStep = Math.max(RECENT_STEP_DECAY * this.recentStep, Math.hypot(moved.x, moved.y));
    this.recentTurn = Math.max(RECENT_STEP_DECAY * this.recentTurn, Math.abs(moved.theta));
    if (!step.odom || !step.delta) return;
    const agrees = !step.jumped && this.error.agrees(step.delta, moved);
    if (odometryError && !step.jumped && !step.frozen) this.error.learn(step.delta, odometryError);
    if (agrees || !this.anchor) this.anchor = { local: { ...to }, odom: { ...step.odom }, age: 0, doubted: false };
  }

  /** No trusted match this scan (kept a prediction): constant velocity stops; the anchor stays where odometry last agreed. */
  untrusted(): void {
    this.velocity = ZERO;
  }

  /** The scan is done: the next one's dt counts from this stamp. */
  endScan(stamp: number): void {
    this.lastStamp = stamp;
    if (this.anchor) this.anchor.age++;
  }

  private constantVelocity(local: Pose2, dt: number): Pose2 {
    // Per second when both steps have sane stamps of similar length; else per scan (key-framed logs).
    const ratio = this.lastStepDt > 0 && dt > 0 ? dt / this.lastStepDt : 1;
    const k = ratio > 0.5 && ratio < 2 ? ratio : 1;
    const s = this.lastStep;
    return compose(local, { x: s.x * k, y: s.y * k, theta: s.theta * k });
  }

  /** Constant velocity errs by a share of the step itself (the robot accelerates, turns): at least the no-odometry window. */
  private motionWindow(): SearchWindow {
    const P = this.P;
    const s = this.lastStep;
    return { linear: Math.max(P.searchLinearNoOdom, 0.5 * Math.hypot(s.x, s.y)), angular: Math.max(P.searchAngularNoOdom, 0.5 * Math.abs(s.theta)) };
  }
}
