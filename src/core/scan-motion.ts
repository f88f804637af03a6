/**
 * Which motion to deskew a scan with (src/core/deskew.ts). The odometry between two scans
 * gives the motion over the revolution that just ended, but real odometry lies (issue 10):
 * it freezes for a few scans while the robot moves and then catches up in one step, it jumps,
 * stamps repeat or step back. Deskewing with a lie turns a distorted scan into a worse one,
 * so a motion is used only when the robot could have made it:
 *
 * - within the robot's speed limits (a catch-up of 0.5 m in 0.2 s is not a motion), and
 * - reachable from the last trusted motion within its acceleration limits over the time
 *   since (the bound grows with that time, so a wrong trusted motion cannot lock the
 *   tracker out for more than a second).
 *
 * Odometry that reports exactly the same pose while the last trusted motion could not have
 * been shed in that time is held, not a stop; when it moves again its catch-up is spread
 * over the whole hold. Whenever the odometry cannot be believed, the scan is deskewed with
 * the smallest motion the robot could be making: the last trusted one braked at the robot's
 * full deceleration since. Any motion the robot could really be making has the same sign
 * and at least that size, so the deskewed scan is never worse than the raw one (it is exact
 * if the robot did brake, and partly corrected if it kept going). The matcher's estimate,
 * when a SLAM engine has one, replaces the odometry's as the trusted motion (`correct`).
 */
import type { RobotParams } from './params.js';
import { DEFAULT_ROBOT } from './params.js';
import { between, type Pose2 } from './pose.js';
import { motionTwist, ZERO_TWIST, type PlanarTwist } from './deskew.js';

export interface MotionLimits {
  /** Fastest believable forward speed [m/s]. */
  maxSpeed: number;
  /** Fastest believable sideways speed [m/s] (a differential drive has none; slip and corrected logs some). */
  maxLateral: number;
  /** Fastest believable turn [rad/s]. */
  maxTurnRate: number;
  /** Largest believable change of forward speed [m/s²] ... */
  maxAccel: number;
  /** ... and of turn rate [rad/s²]. */
  maxTurnAccel: number;
  /** Added to the acceleration bounds for odometry noise [m/s] and [rad/s]. */
  speedTolerance: number;
  turnTolerance: number;
  /** Motion over a longer gap between scans (or a longer hold) says nothing about the last revolution [s]. */
  maxGapS: number;
}

/** Believable motion of a robot: its wheel limits, with a margin for noise and a sloppy clock. */
export function motionLimits(robot: Pick<RobotParams, 'maxWheelSpeed' | 'maxWheelAccel' | 'wheelBase'>, margin = 1.25): MotionLimits {
  return {
    maxSpeed: margin * robot.maxWheelSpeed,
    maxLateral: 0.25 * robot.maxWheelSpeed,
    maxTurnRate: (margin * 2 * robot.maxWheelSpeed) / robot.wheelBase,
    maxAccel: margin * robot.maxWheelAccel,
    maxTurnAccel: (margin * 2 * robot.maxWheelAccel) / robot.wheelBase,
    // About the noise of one scan's odometry step of the `motion` model, as speeds.
    speedTolerance: 0.03,
    turnTolerance: 0.15,
    // Six revolutions at 5 Hz: the longest stall of issue 10.
    maxGapS: 1.2,
  };
}

/** The limits of rumbo's robot (DEFAULT_ROBOT). */
export const DEFAULT_MOTION_LIMITS: Readonly<MotionLimits> = Object.freeze(motionLimits(DEFAULT_ROBOT));

export type MotionSource = 'odometry' | 'catch-up' | 'matcher' | 'previous' | 'none';

