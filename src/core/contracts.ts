/**
 * The contracts between rumbo's modules (DESIGN.md "Contracts"). One Robot interface for
 * the simulator and the real robot, one SLAM entry point for sim, logs and robot, one
 * planner interface. Nothing above Robot knows which robot it has.
 */
import type { Point2, Pose2 } from './pose.js';
import type { Segment } from './segment.js';
import type { DriveCommand, OccupancyGrid, Odometry, Scan } from './types.js';
import type { RobotParams } from './params.js';

// ───────────────────────────── Robot ─────────────────────────────

/** What a robot delivers once per laser revolution. */
export interface RobotSample {
  kind: 'scan';
  scan: Scan;
  /** Odometry at the scan's stamp. */
  odometry: Odometry;
  /**
   * Ground truth, only where it exists (the simulator). Metrics read it; SLAM and
   * planners never do.
   */
  truth?: { pose: Pose2; collisions: number };
}

/** The robot stream ended or paused: unplugged, closed, or a fatal device error. */
export interface RobotGone {
  kind: 'disconnected';
  reason: string;
}

export interface Robot {
  readonly params: RobotParams;
  /**
   * Resolves with the next scan (the simulator advances its clock to it; the real robot
   * waits for it). Resolves with RobotGone once the robot is gone; never rejects for
   * a disconnect.
   */
  next(): Promise<RobotSample | RobotGone>;
  /** Sets wheel speeds, held until the next command; the robot clamps to its limits. */
  drive(cmd: DriveCommand): void;
  /** Stops the wheels now. */
  stop(): void;
  /** Stops the wheels and releases the robot. */
  close(): Promise<void>;
}

// ───────────────────────────── SLAM ─────────────────────────────

/** The map a SLAM engine holds, exportable both ways (DESIGN.md). */
export interface SlamMap {
  /** Line map in the `map` frame (the seed SLAM's native map; grid SLAM may return []). */
  lines(): Segment[];
  /**
   * Occupancy grid in the `map` frame. May be computed on demand: call when needed. Must
   * depend on the updates only, not on which earlier grids were asked for (views ask on the
   * wall clock; a replay must not depend on them).
   */
  grid(): OccupancyGrid;
  /** Increments whenever the map changes, so planners and views can cache. */
  readonly version: number;
}

export interface SlamUpdate {
  /** Estimated robot pose in the `map` frame at the scan's stamp. */
  pose: Pose2;
  map: SlamMap;
  /** Engine-specific diagnostics (match score, correction used or not and why, timings). */
  info: SlamInfo;
}

export interface SlamInfo {
  /** False when the engine fell back to odometry for this scan. */
  corrected: boolean;
  /** Why the engine kept odometry or rejected the scan (absent when all went well). */
  note?: string;
  /** Set when something needs the user's attention, e.g. 'odometry jump detected'. */
  warning?: string;
  /** Milliseconds spent in update(). */
  elapsedMs: number;
  [key: string]: unknown;
}

export interface SlamEngine {
  readonly name: string;
  update(scan: Scan, odometry: Odometry): SlamUpdate;
  /** Current pose estimate in the `map` frame. */
  pose(): Pose2;
  readonly map: SlamMap;
  /**
   * Optimised poses of every scan seen so far, in order (after loop closure these
   * may differ from what update() returned at the time).
   */
  trajectory(): Pose2[];
}

// ───────────────────────────── Planner ─────────────────────────────

export interface PlannerInput {
  /** Estimated pose in the map frame. */
  pose: Pose2;
  map: SlamMap;
  /** The latest raw scan, in the robot frame. */
  scan: Scan;
  /** Goal in the map frame (the start pose is the map origin, thesis 4.2). */
  goal: Point2;
  /** Time [s] since the mission started. */
  time: number;
}

export type PlannerOutput =
  | { kind: 'drive'; cmd: DriveCommand; path?: Point2[]; note?: string }
  | { kind: 'done' }
  | { kind: 'unreachable'; why: string };

export interface Planner {
  readonly name: string;
  step(input: PlannerInput): PlannerOutput;
  reset(): void;
}
