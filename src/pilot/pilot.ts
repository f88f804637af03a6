/**
 * The Pilot: the closed loop of DESIGN.md, one step per laser revolution (the robot's scan
 * clock is the loop's fixed clock): scan in → SLAM update → planner step → acceleration
 * limit → safety layer → wheel command out. No DOM and no Node APIs, so the same code runs in a Web Worker and
 * in Node; every step returns a plain-data PilotFrame (frame.ts).
 *
 * Frames: the goal is given in the MAP frame (the start pose's frame; for a scene,
 * map = inverse(scene.start) ⊕ world, see worldToMap). Odometry is reported relative to
 * its first reading, truth relative to `worldFromMap` (default: the first true pose).
 *
 * Modes: `auto` (the planner drives) and `teleop` (the user's wheel command drives, still
 * through the safety layer unless disabled; SLAM keeps running, there is no outcome
 * except a collision count).
 */
import type { Planner, PlannerOutput, Robot, RobotSample, SlamEngine, SlamUpdate } from '../core/contracts.js';
import { limitAcceleration, wheelsToTwist } from '../core/drive.js';
import { DEFAULT_SCAN_PERIOD } from '../core/params.js';
import { between, compose, inverse, type Point2, type Pose2 } from '../core/pose.js';
import { isSwept, STOP, type DriveCommand, type Scan } from '../core/types.js';
import { deskewScan } from '../core/deskew.js';
import { motionLimits, ScanMotionTracker, type ScanMotion } from '../core/scan-motion.js';
import type { OutcomeKind, PilotFrame, PilotOutcome } from './frame.js';
import { MetricsCounter } from './metrics.js';
import { applySafety, DEFAULT_SAFETY, RecentObstacles, type SafetyOptions } from './safety.js';
import { DEFAULT_STUCK, StuckDetector, type StuckOptions } from './stuck.js';

/** Below these the planner is not asking to move (stuck detection waits) [m/s], [rad/s]. */
const MOVING_SPEED = 0.01;
const MOVING_TURN_RATE = 0.05;

export interface PilotOptions {
  robot: Robot;
  slam: SlamEngine;
  /** Needed in auto mode; teleop works without. */
  planner?: Planner;
  /** Goal in the MAP frame [m]; null = none yet (teleop, or set later with setGoal). */
  goal?: Point2 | null;
  /** World pose of the map origin (scene.start); default the first true pose, if any. */
  worldFromMap?: Pose2;
  mode?: 'auto' | 'teleop';
  safety?: Partial<SafetyOptions> | false;
  stuck?: Partial<StuckOptions> | false;
  /** End the mission at the first wall contact (auto mode). Default true. */
  stopOnCollision?: boolean;
  /** Called with each frame (e.g. a recorder). */
  onFrame?: (frame: PilotFrame, sample: { odometryRaw: Pose2; truthWorld?: Pose2 }) => void;
}

/** What one step saw: the scan, SLAM's answer and the poses it implies (map frame). */
interface Seen {
  scan: Scan;
  /** The scan deskewed to its stamp (the scan itself when instantaneous): what the planner and the safety layer read. */
  deskewed: Scan;
  motion: ScanMotion | null;
  time: number;
  dt: number;
  upd: SlamUpdate;
  est: Pose2;
  odo: Pose2;
  truth: Pose2 | undefined;
  /** Obstacle points of the last scans in the robot's frame now, for the safety layer. */
  remembered: Float64Array | undefined;
}

/** What one step decided: the request (planner or teleop), the command sent and why. */
interface Decision {
  requested: DriveCommand;
  cmd: DriveCommand;
  out: PlannerOutput | null;
  note?: string;
  safety?: string;
}

export class Pilot {
  readonly robot: Robot;
  readonly slam: SlamEngine;
  planner: Planner | undefined;
  private goal: Point2 | null;
  private mode: 'auto' | 'teleop';
  private readonly safety: SafetyOptions | null;
  private readonly recent: RecentObstacles | null;
  private readonly stuck: StuckDetector | null;
  private readonly stopOnCollision: boolean;
  private readonly onFrame: PilotOptions['onFrame'];
  private worldFromMap: Pose2 | undefined;
  private mapFromWorld: Pose2 | undefined;
  private odom0: Pose2 | null = null;
  private t0: number | null = null;
  /** The command last sent to the robot: the acceleration limit ramps from it. */
  private lastCmd: DriveCommand = STOP;
  private lastTime: number | null = null;
  private teleopCmd: DriveCommand = STOP;
  private result: PilotOutcome | null = null;
  private readonly counts = new MetricsCounter();
  private lastFrame: PilotFrame | null = null;
  /** The motion each swept scan is deskewed with for the planner and the safety layer. */
  private readonly motion: ScanMotionTracker;
  private lastEst: Pose2 | null = null;
  /** Online estimates, odometry and truth (map frame), one per step, for ATE. */
  readonly estimates: Pose2[] = [];
  readonly odometries: Pose2[] = [];
  readonly truths: Pose2[] = [];
  readonly stamps: number[] = [];

