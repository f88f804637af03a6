import type { Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import type { FeatureData, FrameMsg, Metrics, Outcome, ScanData } from './protocol.js';

/** A growable packed float array (x, y pairs or scalars) without reallocating per point. */
export class Track {
  data = new Float64Array(1024);
  length = 0;

  truncate(n: number): void {
    this.length = Math.min(this.length, n);
  }

  append(src: Float64Array): void {
    if (this.length + src.length > this.data.length) {
      let cap = this.data.length;
      while (cap < this.length + src.length) cap *= 2;
      const next = new Float64Array(cap);
      next.set(this.data.subarray(0, this.length));
      this.data = next;
    }
    this.data.set(src, this.length);
    this.length += src.length;
  }

  view(): Float64Array {
    return this.data.subarray(0, this.length);
  }
}

/**
 * What the views draw: the latest frame from the worker plus the accumulated trajectories,
 * line map and grid (which the worker sends only when they change).
 */
export class RunState {
  mode: FrameMsg['mode'] = 'sim';
  running = false;
  estPose: Pose2 | null = null;
  odomPose: Pose2 | null = null;
  truePose: Pose2 | null = null;
  scan: ScanData | null = null;
  features: FeatureData | null = null;
  lines: Float64Array = new Float64Array(0);
  grid: OccupancyGrid | null = null;
  gridVersion = 0;
  path: Float64Array | null = null;
  readonly est = new Track();
  readonly odom = new Track();
  readonly truth = new Track();
  readonly times = new Track();
  /** The scans' own stamps [s], one per point (a log's are Unix times). */
  readonly stamps = new Track();
  readonly errors = new Track();
  metrics: Metrics | null = null;
  outcome: Outcome = { kind: 'running' };
  /** Counts frames applied, so views can skip redrawing when nothing arrived. */
  version = 0;

  clear(): void {
    this.estPose = this.odomPose = this.truePose = null;
    this.scan = null;
    this.features = null;
    this.lines = new Float64Array(0);
    this.grid = null;
    this.gridVersion++;
    this.path = null;
    for (const t of [this.est, this.odom, this.truth, this.times, this.stamps, this.errors]) t.truncate(0);
    this.metrics = null;
    this.outcome = { kind: 'running' };
    this.running = false;
    this.version++;
  }

  apply(f: FrameMsg): void {
    this.mode = f.mode;
    this.running = f.running;
    this.estPose = f.estPose;
    this.odomPose = f.odomPose;
    this.truePose = f.truePose ?? null;
    this.scan = f.scan ?? null;
    this.features = f.features ?? null;
    if (f.lines) this.lines = f.lines;
    if (f.grid) {
      this.grid = f.grid;
      this.gridVersion++;
    }
    this.path = f.path ?? null;
    const n = f.traj.from;
    this.est.truncate(3 * n);
    this.odom.truncate(3 * n);
    this.truth.truncate(3 * n);
    this.times.truncate(n);
    this.stamps.truncate(n);
    this.errors.truncate(n);
    this.est.append(f.traj.est);
    this.odom.append(f.traj.odom);
    this.truth.append(f.traj.truth);
    this.times.append(f.traj.t);
    this.stamps.append(f.traj.stamp);
    this.errors.append(f.traj.err);
    this.metrics = f.metrics;
    this.outcome = f.outcome;
    this.version++;
  }
}
