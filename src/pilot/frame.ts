/**
 * What the Pilot reports after every step: plain data only (numbers, strings, plain
 * objects, arrays, one Float32Array), so a Web Worker can post it to the page with
 * structuredClone / postMessage and the CLI can serialise it.
 *
 * Frames: `pose`, `odometry`, `truth`, `goal` and `path` are all in the MAP frame, the
 * frame of the start pose (thesis 4.2: the start pose is the origin). To draw them over a
 * scene's walls (WORLD frame), compose with `worldFromMap` (= scene.start in a simulation).
 */
import type { Point2, Pose2 } from '../core/pose.js';
import type { DriveCommand, Scan } from '../core/types.js';
import type { PlanarTwist } from '../core/deskew.js';
import type { MotionSource } from '../core/scan-motion.js';
import type { PilotMetrics } from './metrics.js';

export type OutcomeKind = 'reached' | 'unreachable' | 'timeout' | 'collision' | 'disconnected' | 'stopped';

export interface PilotOutcome {
  kind: OutcomeKind;
  /** Why, in words a user can act on. */
  reason: string;
}

export interface PilotFrame {
  step: number;
  time: number;
  mode: 'auto' | 'teleop';
  /** Estimated pose (SLAM), map frame. */
  pose: Pose2;
  /** Odometry pose, map frame (odometry relative to its first reading). */
  odometry: Pose2;
  /** True pose, map frame, when the robot knows it (simulator). */
  truth?: Pose2;
  /** World pose of the map origin, when known (a simulation's scene.start). */
  worldFromMap?: Pose2;
  goal: Point2 | null;
  /** The scan of this step as the robot measured it, with its beams' times (its own copy of the ranges). */
  scan: Scan;
  /**
   * The motion a swept scan was deskewed with for the planner and the safety layer
   * (`deskewScan(scan, deskew.twist, deskew.accel)` draws it as they saw it); absent for an instantaneous scan.
   */
  deskew?: { twist: PlanarTwist; accel: PlanarTwist; source: MotionSource };
  /** Wheel command sent to the robot this step. */
  command: DriveCommand;
  /** What the planner (or teleop) asked for, before the safety layer. */
  requested: DriveCommand;
  /** What the safety layer did, if anything. */
  safety?: string;
  /** Planned path, map frame. */
  path?: Point2[];
  /** Planner's own words on what it is doing. */
  note?: string;
  outcome?: PilotOutcome;
  metrics: PilotMetrics;
  slam: { name: string; corrected: boolean; note?: string; warning?: string; elapsedMs: number; mapVersion: number };
}