export interface ScanMotion {
  /** Twist over the revolution that ended at the scan's stamp (robot frame), its mean. */
  twist: PlanarTwist;
  /**
   * How fast the twist changed through that revolution [per s]: from the mean of the
   * revolution before when both were trusted (the wheels ramp at up to maxWheelAccel; 0.5 m/s²
   * on a 0.2 m base is 5 rad/s², 0.7° within one revolution), else 0.
   */
  accel: PlanarTwist;
  /**
   * odometry: its step; catch-up: its step spread over a hold; matcher: the SLAM estimate;
   * previous: the odometry being unbelievable, the last trusted motion braked since; none:
   * no motion known (or braked to a stop).
   */
  source: MotionSource;
  /** Why the odometry was not used, when it was not. */
  note?: string;
}

interface Stamped {
  stamp: number;
  pose: Pose2;
}

export class ScanMotionTracker {
  readonly limits: MotionLimits;
  private last: Stamped | null = null;
  /** The last odometry before a suspected hold. */
  private heldFrom: Stamped | null = null;
  private trusted: PlanarTwist | null = null;
  private trustedStamp = 0;
  /** Time between the last two scans predict() saw, 0 when unknown, and the one before. */
  private lastDt = 0;
  private prevDt = 0;
  /** The trusted motion before the last predict(): what the matcher's motion for that scan is judged against. */
  private before: { twist: PlanarTwist | null; stamp: number } = { twist: null, stamp: 0 };
  /** The odometry's twist the last predict() believed (null when it did not): what the matcher grades. */
  private lastOdometry: PlanarTwist | null = null;
  /** The last matched motion and its stamp. */
  private matched: { twist: PlanarTwist; stamp: number } | null = null;
  /** How far the odometry's twist is from the matcher's, and how much the matched twist changes between revolutions: mean squares, [translation, turn]. */
  private readonly odometryVar: [number, number];
  private readonly changeVar: [number, number];

  constructor(limits: Partial<MotionLimits> = {}) {
    this.limits = { ...DEFAULT_MOTION_LIMITS, ...limits };
    const l = this.limits;
    // Until the matcher has said otherwise: odometry as good as its tolerance, motion changing as fast as the wheels allow.
    this.odometryVar = [(l.speedTolerance / 2) ** 2, (l.turnTolerance / 2) ** 2];
    this.changeVar = [(l.maxAccel * 0.2) ** 2, (l.maxTurnAccel * 0.2) ** 2];
  }

  /** The motion of the revolution ending at `stamp`, from the odometry pose at that stamp (null or not finite: none reported). */
  predict(stamp: number, odometry: Pose2 | null | undefined): ScanMotion {
    const last = this.last;
    this.before = { twist: this.trusted, stamp: this.trustedStamp };
    this.lastOdometry = null;
    if (!odometry || !Number.isFinite(odometry.x) || !Number.isFinite(odometry.y) || !Number.isFinite(odometry.theta)) {
      // The gap to the next odometry counts from the last one reported (maxGapS decides whether it still says anything).
      this.prevDt = this.lastDt;
      this.lastDt = last && stamp > last.stamp ? stamp - last.stamp : 0;
      return this.fallback(stamp, 'no odometry for this scan');
    }
    if (!last) {
      this.last = { stamp, pose: { ...odometry } };
      return { twist: { ...ZERO_TWIST }, accel: { ...ZERO_TWIST }, source: 'none', note: 'first scan' };
    }
    const dt = stamp - last.stamp;
    this.prevDt = this.lastDt;
    this.lastDt = 0;
    if (!(dt > 0)) return this.fallback(stamp, 'the scan stamp did not advance');
    this.lastDt = dt;
    const step = between(last.pose, odometry);
    this.last = { stamp, pose: { ...odometry } };
    if (step.x === 0 && step.y === 0 && step.theta === 0) {
      // Not one tick between two scans: the robot stood still through the whole revolution, so it
      // had shed its motion by the last scan's stamp, half a revolution after the middle of the
      // one it was last trusted for (and stood still since: no ramp). Odometry that stops dead
      // faster than that is frozen, and stays so until it moves again.
      if (!this.heldFrom && this.reachable(ZERO_TWIST, last.stamp + dt / 2)) {
        const still = this.accept({ ...ZERO_TWIST }, stamp, 'odometry');
        still.accel = { ...ZERO_TWIST };
        return still;
      }
      this.heldFrom ??= last;
      return this.fallback(stamp, 'odometry held while the robot was moving');
    }
    const from = this.heldFrom && stamp - this.heldFrom.stamp <= this.limits.maxGapS ? this.heldFrom : last;
    this.heldFrom = null;
    const span = stamp - from.stamp;
    if (span > this.limits.maxGapS) return this.fallback(stamp, `no scan for ${span.toFixed(2)} s`);
    const twist = motionTwist(from === last ? step : between(from.pose, odometry), span);
    if (!this.withinSpeed(twist)) return this.fallback(stamp, 'odometry step faster than the robot can move');
    if (!this.reachable(twist, stamp)) return this.fallback(stamp, 'odometry changed faster than the robot can accelerate', twist);
    if (from !== last) return this.accept(twist, stamp, 'catch-up');
    this.lastOdometry = twist;
    return this.accept(this.fused(twist, stamp), stamp, 'odometry');
  }

