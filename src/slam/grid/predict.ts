/**
 * GridSlam's predict stage: where the robot should be at this scan before any matching.
 *
 * With odometry: the odometry increment since the previous scan, scaled by an online
 * calibration of the wheels' distance and turn factors, unless the increment is a jump (too
 * long, or faster than any wheel: the robot was picked up or its wheels spun). Without
 * odometry (an LDS on its own, or odometry that never moved): the last trusted match's motion
 * at constant velocity. `MotionPredictor` holds everything this needs from one scan to the next.
 */
import { between, compose, type Pose2 } from '../../core/pose.js';
import type { Odometry } from '../../core/types.js';
import type { GridSlamParams } from './params.js';

export type PredictParams = Pick<
  GridSlamParams,
  'odometry' | 'jumpSpeed' | 'jumpAngularSpeed' | 'jumpDistance' | 'odomCalibrationMax' | 'odomCalibrationDecay'
>;

/** What odometry says about the current scan. */
export interface OdometryStep {
  /** Odometry drives the prediction (params.odometry, and in 'auto' whether it ever moved). */
  useOdom: boolean;
  /** Odometry increment since the previous scan, in the previous odometry pose's frame; null without. */
  delta: Pose2 | null;
  /** The increment is too long or too fast to be wheel motion. */
  jumped: boolean;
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

/** Shortest time span [s] over which odometry speed is judged for jumps. */
const JUMP_MIN_DT = 0.2;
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

/** The predict stage's state from one scan to the next: last odometry and stamp, velocity, calibration. */
export class MotionPredictor {
  readonly calibration = new OdometryCalibration();
  private lastOdom: Pose2 | null = null;
  private sawOdometryMotion = false;
  private lastStamp = NaN;
  /** Local motion per second of the last trusted match (robot frame), for constant-velocity prediction. */
  private velocity: Pose2 = ZERO;

  constructor(private readonly P: PredictParams) {}

  /** Reads this scan's odometry: whether to use it, its increment, and whether it jumped. */
  observe(odometry: Odometry | null | undefined, stamp: number): OdometryStep {
    const P = this.P;
    const odomPose = odometry && odometry.pose && isFinitePose(odometry.pose) ? odometry.pose : null;
    if (odomPose && (odomPose.x !== 0 || odomPose.y !== 0 || odomPose.theta !== 0)) this.sawOdometryMotion = true;
    const useOdom = P.odometry === 'use' ? odomPose !== null : P.odometry === 'ignore' ? false : odomPose !== null && this.sawOdometryMotion;
    const dt = Number.isFinite(this.lastStamp) ? stamp - this.lastStamp : 0;
    const step: OdometryStep = { useOdom, delta: null, jumped: false, dt };
    if (useOdom && this.lastOdom && odomPose) {
      const delta = between(this.lastOdom, odomPose);
      step.delta = delta;
      const d = Math.hypot(delta.x, delta.y);
      // Stamps of key-framed logs can be 10 ms apart for a whole step: judge speed over ≥ JUMP_MIN_DT.
      const span = Math.max(dt, JUMP_MIN_DT);
      const fast = dt >= 0 && (d / span > P.jumpSpeed || Math.abs(delta.theta) / span > P.jumpAngularSpeed);
      if (d > P.jumpDistance || fast) {
        step.jumped = true;
        step.warning = `odometry jump detected (${d.toFixed(2)} m, ${((delta.theta * 180) / Math.PI).toFixed(0)}° in ${dt.toFixed(2)} s): robot picked up or wheels slipped; re-localising`;
      }
    }
    if (odomPose) this.lastOdom = { ...odomPose };
    return step;
  }

  /** The predicted local-frame pose for this scan, from `local` (the previous scan's). */
  predict(local: Pose2, step: OdometryStep): Prediction {
    const { scale, turnScale } = this.calibration.scales(this.P.odomCalibrationMax);
    const { delta, dt } = step;
    let pose: Pose2;
    if (delta && !step.jumped) pose = compose(local, { x: delta.x * scale, y: delta.y * scale, theta: delta.theta * turnScale });
    else if (!step.useOdom && dt > 0) pose = compose(local, { x: this.velocity.x * dt, y: this.velocity.y * dt, theta: this.velocity.theta * dt });
    else pose = { ...local };
    return { pose, scale, turnScale };
  }

  /** Feeds the calibration with a confident match from `from` to `to` over odometry increment `odom`. */
  calibrate(from: Pose2, to: Pose2, odom: Pose2): void {
    this.calibration.learn(between(from, to), odom, this.P.odomCalibrationDecay);
  }

  /**
   * The tracked pose moved by `step` (robot frame) over `dt`: a trusted (matched) step sets the
   * constant velocity; an untrusted one (kept prediction) stops it.
   */
  moved(step: Pose2, dt: number, trusted: boolean): void {
    if (trusted && dt > 0) this.velocity = { x: step.x / dt, y: step.y / dt, theta: step.theta / dt };
    else if (!trusted) this.velocity = ZERO;
  }

  /** The scan is done: the next one's dt counts from this stamp. */
  endScan(stamp: number): void {
    this.lastStamp = stamp;
  }
}
