/**
 * What both SLAM engines need to not believe impossible odometry (bench faults): each scan's
 * odometry step read and judged, and the places the robot may be when that step is in doubt.
 *
 * Real odometry freezes for a few scans and then reports the whole motion in one step (a stalled
 * serial link catching up), repeats a pose while the robot moves, or jumps when the robot is
 * picked up. So a step is *implausible* when it is faster than any wheel (jumpSpeed over a sane
 * time span), or far longer than the steps the robot has been making (STEP_RATIO_LIMIT), or, with
 * no history yet, longer than jumpDistance; it is *frozen* when it repeats the last report exactly
 * while the robot had been moving. The guard keeps what the alternatives need:
 *  - the anchor: the last scan where odometry agreed with the scans, and the odometry then. After
 *    a freeze, the odometry's motion since the anchor, applied at the anchor's pose, is where the
 *    robot is — right after a catch-up, whose one big step repeats motion already tracked;
 *  - the last trusted step (constant velocity: the robot kept doing what it did);
 *  - a wide search's place waiting for the next scan to confirm it (GridSlam).
 * Each engine scores the candidates against its own map; the scan decides.
 *
 * Pure state machine: no map, no I/O, no clock.
 */
import { between, compose, type Pose2 } from '../core/pose.js';
import type { Odometry } from '../core/types.js';

export type OdometryMode = 'auto' | 'use' | 'ignore';

export interface OdometryGuardParams {
  /** 'use' odometry, 'ignore' it (LDS without wheels), or 'auto': ignore while it is absent / identity. */
  odometry: OdometryMode;
  /** Odometry faster than this is no wheel's [m/s], [rad/s]. */
  jumpSpeed: number;
  jumpAngularSpeed: number;
  /** Before any trusted step, an odometry step longer than this is no wheel's [m]. */
  jumpDistance: number;
}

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
  /** Time since the previous scan [s]; 0 for the first. */
  dt: number;
  /** This scan's odometry pose (null without usable odometry). */
  odom: Pose2 | null;
  /** The time since the last scan is several typical scan periods (scans were lost). */
  gap: boolean;
  /**
   * The increment is a guess, not a measurement: this scan's odometry was estimated
   * (Odometry.estimated), or the previous one was, so the increment starts from a guess.
   */
  estimated: boolean;
  /** This scan's odometry pose itself was estimated (not only the one before it). */
  estimatedPose: boolean;
  /** The odometry did not measure the motion to this scan although the scans moved (Odometry.unmeasured). */
  unmeasured: boolean;
  /** One line describing an implausible step, when there was one. */
  warning?: string;
}

/** Shortest time span [s] over which odometry speed is judged (key-framed logs stamp whole steps 10 ms apart). */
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
/**
 * The since-anchor candidate is offered for this many scans after odometry last agreed: stalls
 * last ≤ 6 scans, and the stall smoother holds ≤ 8 before the catch-up scan.
 */
const MAX_ANCHOR_AGE = 10;
/** A scan this many typical periods after the last one comes after a gap (scans lost on the way). */
const GAP_PERIODS = 3;
/** Memory of the typical scan period, per scan; one sample counts at most this many times the current value. */
const PERIOD_DECAY = 0.9;
const PERIOD_CLIP = 3;

/** The typical time between scans, and whether a scan came after a gap (GAP_PERIODS of it). */
export class ScanPeriod {
  /** Typical time between scans [s] (0 until known). */
  private period = 0;

  /** Takes the time since the last scan [s]; true when it is a gap. */
  observe(dt: number): boolean {
    const gap = this.period > 0 && dt > GAP_PERIODS * this.period;
    if (dt > 0) this.period = this.period === 0 ? dt : PERIOD_DECAY * this.period + (1 - PERIOD_DECAY) * Math.min(dt, PERIOD_CLIP * this.period);
    return gap;
  }
}

/** Constant velocity is per second when the two steps' durations are within this ratio, else per scan. */
const SANE_DT_RATIO = 2;
/**
 * Up to this ratio the other reading is offered too, and the scan decides: one lost scan doubles a
 * step's time, give or take the stamps' jitter, so at a ratio near 2 "the same step" and "the same
 * speed" are both plausible (ACES `kidnap` seed 1, scan 37: carried on at its speed over 4.9 s, one
 * scan lost; per scan put it 1 m down the corridor of 2, where "it stood still" then matched best).
 * Beyond, the scans came after a gap (GAP_PERIODS).
 */