  /**
   * The matcher's motion between the previous scan's pose and the last one predict() saw
   * (a relative pose in the earlier frame). Trusted from then on when the robot could have
   * made it (the same speed and acceleration test as the odometry's: a match pinned by a
   * frozen odometry's prior is no more possible than the odometry); returns the motion to
   * deskew that scan with, or null.
   */
  correct(motion: Pose2): ScanMotion | null {
    if (!this.last || !(this.lastDt > 0) || this.lastDt > this.limits.maxGapS) return null;
    const twist = motionTwist(motion, this.lastDt);
    if (!this.withinSpeed(twist) || !this.reachable(twist, this.last.stamp, this.before)) return null;
    const stamp = this.last.stamp;
    const o = this.lastOdometry;
    if (o) learn(this.odometryVar, o, twist);
    const m = this.matched;
    if (m && stamp - m.stamp > 0 && stamp - m.stamp <= 1.5 * this.lastDt) learn(this.changeVar, m.twist, twist);
    this.matched = { twist: { ...twist }, stamp };
    // A hold of the odometry stays one: its catch-up is still spread over it.
    return this.accept(twist, stamp, 'matcher', this.before);
  }

  /**
   * The odometry's twist weighed against the matcher's of the revolution just before, by how
   * wrong each has been lately: a base whose turn rate is noisy by a quarter (issue 10's rotation
   * that lies) would otherwise leave a quarter of the skew in every turning scan, a different
   * quarter each time. Good odometry (most robots) is taken as it is.
   */
  private fused(odometry: PlanarTwist, stamp: number): PlanarTwist {
    const m = this.matched;
    if (!m || m.stamp !== this.trustedStamp || !(stamp - m.stamp <= 1.5 * this.lastDt)) return odometry;
    const kv = this.changeVar[0] / (this.changeVar[0] + this.odometryVar[0]);
    const kw = this.changeVar[1] / (this.changeVar[1] + this.odometryVar[1]);
    return { vx: m.twist.vx + kv * (odometry.vx - m.twist.vx), vy: m.twist.vy + kv * (odometry.vy - m.twist.vy), w: m.twist.w + kw * (odometry.w - m.twist.w) };
  }

  reset(): void {
    this.last = null;
    this.heldFrom = null;
    this.trusted = null;
    this.lastDt = 0;
    this.before = { twist: null, stamp: 0 };
    this.lastOdometry = null;
    this.matched = null;
  }