  constructor(o: PilotOptions) {
    this.robot = o.robot;
    this.slam = o.slam;
    this.planner = o.planner;
    this.goal = o.goal ?? null;
    this.mode = o.mode ?? 'auto';
    this.safety = o.safety === false ? null : { ...DEFAULT_SAFETY, ...(o.safety ?? {}) };
    this.stuck = o.stuck === false ? null : new StuckDetector({ ...DEFAULT_STUCK, ...(o.stuck ?? {}) });
    this.stopOnCollision = o.stopOnCollision ?? true;
    this.onFrame = o.onFrame;
    if (o.worldFromMap) this.setWorldFromMap(o.worldFromMap);
    const limits = motionLimits(o.robot.params);
    this.motion = new ScanMotionTracker(limits);
    // Twice a scan period's fastest motion between two steps (a dropped scan), and a little more.
    this.recent = this.safety
      ? new RecentObstacles(
          this.safety.memoryScans,
          { distance: 2 * limits.maxSpeed * DEFAULT_SCAN_PERIOD + 0.05, angle: 2 * limits.maxTurnRate * DEFAULT_SCAN_PERIOD + 0.1 },
          o.robot.params.bodyRadius,
        )
      : null;
  }

  private setWorldFromMap(p: Pose2): void {
    this.worldFromMap = { ...p };
    this.mapFromWorld = inverse(p);
  }

  /** The goal in the map frame; a new goal restarts the mission (outcome cleared, planner reset). */
  setGoal(goal: Point2 | null): void {
    this.goal = goal ? { x: goal.x, y: goal.y } : null;
    this.result = null;
    this.planner?.reset();
    this.stuck?.reset();
  }

  setMode(mode: 'auto' | 'teleop'): void {
    if (mode === this.mode) return;
    this.mode = mode;
    this.teleopCmd = STOP;
    this.planner?.reset();
    this.stuck?.reset();
    if (mode === 'auto') this.result = null;
  }

  /** The user's wheel command in teleop mode, held until the next call. */
  teleop(cmd: DriveCommand): void {
    this.teleopCmd = finite(cmd) ? { left: cmd.left, right: cmd.right } : STOP;
  }

  get outcome(): PilotOutcome | null {
    return this.result;
  }

  get frame(): PilotFrame | null {
    return this.lastFrame;
  }

  /** Ends the mission now (the user pressed stop) and stops the wheels. */
  abort(reason = 'stopped by the user'): void {
    this.finish('stopped', reason);
  }

  private finish(kind: OutcomeKind, reason: string): void {
    if (!this.result) this.result = { kind, reason };
    this.lastCmd = STOP;
    this.robot.stop();
  }

  /** One loop iteration. After an outcome it keeps SLAM running with the wheels stopped. */
  async step(): Promise<PilotFrame> {
    try {
      return await this.stepOnce();
    } catch (e) {
      // A robot link, SLAM or planner that fails mid-step: the wheels stop before the error goes on.
      this.lastCmd = STOP;
      try {
        this.robot.stop();
      } catch {
        // The robot is gone too: nothing to stop.
      }
      throw e;
    }
  }

  private async stepOnce(): Promise<PilotFrame> {
    const sample = await this.robot.next();
    if (sample.kind === 'disconnected') {
      this.finish('disconnected', `robot gone: ${sample.reason}`);
      if (this.lastFrame) {
        const f = { ...this.lastFrame, outcome: this.result!, command: { ...STOP } };
        this.lastFrame = f;
        return f;
      }
      throw new Error(`robot gone before the first scan: ${sample.reason}`);
    }
    const seen = this.observe(sample);
    const d = this.decide(seen);
    if (this.result) this.robot.stop();
    else this.robot.drive(d.cmd);
    this.lastCmd = d.cmd;
    const frame = this.buildFrame(seen, d);
    this.lastFrame = frame;
    this.onFrame?.(frame, { odometryRaw: { ...sample.odometry.pose }, ...(sample.truth ? { truthWorld: { ...sample.truth.pose } } : {}) });
    return frame;
  }

