/**
 * Messages between the app (main thread) and the Pilot worker. Plain data only (structured
 * clone); typed arrays are transferred. Poses of the estimate and the maps are in the SLAM
 * `map` frame (the start pose is its origin, thesis 4.2); truth is in the world frame of the scene.
 */
import type { Pose2 } from '../../core/pose.js';
import type { DriveCommand, OccupancyGrid, Scan } from '../../core/types.js';
import type { RobotParams } from '../../core/params.js';
import type { OutcomeKind } from '../../pilot/frame.js';
import type { PlannerName } from '../../planner/index.js';
import type { Scene } from '../../scene/types.js';
import type { SlamName } from '../../slam/index.js';
/** Simulated seconds per wall-clock second; 0 = as fast as possible. */
export type Speed = number;

export interface RunSettings {
  slam: SlamName;
  planner: PlannerName;
}

export const DEFAULT_RUN_SETTINGS: Readonly<RunSettings> = Object.freeze({ slam: 'grid', planner: 'grid' });

/** The speed a page opens with (index.html checks its radio): a mission in well under a minute, still easy to follow. */
export const DEFAULT_SPEED: Speed = 16;

export type ToWorker =
  | { type: 'load'; scene: Scene; settings: RunSettings }
  /** `seq` counts the page's play and pause commands; frames echo the last one applied (FrameMsg.ack). */
  | { type: 'play'; seq: number }
  | { type: 'pause'; seq: number }
  | { type: 'step'; scans: number }
  | { type: 'speed'; speed: Speed }
  /** Manual driving: a command held until the next one; null hands control back to the planner. */
  | { type: 'teleop'; cmd: DriveCommand | null }
  | { type: 'robot'; port: MessagePort; params: RobotParams; label: string }
  | { type: 'simulator' }
  | { type: 'replay-open'; name: string; data: ArrayBuffer; settings: RunSettings }
  | { type: 'replay-seek'; index: number }
  /** The current run (simulation, robot drive or replayed log) as an MCAP file; answered by `mcap` with the same id. */
  | { type: 'export-mcap'; id: number };

/** The answer to `export-mcap`: the file, or why there is none. */
export type McapExport =
  | {
      ok: true;
      name: string;
      data: ArrayBuffer;
      /** Scans and /map messages in the file. */
      scans: number;
      maps: number;
      /** Stamp span of the recorded scans [s]. */
      seconds: number;
      /** The recording reached its cap: the file holds the run's first part. */
      capped: boolean;
      /** The cap [bytes]. */
      capBytes: number;
    }
  | { ok: false; message: string };

/** The Pilot's outcome, or `running` while there is none. */
export interface Outcome {
  kind: OutcomeKind | 'running';
  reason?: string;
}

/** Line features of the latest scan, in the robot frame (thesis figures 26–30). */
export interface FeatureData {
  /** Cluster k covers beam-ordered valid points [start, end): packed pairs. */
  clusters: Int32Array;
  /** The scan's valid points in the robot frame, packed x, y (what the clusters index). */
  points: Float64Array;
  /** Extracted segments x1, y1, x2, y2 in the robot frame. */
  segments: Float64Array;
}

/** The part of a Scan the page draws. */
export type ScanData = Pick<Scan, 'angleMin' | 'angleIncrement' | 'rangeMax' | 'ranges'>;

export interface Metrics {
  /** Simulated (or log) time [s]. */
  time: number;
  scans: number;
  /** |estimate − truth| now [m], when truth exists. */
  poseErrorM?: number;
  /** Root-mean-square of the position error so far [m] (ATE without re-alignment: frames agree by construction). */
  ateM?: number;
  collisions: number;
  /** SLAM update time of the last scan [ms], and the mean. */
  slamMs: number;
  slamMeanMs: number;
  pathLengthM: number;
  distanceToGoalM?: number;
  note?: string;
  warning?: string;
}

export interface FrameMsg {
  type: 'frame';
  mode: 'sim' | 'robot' | 'replay';
  running: boolean;
  /**
   * The `seq` of the last play or pause the worker had applied when it sent this frame. A frame
   * sent before it had the page's latest one says nothing of whether the run is on.
   */
  ack?: number;
  estPose: Pose2;
  odomPose: Pose2;
  truePose?: Pose2;
  scan?: ScanData;
  features?: FeatureData;
  /** The line map x1, y1, x2, y2 (map frame); only when it changed since the last frame. */
  lines?: Float64Array;
  /** The occupancy grid (map frame); only when it changed and at most every GRID_PERIOD_MS. */
  grid?: OccupancyGrid;
  /** The planned path x, y (map frame), when the planner gave one. */
  path?: Float64Array;
  /**
   * Trajectory points appended since index `from` (the app truncates to `from` first, so a
   * reset or a seek just restarts from 0): est and odom in their frames, truth in world, x y theta triples;
   * `t` the time since the run began, `stamp` the scan's own stamp [s].
   */
  traj: { from: number; est: Float64Array; odom: Float64Array; truth: Float64Array; t: Float64Array; stamp: Float64Array; err: Float64Array };
  metrics: Metrics;
  outcome: Outcome;
}

export type FromWorker =
  | FrameMsg
  | { type: 'error'; message: string }
  | { type: 'notice'; message: string; level: 'info' | 'warn' | 'error' }
  | { type: 'progress'; phase: 'load' | 'slam'; fraction: number; detail: string }
  | { type: 'replay-ready'; name: string; scans: number; duration: number }
  | { type: 'mcap'; id: number; result: McapExport }
  | { type: 'ready' };