const OTHER_DT_RATIO = 3;
/** The readings are one when the durations are this close (ratio within 1 ± this). */
const SAME_DT = 0.25;

const ZERO: Pose2 = Object.freeze({ x: 0, y: 0, theta: 0 });

export function isFinitePose(p: Pose2): boolean {
  return Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isFinite(p.theta);
}

/** The step is wheel motion the odometry measured: plausible, not frozen, not a wrapper's guess (it may teach error models). */
export function measuredStep(step: OdometryStep): boolean {
  return step.delta !== null && !step.jumped && !step.frozen && !step.estimated;
}

/** Motion of a step in metres plus radians (the odometry error models' unit). */
export function stepMotion(step: Pose2): number {
  return Math.hypot(step.x, step.y) + Math.abs(step.theta);
}

interface Anchor {
  local: Pose2;
  odom: Pose2;
  /** Scans since it was set. */
  age: number;
  /** The odometry froze or jumped since: a catch-up may repeat motion already tracked. */
  doubted: boolean;
}

export class OdometryGuard {
  private lastOdom: Pose2 | null = null;
  private lastEstimated = false;
  private sawOdometryMotion = false;
  private lastStamp = NaN;
  /** Motion per second of the last trusted step (robot frame); zero after an untrusted one. */
  velocity: Pose2 = ZERO;
  /** The last trusted step (robot frame) and the time it took (0 when unknown). */
  lastStep: Pose2 = ZERO;
  private lastStepDt = 0;
  private anchor: Anchor | null = null;
  private pending: { local: Pose2; odom: Pose2 | null } | null = null;
  /** Longest trusted step of late [m] and largest turn [rad] (decaying maxima). */
  private recentStep = 0;
  private recentTurn = 0;
  private readonly period = new ScanPeriod();

  constructor(private readonly P: OdometryGuardParams) {}

  /** Reads this scan's odometry: whether to use it, its increment, and whether it is plausible. */
  observe(odometry: Odometry | null | undefined, stamp: number): OdometryStep {
    const P = this.P;
    const odomPose = odometry && odometry.pose && isFinitePose(odometry.pose) ? odometry.pose : null;
    if (odomPose && (odomPose.x !== 0 || odomPose.y !== 0 || odomPose.theta !== 0)) this.sawOdometryMotion = true;
    const useOdom = P.odometry === 'use' ? odomPose !== null : P.odometry === 'ignore' ? false : odomPose !== null && this.sawOdometryMotion;
    const dt = Number.isFinite(this.lastStamp) && Number.isFinite(stamp) ? stamp - this.lastStamp : 0;
    const gap = this.period.observe(dt);
    const estimated = odometry?.estimated === true;
    const step: OdometryStep = { useOdom, delta: null, jumped: false, frozen: false, dt, odom: useOdom ? odomPose : null, gap, estimated: estimated || this.lastEstimated, estimatedPose: estimated, unmeasured: odometry?.unmeasured === true };
    this.lastEstimated = estimated;
    if (useOdom && this.lastOdom && odomPose) {
      const delta = between(this.lastOdom, odomPose);
      step.delta = delta;
      const d = Math.hypot(delta.x, delta.y);
      const turn = Math.abs(delta.theta);
      step.frozen = d === 0 && delta.theta === 0 && stepMotion(this.lastStep) > 0;
      const span = Math.max(dt, JUMP_MIN_DT);
      const fast = dt >= 0 && (d / span > P.jumpSpeed || turn / span > P.jumpAngularSpeed);
      const long = this.recentStep === 0 && d > P.jumpDistance;
      const unlike = this.recentStep > 0 && (d > STEP_RATIO_LIMIT * this.recentStep + STEP_MARGIN || turn > STEP_RATIO_LIMIT * this.recentTurn + TURN_MARGIN);
      if (fast || long || unlike) {
        step.jumped = true;
        step.warning = `odometry step of ${d.toFixed(2)} m, ${((delta.theta * 180) / Math.PI).toFixed(0)}° in ${dt.toFixed(2)} s is not plausible (stalled link catching up, robot picked up, or wheels slipping): the scan decides`;
      }
      if (this.anchor && (step.frozen || step.jumped || step.estimated)) this.anchor.doubted = true;
    }
    if (odomPose) this.lastOdom = { ...odomPose };
    return step;
  }

