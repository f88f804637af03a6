import { compose, type Pose2 } from '../../core/pose.js';
import type { SlamEngine } from '../../core/contracts.js';
import type { Scan } from '../../core/types.js';
import { extractFeatures, type ScanFeatures } from '../../slam/features/extract.js';
import { SeedSlam } from '../../slam/seed/index.js';
import { innerEngine } from '../../slam/index.js';
import type { FeatureData, FrameMsg, Metrics, Outcome } from './protocol.js';

/** The grid is re-sent at most this often [ms]: grid() may build an image of the whole map. */
export const GRID_PERIOD_MS = 400;
/** The line map at most this often [ms]. */
export const LINES_PERIOD_MS = 100;

/**
 * The features the clusters and segments layers draw for `scan`: the ones the engine computed
 * for it when it keeps them (SeedSlam), else extracted here with the default parameters
 * (GridSlam matches the grid and extracts no features, yet the layers show them for any engine;
 * a replay seek shows an older scan than the engine's last).
 */
export function scanFeatures(scan: Scan, slam: SlamEngine | null): ScanFeatures {
  const engine = slam && innerEngine(slam);
  return (engine instanceof SeedSlam ? engine.featuresOf(scan) : null) ?? extractFeatures(scan);
}

/** Features as plain arrays for the page (robot frame); the points are copied, so the engine's stay its own. */
export function featureData(f: ScanFeatures): FeatureData {
  const clusters = new Int32Array(2 * f.clusters.length);
  f.clusters.forEach((c, i) => {
    clusters[2 * i] = c.start;
    clusters[2 * i + 1] = c.end;
  });
  const segments = new Float64Array(4 * f.segments.length);
  f.segments.forEach((s, i) => segments.set([s.x1, s.y1, s.x2, s.y2], 4 * i));
  return { clusters, points: f.points.slice(), segments };
}

/**
 * Accumulates what happened since the last posted frame (trajectory points) and decides when
 * the maps are re-sent, so the page gets small messages at display rate however fast the loop runs.
 */
export class FrameBuilder {
  private est: number[] = [];
  private odom: number[] = [];
  private truth: number[] = [];
  private t: number[] = [];
  private stamps: number[] = [];
  private err: number[] = [];
  /** Index of the first point not yet posted. */
  private from = 0;
  private count = 0;
  private sentLinesVersion = -1;
  private sentGridVersion = -1;
  private lastLinesAt = -Infinity;
  private lastGridAt = -Infinity;
  private sqErr = 0;
  private nErr = 0;
  /** The first error the SLAM map gave when asked for its lines or grid (shown once). */
  mapError: string | undefined;

  /** Starts over (a reset or a new session): the page truncates its tracks to 0. */
  reset(): void {
    this.resetTrack();
    this.sentLinesVersion = -1;
    this.sentGridVersion = -1;
    this.lastLinesAt = -Infinity;
    this.lastGridAt = -Infinity;
  }

  /**
   * Records one step: `time` since the run began and the scan's own `stamp` [s] (a log's
   * stamps are Unix times; TUM exports carry them), est and odom in the map frame, truth in
   * the world frame.
   */
  add(p: { time: number; stamp: number; est: Pose2; odom: Pose2; truthWorld?: Pose2 | undefined; poseErrorM?: number | undefined }): void {
    const { est, odom, truthWorld, poseErrorM } = p;
    this.est.push(est.x, est.y, est.theta);
    this.odom.push(odom.x, odom.y, odom.theta);
    if (truthWorld) this.truth.push(truthWorld.x, truthWorld.y, truthWorld.theta);
    this.t.push(p.time);
    this.stamps.push(p.stamp);
    this.err.push(poseErrorM ?? NaN);
    if (poseErrorM !== undefined && Number.isFinite(poseErrorM)) {
      this.sqErr += poseErrorM * poseErrorM;
      this.nErr++;
    }
    this.count++;
  }

  /** Forgets the trajectory only (a log seek re-sends it), keeping what the page has of the maps. */
  resetTrack(): void {
    this.est = [];
    this.odom = [];
    this.truth = [];
    this.t = [];
    this.stamps = [];
    this.err = [];
    this.from = 0;
    this.count = 0;
    this.sqErr = 0;
    this.nErr = 0;
  }