  /** The clock, SLAM, and the record of estimate, odometry and truth for one sample. */
  private observe(sample: RobotSample): Seen {
    const { scan, odometry } = sample;
    this.t0 ??= scan.stamp;
    const time = scan.stamp - this.t0;
    const dt = this.lastTime === null ? 0 : Math.max(0, time - this.lastTime);
    this.lastTime = time;
    const upd = this.slam.update(scan, odometry);
    const est = upd.pose;
    this.odom0 ??= { ...odometry.pose };
    const odo = between(this.odom0, odometry.pose);
    let truth: Pose2 | undefined;
    if (sample.truth) {
      if (!this.mapFromWorld) this.setWorldFromMap(sample.truth.pose);
      truth = compose(this.mapFromWorld!, sample.truth.pose);
      this.truths.push(truth);
    }
    this.counts.addStep(upd.info.elapsedMs, est, truth ? { pose: truth, collisions: sample.truth!.collisions } : undefined);
    this.estimates.push({ ...est });
    this.odometries.push(odo);
    this.stamps.push(scan.stamp);
    const motion = this.deskewMotion(scan, odometry.pose, upd, est);
    const deskewed = motion ? deskewScan(scan, motion.twist, motion.accel) : scan;
    const remembered = this.recent?.update(deskewed, est);
    return { scan, deskewed, motion, time, dt, upd, est, odo, truth, remembered };
  }

  /**
   * The motion over a swept scan's revolution: the odometry's when believable
   * (src/core/scan-motion.ts), replaced by SLAM's when SLAM corrected the pose.
   */
  private deskewMotion(scan: Scan, odometry: Pose2, upd: SlamUpdate, est: Pose2): ScanMotion | null {
    const last = this.lastEst;
    this.lastEst = { ...est };
    if (!isSwept(scan)) return null;
    const m = this.motion.predict(scan.stamp, odometry);
    return (upd.info.corrected && last && this.motion.correct(between(last, est))) || m;
  }

  /** The planner's (or the user's) request, then the wheel limits, the safety layer and stuck detection. */
  private decide(s: Seen): Decision {
    const d: Decision = { requested: STOP, cmd: STOP, out: null };
    if (this.result) d.note = `finished: ${this.result.kind}`;
    else if (this.mode === 'teleop') d.requested = this.teleopCmd;
    else if (!this.goal) d.note = 'no goal set';
    else if (!this.planner) d.note = 'no planner';
    else {
      d.out = this.planner.step({ pose: s.est, map: s.upd.map, scan: s.deskewed, goal: this.goal, time: s.time });
      if (d.out.kind === 'drive' && finite(d.out.cmd)) {
        d.requested = d.out.cmd;
        d.note = d.out.note;
      } else if (d.out.kind === 'drive') {
        // Never ramp from or towards NaN: one such request would poison every later command.
        d.note = `${this.planner.name} asked for wheel speeds (${d.out.cmd.left}, ${d.out.cmd.right}) m/s: stopped instead`;
      } else if (d.out.kind === 'done') this.finish('reached', `within the planner's tolerance of the goal after ${s.time.toFixed(1)} s`);
      else this.finish('unreachable', d.out.why);
    }
    if (this.mode === 'auto' && this.stopOnCollision && this.counts.collisions > 0 && !this.result) {
      const at = this.worldFromMap ? compose(this.worldFromMap, s.truth!) : s.truth!;
      this.finish('collision', `touched a wall at (${at.x.toFixed(2)}, ${at.y.toFixed(2)}) (world frame) after ${s.time.toFixed(1)} s`);
      d.requested = STOP;
    }
    if (this.result) return d;
    // Never ask the steppers for more than they can do between two scans. The safety layer
    // then judges what will really be sent; it only brakes or turns on the spot, which the
    // robot's own ramp carries out.
    d.cmd = limitAcceleration(d.requested, this.lastCmd, s.dt > 0 ? s.dt : DEFAULT_SCAN_PERIOD, this.robot.params);
    if (this.safety) {
      const r = applySafety(d.cmd, s.deskewed, this.robot.params, this.safety, s.remembered);
      if (r.action) {
        this.counts.addSafetyIntervention();
        d.safety = `${r.action} (free ${Number.isFinite(r.freeDistance) ? r.freeDistance.toFixed(2) : '∞'} m)`;
      }
      d.cmd = r.cmd;
    }
    if (d.out?.kind === 'drive') this.checkStuck(s, d);
    return d;
  }