  /** The robot kept doing what it did: the last trusted step again (per second when the stamps allow). */
  constantVelocity(local: Pose2, dt: number): Pose2 {
    const ratio = this.dtRatio(dt);
    return this.lastStepTimes(local, ratio > 1 / SANE_DT_RATIO && ratio < SANE_DT_RATIO ? ratio : 1);
  }

  /** The other reading of constant velocity (per scan where the first is per second, or the reverse), when both are plausible and differ; else null. */
  constantVelocityOther(local: Pose2, dt: number): Pose2 | null {
    const ratio = this.dtRatio(dt);
    if (Math.abs(ratio - 1) <= SAME_DT || ratio <= 1 / OTHER_DT_RATIO || ratio >= OTHER_DT_RATIO) return null;
    return this.lastStepTimes(local, ratio > 1 / SANE_DT_RATIO && ratio < SANE_DT_RATIO ? 1 : ratio);
  }

  private dtRatio(dt: number): number {
    return this.lastStepDt > 0 && dt > 0 ? dt / this.lastStepDt : 1;
  }

  private lastStepTimes(local: Pose2, k: number): Pose2 {
    const s = this.lastStep;
    return compose(local, { x: s.x * k, y: s.y * k, theta: s.theta * k });
  }

  /**
   * After a freeze or an implausible step: the odometry's motion since the scan where it last
   * agreed, applied to that scan's pose (null when there is no such doubt, or it is too old).
   */
  sinceAnchor(step: OdometryStep): { pose: Pose2; motion: Pose2; from: Pose2 } | null {
    const a = this.anchor;
    // Age 1: set at the previous scan, the same place as the odometry candidate.
    if (!a || !step.odom || !a.doubted || a.age <= 1 || a.age > MAX_ANCHOR_AGE) return null;
    const motion = between(a.odom, step.odom);
    return { pose: compose(a.local, motion), motion, from: a.local };
  }

  /** A wide search placed this scan at `local`: offered, moved by odometry, to the next scan (once). */
  relocalised(local: Pose2, step: OdometryStep): void {
    this.pending = { local: { ...local }, odom: step.odom ? { ...step.odom } : null };
  }

  /** The pending wide-search place moved to this scan (and forgotten), or null. */
  takePending(step: OdometryStep): { pose: Pose2; motion: Pose2 } | null {
    const p = this.pending;
    this.pending = null;
    if (!p) return null;
    const motion = p.odom && step.odom ? between(p.odom, step.odom) : this.lastStep;
    return { pose: compose(p.local, motion), motion };
  }

  /**
   * The scans placed the robot from `from` to `to`: constant velocity follows, and the anchor
   * moves to this scan when the odometry's own step agreed (`agrees`), or its measured motion
   * since the anchor did (`sinceAgrees`: a catch-up confirmed), or when there is none yet.
   */
  trusted(from: Pose2, to: Pose2, step: OdometryStep, agrees: boolean, sinceAgrees = false): void {
    const moved = between(from, to);
    this.lastStep = moved;
    this.lastStepDt = step.dt > 0 ? step.dt : 0;
    if (step.dt > 0) this.velocity = { x: moved.x / step.dt, y: moved.y / step.dt, theta: moved.theta / step.dt };
    this.recentStep = Math.max(RECENT_STEP_DECAY * this.recentStep, Math.hypot(moved.x, moved.y));
    this.recentTurn = Math.max(RECENT_STEP_DECAY * this.recentTurn, Math.abs(moved.theta));
    if (!step.odom || !step.delta) return;
    // A guessed increment agreeing with the scans says nothing of the odometry: the anchor stays.
    if ((agrees && !step.jumped && !step.estimated) || sinceAgrees || !this.anchor) this.anchor = { local: { ...to }, odom: { ...step.odom }, age: 0, doubted: false };
  }

  /** No trusted placement this scan (a prediction was kept): the per-second velocity stops; the anchor stays. */
  untrusted(): void {
    this.velocity = ZERO;
  }

  /** The scan is done: the next one's dt counts from this stamp. */
  endScan(stamp: number): void {
    if (Number.isFinite(stamp)) this.lastStamp = stamp;
    if (this.anchor) this.anchor.age++;
  }
}
