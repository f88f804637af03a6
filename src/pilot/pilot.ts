/**
 * The Pilot: the closed loop of DESIGN.md, one step per laser revolution (the robot's scan
 * clock is the loop's fixed clock): scan in → SLAM update → planner step → safety layer →
 * wheel command out. No DOM and no Node APIs, so the same code runs in a Web Worker and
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
import type { Planner, PlannerOutput, Robot, SlamEngine, SlamUpdate } from '../core/contracts.js';
import { between, compose, inverse, type Point2, type Pose2 } from '../core/pose.js';
import type { DriveCommand } from '../core/types.js';
import { limitAcceleration, wheelsToTwist } from '../planner/wheel-limits.js';
import type { OutcomeKind, PilotFrame, PilotMetrics, PilotOutcome } from './frame.js';
import { applySafety, DEFAULT_SAFETY, type SafetyOptions } from './safety.js';
import { DEFAULT_STUCK, StuckDetector, type StuckOptions } from './stuck.js';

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

export class Pilot {
  readonly robot: Robot;
  readonly slam: SlamEngine;
  planner: Planner | undefined;
  private goal: Point2 | null;
  private mode: 'auto' | 'teleop';
  private readonly safety: SafetyOptions | null;
  private readonly stuck: StuckDetector | null;
  private readonly stopOnCollision: boolean;
  private readonly onFrame: PilotOptions['onFrame'];
  private worldFromMap: Pose2 | undefined;
  private mapFromWorld: Pose2 | undefined;
  private odom0: Pose2 | null = null;
  private t0: number | null = null;
  private steps = 0;
  private lastCmd: DriveCommand = { left: 0, right: 0 };
  private lastTime: number | null = null;
  private teleopCmd: DriveCommand = { left: 0, right: 0 };
  private result: PilotOutcome | null = null;
  private lastTruth: Pose2 | null = null;
  private lastEst: Pose2 | null = null;
  private pathLength = 0;
  private estPathLength = 0;
  private collisions = 0;
  private collisions0: number | null = null;
  private slamMsTotal = 0;
  private interventions = 0;
  private stuckReplans = 0;
  private lastFrame: PilotFrame | null = null;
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
    this.teleopCmd = { left: 0, right: 0 };
    this.planner?.reset();
    this.stuck?.reset();
    if (mode === 'auto') this.result = null;
  }

  /** The user's wheel command in teleop mode, held until the next call. */
  teleop(cmd: DriveCommand): void {
    this.teleopCmd = { left: cmd.left, right: cmd.right };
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
    this.lastCmd = { left: 0, right: 0 };
    this.robot.stop();
  }

  /** One loop iteration. After an outcome it keeps SLAM running with the wheels stopped. */
  async step(): Promise<PilotFrame> {
    const sample = await this.robot.next();
    if (sample.kind === 'disconnected') {
      this.finish('disconnected', `robot gone: ${sample.reason}`);
      if (this.lastFrame) {
        const f = { ...this.lastFrame, outcome: this.result!, command: { left: 0, right: 0 } };
        this.lastFrame = f;
        return f;
      }
      throw new Error(`robot gone before the first scan: ${sample.reason}`);
    }
    const { scan, odometry } = sample;
    this.t0 ??= scan.stamp;
    const time = scan.stamp - this.t0;
    const dt = this.lastTime === null ? 0 : Math.max(0, time - this.lastTime);
    this.lastTime = time;
    this.steps++;

    const upd: SlamUpdate = this.slam.update(scan, odometry);
    this.slamMsTotal += upd.info.elapsedMs;
    const est = upd.pose;
    this.odom0 ??= { ...odometry.pose };
    const odo = between(this.odom0, odometry.pose);

    let truth: Pose2 | undefined;
    if (sample.truth) {
      if (!this.mapFromWorld) this.setWorldFromMap(sample.truth.pose);
      truth = compose(this.mapFromWorld!, sample.truth.pose);
      this.collisions0 ??= sample.truth.collisions;
      this.collisions = sample.truth.collisions - this.collisions0;
      if (this.lastTruth) this.pathLength += Math.hypot(truth.x - this.lastTruth.x, truth.y - this.lastTruth.y);
      this.lastTruth = truth;
      this.truths.push(truth);
    }
    if (this.lastEst) this.estPathLength += Math.hypot(est.x - this.lastEst.x, est.y - this.lastEst.y);
    this.lastEst = est;
    this.estimates.push({ ...est });
    this.odometries.push(odo);
    this.stamps.push(scan.stamp);

    let requested: DriveCommand = { left: 0, right: 0 };
    let out: PlannerOutput | null = null;
    let note: string | undefined;
    if (this.result) {
      note = `finished: ${this.result.kind}`;
    } else if (this.mode === 'teleop') {
      requested = this.teleopCmd;
    } else if (!this.goal) {
      note = 'no goal set';
    } else if (!this.planner) {
      note = 'no planner';
    } else {
      out = this.planner.step({ pose: est, map: upd.map, scan, goal: this.goal, time });
      if (out.kind === 'drive') {
        requested = out.cmd;
        note = out.note;
      } else if (out.kind === 'done') {
        this.finish('reached', `within the planner's tolerance of the goal after ${time.toFixed(1)} s`);
      } else {
        this.finish('unreachable', out.why);
      }
    }

    if (this.mode === 'auto' && this.stopOnCollision && this.collisions > 0 && !this.result) {
      this.finish('collision', `touched a wall at (${truth!.x.toFixed(2)}, ${truth!.y.toFixed(2)}) after ${time.toFixed(1)} s`);
      requested = { left: 0, right: 0 };
    }

    let cmd = requested;
    let safetyNote: string | undefined;
    if (!this.result && this.safety) {
      const s = applySafety(requested, scan, this.robot.params, this.safety);
      if (s.action) {
        this.interventions++;
        safetyNote = `${s.action} (free ${Number.isFinite(s.freeDistance) ? s.freeDistance.toFixed(2) : '∞'} m)`;
      }
      cmd = s.cmd;
    }
    if (this.result) cmd = { left: 0, right: 0 };
    // Never ask the steppers for more than they can do between two scans (speeding up only:
    // braking as hard as the safety layer asks is what the robot's own ramp will try to do).
    const lim = limitAcceleration(cmd, this.lastCmd, dt || 0.2, this.robot.params);
    const speedingUp = Math.abs(cmd.left) + Math.abs(cmd.right) > Math.abs(this.lastCmd.left) + Math.abs(this.lastCmd.right);
    if (speedingUp) cmd = lim;

    // Stuck detection (auto mode, while the planner wants to move).
    const gdEst = this.goal ? Math.hypot(this.goal.x - est.x, this.goal.y - est.y) : Infinity;
    if (this.stuck && !this.result && this.mode === 'auto' && out?.kind === 'drive') {
      const tw = wheelsToTwist(requested, this.robot.params);
      if (Math.abs(tw.v) > 0.01 || Math.abs(tw.w) > 0.05) {
        const v = this.stuck.update(time, est, gdEst);
        if (v.kind === 'replan') {
          this.stuckReplans++;
          this.planner?.reset();
          note = `stuck: replanning (${v.count})`;
        } else if (v.kind === 'give-up') {
          this.finish('unreachable', v.why);
          cmd = { left: 0, right: 0 };
        }
      }
    }

    if (this.result) this.robot.stop();
    else this.robot.drive(cmd);
    this.lastCmd = cmd;

    const gd = this.goal && truth ? Math.hypot(this.goal.x - truth.x, this.goal.y - truth.y) : gdEst;
    const metrics: PilotMetrics = {
      time,
      steps: this.steps,
      collisions: this.collisions,
      pathLengthM: truth ? this.pathLength : this.estPathLength,
      goalDistanceM: gd,
      estGoalDistanceM: gdEst,
      slamMsMean: this.slamMsTotal / this.steps,
      safetyInterventions: this.interventions,
      stuckReplans: this.stuckReplans,
    };
    if (truth) {
      metrics.poseErrorM = Math.hypot(est.x - truth.x, est.y - truth.y);
      metrics.odometryErrorM = Math.hypot(odo.x - truth.x, odo.y - truth.y);
    }
    const frame: PilotFrame = {
      step: this.steps,
      time,
      mode: this.mode,
      pose: { ...est },
      odometry: odo,
      goal: this.goal,
      scan: {
        stamp: scan.stamp,
        angleMin: scan.angleMin,
        angleIncrement: scan.angleIncrement,
        rangeMin: scan.rangeMin,
        rangeMax: scan.rangeMax,
        ranges: scan.ranges.slice(),
      },
      command: { ...cmd },
      requested: { ...requested },
      metrics,
      slam: {
        name: this.slam.name,
        corrected: upd.info.corrected,
        elapsedMs: upd.info.elapsedMs,
        mapVersion: upd.map.version,
        ...(upd.info.note ? { note: upd.info.note } : {}),
        ...(upd.info.warning ? { warning: upd.info.warning } : {}),
      },
    };
    if (truth) frame.truth = truth;
    if (this.worldFromMap) frame.worldFromMap = { ...this.worldFromMap };
    if (safetyNote) frame.safety = safetyNote;
    if (out?.kind === 'drive' && out.path) frame.path = out.path.map((p) => ({ x: p.x, y: p.y }));
    if (note) frame.note = note;
    if (this.result) frame.outcome = { ...this.result };
    this.lastFrame = frame;
    this.onFrame?.(frame, { odometryRaw: { ...odometry.pose }, ...(sample.truth ? { truthWorld: { ...sample.truth.pose } } : {}) });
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
        this.finish('timeout', `no outcome within ${maxSeconds} s of simulated time`);
        f = { ...f, outcome: { ...this.result! }, command: { left: 0, right: 0 } };
        this.lastFrame = f;
        break;
      }
    }
    return f;
  }
}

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