  /** Auto mode, while the planner wants to move: replan when stuck, give up after a few tries. */
  private checkStuck(s: Seen, d: Decision): void {
    if (!this.stuck) return;
    const tw = wheelsToTwist(d.requested, this.robot.params.wheelBase);
    if (Math.abs(tw.v) <= MOVING_SPEED && Math.abs(tw.w) <= MOVING_TURN_RATE) return;
    const gdEst = this.goal ? Math.hypot(this.goal.x - s.est.x, this.goal.y - s.est.y) : Infinity;
    const v = this.stuck.update(s.time, s.est, gdEst);
    if (v.kind === 'replan') {
      this.counts.addStuckReplan();
      this.planner?.reset();
      d.note = `stuck: replanning (${v.count})`;
    } else if (v.kind === 'give-up') {
      this.finish('unreachable', v.why);
      d.cmd = STOP;
    }
  }

  private buildFrame(s: Seen, d: Decision): PilotFrame {
    const { scan, upd } = s;
    const frame: PilotFrame = {
      step: this.counts.stepCount,
      time: s.time,
      mode: this.mode,
      pose: { ...s.est },
      odometry: s.odo,
      goal: this.goal,
      scan: {
        stamp: scan.stamp,
        angleMin: scan.angleMin,
        angleIncrement: scan.angleIncrement,
        rangeMin: scan.rangeMin,
        rangeMax: scan.rangeMax,
        ranges: scan.ranges.slice(),
        ...(scan.timeIncrement !== undefined ? { timeIncrement: scan.timeIncrement } : {}),
        ...(scan.scanTime !== undefined ? { scanTime: scan.scanTime } : {}),
      },
      command: { ...d.cmd },
      requested: { ...d.requested },
      metrics: this.counts.snapshot(s.time, this.goal, s.est, s.odo, s.truth),
      slam: {
        name: this.slam.name,
        corrected: upd.info.corrected,
        elapsedMs: upd.info.elapsedMs,
        mapVersion: upd.map.version,
        ...(upd.info.note ? { note: upd.info.note } : {}),
        ...(upd.info.warning ? { warning: upd.info.warning } : {}),
      },
    };
    if (s.truth) frame.truth = s.truth;
    if (s.motion) frame.deskew = { twist: { ...s.motion.twist }, accel: { ...s.motion.accel }, source: s.motion.source };
    if (this.worldFromMap) frame.worldFromMap = { ...this.worldFromMap };
    if (d.safety) frame.safety = d.safety;
    if (d.out?.kind === 'drive' && d.out.path) frame.path = d.out.path.map((p) => ({ x: p.x, y: p.y }));
    if (d.note) frame.note = d.note;
    if (this.result) frame.outcome = { ...this.result };
    return frame;
  }

  /**
   * Steps until an outcome (or `untilDone` returns true for a frame), or until maxSeconds of
   * scan time → outcome `timeout`. Returns the last frame.
   */
  async run(untilDone?: (f: PilotFrame) => boolean, opts: { maxSeconds?: number; maxSteps?: number } = {}): Promise<PilotFrame> {
    const maxSeconds = opts.maxSeconds ?? Infinity;
    const maxSteps = opts.maxSteps ?? Infinity;
    let f: PilotFrame;
    for (;;) {
      f = await this.step();
      if (f.outcome || untilDone?.(f)) break;
      if (f.time >= maxSeconds || f.step >= maxSteps) {
        this.finish('timeout', f.time >= maxSeconds ? `no outcome within ${maxSeconds} s of simulated time` : `no outcome within ${maxSteps} steps`);
        f = { ...f, outcome: { ...this.result! }, command: { ...STOP } };
        this.lastFrame = f;
        break;
      }
    }
    return f;
  }
}

/** Both wheel speeds are numbers (not NaN nor infinite). */
const finite = (c: DriveCommand): boolean => Number.isFinite(c.left) && Number.isFinite(c.right);

/** A world-frame point (scene coordinates) in the map frame of a run that started at `start`. */
export function worldToMap(start: Pose2, p: Point2): Point2 {
  const m = compose(inverse(start), { x: p.x, y: p.y, theta: 0 });
  return { x: m.x, y: m.y };
}

/** A map-frame point in world coordinates. */
export function mapToWorld(start: Pose2, p: Point2): Point2 {
  const w = compose(start, { x: p.x, y: p.y, theta: 0 });
  return { x: w.x, y: w.y };
}