  get ateM(): number | undefined {
    return this.nErr > 0 ? Math.sqrt(this.sqErr / this.nErr) : undefined;
  }

  get steps(): number {
    return this.count;
  }

  /**
   * The frame for the page. `force` sends the maps even if sent recently (pause, outcome, seek).
   */
  build(
    base: { mode: FrameMsg['mode']; running: boolean; estPose: Pose2; odomPose: Pose2; truePose?: Pose2; scan?: Scan; path?: { x: number; y: number }[] },
    slam: SlamEngine | null,
    metrics: Metrics,
    outcome: Outcome,
    force: boolean,
  ): { msg: FrameMsg; transfer: Transferable[] } {
    const now = performance.now();
    const transfer: Transferable[] = [];
    const traj = {
      from: this.from,
      est: new Float64Array(this.est),
      odom: new Float64Array(this.odom),
      truth: new Float64Array(this.truth),
      t: new Float64Array(this.t),
      stamp: new Float64Array(this.stamps),
      err: new Float64Array(this.err),
    };
    transfer.push(traj.est.buffer, traj.odom.buffer, traj.truth.buffer, traj.t.buffer, traj.stamp.buffer, traj.err.buffer);
    this.from = this.count;
    this.est = [];
    this.odom = [];
    this.truth = [];
    this.t = [];
    this.stamps = [];
    this.err = [];
    const msg: FrameMsg = {
      type: 'frame',
      mode: base.mode,
      running: base.running,
      estPose: base.estPose,
      odomPose: base.odomPose,
      traj,
      metrics,
      outcome,
    };
    if (base.truePose) msg.truePose = base.truePose;
    if (base.scan) {
      const ranges = base.scan.ranges.slice();
      transfer.push(ranges.buffer);
      msg.scan = { angleMin: base.scan.angleMin, angleIncrement: base.scan.angleIncrement, rangeMax: base.scan.rangeMax, ranges };
      try {
        msg.features = featureData(scanFeatures(base.scan, slam));
        transfer.push(msg.features.points.buffer, msg.features.clusters.buffer, msg.features.segments.buffer);
      } catch {
        // Features are a view only; a scan they cannot handle just shows no features.
      }
    }
    if (base.path && base.path.length > 1) {
      const p = new Float64Array(2 * base.path.length);
      base.path.forEach((q, i) => {
        p[2 * i] = q.x;
        p[2 * i + 1] = q.y;
      });
      msg.path = p;
      transfer.push(p.buffer);
    }
    if (slam) {
      // A map that cannot be drawn is a view problem, not a reason to stop the run.
      try {
        this.addMaps(msg, transfer, slam, force, now);
      } catch (e) {
        this.mapError ??= (e as Error).message;
      }
    }
    return { msg, transfer };
  }

  private addMaps(msg: FrameMsg, transfer: Transferable[], slam: SlamEngine, force: boolean, now: number): void {
    const map = slam.map;
    if (map.version !== this.sentLinesVersion && (force || now - this.lastLinesAt >= LINES_PERIOD_MS)) {
      const lines = map.lines();
      const l = new Float64Array(4 * lines.length);
      lines.forEach((s, i) => l.set([s.x1, s.y1, s.x2, s.y2], 4 * i));
      msg.lines = l;
      transfer.push(l.buffer);
      this.sentLinesVersion = map.version;
      this.lastLinesAt = now;
    }
    if (map.version !== this.sentGridVersion && (force || now - this.lastGridAt >= GRID_PERIOD_MS)) {
      const g = map.grid();
      const data = g.data.slice();
      transfer.push(data.buffer);
      msg.grid = { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, data };
      this.sentGridVersion = map.version;
      this.lastGridAt = now;
    }
  }
}

/** Truth in the world frame from the Pilot's map-frame truth. */
export function truthToWorld(worldFromMap: Pose2, truthMap: Pose2 | undefined): Pose2 | undefined {
  return truthMap ? compose(worldFromMap, truthMap) : undefined;
}