  private accept(twist: PlanarTwist, stamp: number, source: MotionSource, from = { twist: this.trusted, stamp: this.trustedStamp }): ScanMotion {
    const accel = { ...ZERO_TWIST };
    const age = stamp - from.stamp;
    // Only from the revolution just before, as long as this one: across a gap the change is anyone's guess.
    if (from.twist && age > 0 && age <= 1.5 * this.lastDt && this.lastDt <= 1.5 * this.prevDt) {
      const l = this.limits;
      accel.vx = clamp((twist.vx - from.twist.vx) / age, l.maxAccel);
      accel.vy = clamp((twist.vy - from.twist.vy) / age, l.maxAccel);
      accel.w = clamp((twist.w - from.twist.w) / age, l.maxTurnAccel);
    }
    this.trusted = twist;
    this.trustedStamp = stamp;
    return { twist: { ...twist }, accel, source };
  }

  /**
   * The last trusted motion braked since (the least the robot can be doing). With the odometry's
   * own twist (`odometry`, believable in speed but not reachable from the trusted motion: a base
   * whose turn scale lies, a short stall's catch-up), each component is the odometry's brought
   * between the braked and the trusted value less its noise tolerance: the odometry still says
   * whether the robot slowed, and nothing beyond what the trusted motion surely was is believed.
   */
  private fallback(stamp: number, note: string, odometry?: PlanarTwist): ScanMotion {
    const tr = this.trusted;
    if (!tr) return { twist: { ...ZERO_TWIST }, accel: { ...ZERO_TWIST }, source: 'none', note };
    const l = this.limits;
    const age = Math.max(0, stamp - this.trustedStamp);
    const dv = l.maxAccel * age + l.speedTolerance;
    const twist = { vx: towardZero(tr.vx, dv), vy: towardZero(tr.vy, dv), w: towardZero(tr.w, l.maxTurnAccel * age + l.turnTolerance) };
    if (odometry) {
      // The trusted motion less its noise: the most the robot can surely be making if it kept it.
      twist.vx = between2(odometry.vx, twist.vx, towardZero(tr.vx, l.speedTolerance));
      twist.vy = between2(odometry.vy, twist.vy, towardZero(tr.vy, l.speedTolerance));
      twist.w = between2(odometry.w, twist.w, towardZero(tr.w, l.turnTolerance));
    }
    return { twist, accel: { ...ZERO_TWIST }, source: twist.vx === 0 && twist.vy === 0 && twist.w === 0 ? 'none' : 'previous', note };
  }

  private withinSpeed(t: PlanarTwist): boolean {
    const l = this.limits;
    return Math.abs(t.vx) <= l.maxSpeed && Math.abs(t.vy) <= l.maxLateral && Math.abs(t.w) <= l.maxTurnRate;
  }

  private reachable(t: PlanarTwist, stamp: number, from = { twist: this.trusted, stamp: this.trustedStamp }): boolean {
    const tr = from.twist;
    if (!tr) return true;
    const l = this.limits;
    const age = Math.max(0, stamp - from.stamp);
    return Math.abs(t.vx - tr.vx) <= l.maxAccel * age + l.speedTolerance && Math.abs(t.w - tr.w) <= l.maxTurnAccel * age + l.turnTolerance;
  }
}

/** x within ±m. */
function clamp(x: number, m: number): number {
  return x > m ? m : x < -m ? -m : x;
}

/** Memory of the odometry's and the motion's error statistics [scans]. */
const STATS_DECAY = 0.95;

/** Folds the squared difference of two twists into running mean squares [translation, turn]. */
function learn(v: [number, number], a: PlanarTwist, b: PlanarTwist): void {
  v[0] = STATS_DECAY * v[0] + (1 - STATS_DECAY) * ((a.vx - b.vx) ** 2 + (a.vy - b.vy) ** 2);
  v[1] = STATS_DECAY * v[1] + (1 - STATS_DECAY) * (a.w - b.w) ** 2;
}

/** x brought into the interval between a and b. */
function between2(x: number, a: number, b: number): number {
  return Math.min(Math.max(x, Math.min(a, b)), Math.max(a, b));
}

/** x moved towards 0 by at most d (never past it). */
function towardZero(x: number, d: number): number {
  return x > d ? x - d : x < -d ? x + d : 0;
}
