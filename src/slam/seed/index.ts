import { wrapAngle } from '../../core/angle.js';
import { between, compose, type Pose2 } from '../../core/pose.js';
import type { Segment } from '../../core/segment.js';
import type { SlamEngine, SlamInfo, SlamMap, SlamUpdate } from '../../core/contracts.js';
import { isSwept, type OccupancyGrid, type Odometry, type Scan } from '../../core/types.js';
import { deskewScan, deskewTransforms, type PlanarTwist } from '../../core/deskew.js';
import { ScanMotionTracker, type MotionSource, type ScanMotion } from '../../core/scan-motion.js';
import { extractFeatures, type FeatureTimings, type ScanFeatures } from '../features/extract.js';
import type { Moments } from '../features/tls.js';
import { PoseCorrector } from './correction.js';
import { OdometryCalibration } from './odometry-calibration.js';
import { LineMap, type AssociationKind } from './line-map.js';
import { resolveSeedParams, type SeedSlamParams } from './params.js';
import { LineMapRaster } from './rasterize.js';
import { SegmentIndex } from './segment-index.js';

/** Below this motion [m] the direction of travel is undefined: the heading of a turn in place is the robot's. */
const STILL_M = 1e-6;

export { DEFAULT_SEED_SLAM, resolveSeedParams, type SeedSlamParams } from './params.js';
export { LineMap, DEFAULT_LINE_MAP, type MapSegment, type LineMapParams, type AssociationKind } from './line-map.js';

/** Diagnostics of one seed-SLAM update (SlamUpdate.info). */
export interface SeedSlamInfo extends SlamInfo {
  /** The scan's features: clusters, IEPF splits, segments (robot frame), for thesis figs. 26–30. */
  features: ScanFeatures;
  /** Odometry prediction the correction started from (map frame). */
  predicted: Pose2;
  /** Correction applied to the prediction (map frame) [m, m, rad]. */
  correction: { dx: number; dy: number; dtheta: number };
  matched: number;
  iterations: number;
  association: Record<AssociationKind, number>;
  /** Learnt odometry scale factors (distance, turn) applied to the prediction. */
  odometryScale: { trans: number; rot: number };
  /** Stage times [ms]; indexMs (rebuilding the segment index) is part of correctionMs. */
  timings: { clusteringMs: number; fitMs: number; correctionMs: number; indexMs: number; associationMs: number };
  mapSegments: number;
  /** How a swept scan was deskewed (absent for an instantaneous scan or with deskew off). */
  deskew?: { source: MotionSource; twist: PlanarTwist; accel: PlanarTwist; iterated: boolean; note?: string };
}

/** The odometry prediction of a scan's pose (map frame) and the motion it implies. */
interface Prediction {
  predicted: Pose2;
  motion: number;
  turn: number;
  heading: number;
}

/** What locate() found. */
interface Located {
  pose: Pose2;
  corrected: boolean;
  note?: string;
  matched: number;
  iterations: number;
  indexMs: number;
  features: ScanFeatures;
  deskew?: SeedSlamInfo['deskew'];
}

/** Largest change [m] of a beam's deskewed point between twists a and b (over the revolution, out to maxRange). */
function deskewChange(scan: Scan, a: PlanarTwist, b: PlanarTwist, maxRange: number): number {
  const span = Math.abs(scan.timeIncrement ?? 0) * Math.max(0, scan.ranges.length - 1);
  return span * (Math.abs(a.vx - b.vx) + Math.abs(a.vy - b.vy) + Math.abs(a.w - b.w) * Math.min(maxRange, scan.rangeMax));
}

/** A rigid transform applied to point moments: the moments of the transformed points. */
function transformMoments(m: Moments, p: Pose2): Moments {
  const c = Math.cos(p.theta), s = Math.sin(p.theta), tx = p.x, ty = p.y;
  const sx = c * m.sx - s * m.sy + m.n * tx;
  const sy = s * m.sx + c * m.sy + m.n * ty;
  // Rotated second moments, then the translation terms.
  const rxx = c * c * m.sxx - 2 * c * s * m.sxy + s * s * m.syy;
  const ryy = s * s * m.sxx + 2 * c * s * m.sxy + c * c * m.syy;
  const rxy = c * s * (m.sxx - m.syy) + (c * c - s * s) * m.sxy;
  const rsx = c * m.sx - s * m.sy, rsy = s * m.sx + c * m.sy;
  return {
    n: m.n,
    sx,
    sy,
    sxx: rxx + 2 * tx * rsx + m.n * tx * tx,
    syy: ryy + 2 * ty * rsy + m.n * ty * ty,
    sxy: rxy + tx * rsy + ty * rsx + m.n * tx * ty,
  };
}

/** The same readings: what feature extraction sees of a scan (a missing return, NaN, equals NaN). */
function sameReadings(a: Scan, b: Scan): boolean {
  if (a.stamp !== b.stamp || a.angleMin !== b.angleMin || a.angleIncrement !== b.angleIncrement || a.rangeMin !== b.rangeMin) return false;
  const ra = a.ranges, rb = b.ranges;
  if (ra.length !== rb.length) return false;
  for (let i = 0; i < ra.length; i++) if (ra[i] !== rb[i] && !(Number.isNaN(ra[i]) && Number.isNaN(rb[i]))) return false;
  return true;
}

/**
 * The thesis's SLAM (ch. 6): line features per scan, a segment map grown by association, and
 * the pose corrected against the map by Newton–Raphson least squares from the odometry
 * prediction. The map frame is the odometry frame of the first scan (thesis 4.2: the start pose
 * is the origin). No loop closure: trajectory() is what update() returned.
 */
export class SeedSlam implements SlamEngine {
  readonly name = 'seed';
  readonly params: SeedSlamParams;
  readonly lineMap: LineMap;
  private readonly index: SegmentIndex;
  private readonly corrector: PoseCorrector;
  private indexVersion = -1;
  private current: Pose2 = { x: 0, y: 0, theta: 0 };
  private lastOdom: Pose2 | null = null;
  private readonly poses: Pose2[] = [];
  private readonly raster: LineMapRaster;
  private readonly calibration: OdometryCalibration;
  private readonly motion: ScanMotionTracker;
  private lastKeyframe: Pose2 | null = null;
  private gridCache: { version: number; grid: OccupancyGrid } | null = null;
  private mapVersion = 0;
  /** The last scan update() saw (its ranges copied: callers may reuse their buffer) and its features. */
  private lastScan: { scan: Scan; features: ScanFeatures } | null = null;
  readonly map: SlamMap;

  constructor(options: Record<string, unknown> = {}) {
    this.params = resolveSeedParams(options);
    this.lineMap = new LineMap(this.params.map);
    this.index = new SegmentIndex(this.params.indexCellM, this.params.gateStartM);
    this.corrector = new PoseCorrector(this.params);
    this.calibration = new OdometryCalibration(this.params);
    this.motion = new ScanMotionTracker(this.params.deskewLimits);
    this.raster = new LineMapRaster(this.params.gridResolutionM, this.params.features.maxRangeM);
    const version = (): number => this.mapVersion;
    this.map = {
      lines: (): Segment[] => this.lineMap.lines(),
      grid: (): OccupancyGrid => this.grid(),
      get version(): number {
        return version();
      },
    };
  }

  pose(): Pose2 {
    return { ...this.current };
  }

  trajectory(): Pose2[] {
    return this.poses.map((p) => ({ ...p }));
  }

  /**
   * The features update() extracted from `scan` (the clusters and segments it matched and
   * mapped), if `scan` is the last one it was given, else null: views draw what the engine
   * used instead of extracting again.
   */
  featuresOf(scan: Scan): ScanFeatures | null {
    const last = this.lastScan;
    return last && sameReadings(last.scan, scan) ? last.features : null;
  }

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const t0 = performance.now();
    const p = this.params;
    const ft: FeatureTimings = { clusteringMs: 0, fitMs: 0 };
    const sweep = p.deskew && isSwept(scan) ? this.motion.predict(scan.stamp, odometry.pose) : null;
    let features = extractFeatures(scan, p.features, ft, sweep && deskewTransforms(scan, sweep.twist, sweep.accel));
    let deskew: SeedSlamInfo['deskew'] = sweep ? { source: sweep.source, twist: sweep.twist, accel: sweep.accel, iterated: false } : undefined;
    if (deskew && sweep?.note !== undefined) deskew.note = sweep.note;
    let predicted: Pose2;
    let motion = 0, turn = 0, heading = 0;
    let raw: Pose2 | null = null;
    if (this.lastOdom === null) {
      predicted = { ...odometry.pose };
    } else {
      raw = between(this.lastOdom, odometry.pose);
      const d = this.calibration.apply(raw);
      motion = Math.hypot(d.x, d.y);
      turn = d.theta;
      predicted = compose(this.current, d);
      heading = this.current.theta + (motion > STILL_M ? Math.atan2(d.y, d.x) : 0);
    }
    this.lastOdom = { ...odometry.pose };

    const t1 = performance.now();
    const loc = this.locate(scan, features, sweep, { predicted, motion, turn, heading }, ft);
    const { pose, corrected, note, matched, iterations, indexMs } = loc;
    features = loc.features;
    if (loc.deskew) deskew = loc.deskew;
    const t2 = performance.now();

    // Map extension with the scan's segments placed by the (corrected) pose (thesis 6.3).
    const association: Record<AssociationKind, number> = { extended: 0, 'added-disjoint': 0, 'added-new': 0 };
    const c = Math.cos(pose.theta), s = Math.sin(pose.theta);
    for (const seg of features.segments) {
      const x1 = pose.x + c * seg.x1 - s * seg.y1, y1 = pose.y + s * seg.x1 + c * seg.y1;
      const x2 = pose.x + c * seg.x2 - s * seg.y2, y2 = pose.y + s * seg.x2 + c * seg.y2;
      const rho = Math.cos(seg.theta + pose.theta) * x1 + Math.sin(seg.theta + pose.theta) * y1;
      const nf = rho < 0 ? { theta: wrapAngle(seg.theta + pose.theta + Math.PI), rho: -rho } : { theta: wrapAngle(seg.theta + pose.theta), rho };
      const res = this.lineMap.associate({ ...nf, x1, y1, x2, y2, moments: transformMoments(seg.moments, pose) });
      association[res.kind]++;
    }
    if (features.segments.length) this.mapVersion++;
    const t3 = performance.now();

    if (raw && corrected) this.calibration.learn(raw, between(this.current, pose));
    this.current = pose;
    this.poses.push({ ...pose });
    this.maybeKeyframe(scan, pose, deskew);
    const info: SeedSlamInfo = {
      corrected,
      elapsedMs: performance.now() - t0,
      features,
      predicted,
      correction: { dx: pose.x - predicted.x, dy: pose.y - predicted.y, dtheta: wrapAngle(pose.theta - predicted.theta) },
      matched,
      iterations,
      association,
      odometryScale: { trans: this.calibration.trans, rot: this.calibration.rot },
      timings: { clusteringMs: ft.clusteringMs, fitMs: ft.fitMs, correctionMs: t2 - t1, indexMs, associationMs: t3 - t2 },
      mapSegments: this.lineMap.segments.length,
    };
    if (note !== undefined) info.note = note;
    if (deskew) info.deskew = deskew;
    this.lastScan = { scan: { ...scan, ranges: scan.ranges.slice() }, features };
    return { pose: { ...pose }, map: this.map, info };
  }

  /**
   * The pose corrected against the map from the prediction (thesis 6.4); for a swept scan,
   * corrected once more from features deskewed with the matched motion when that motion moves
   * them by more than deskewIterateM.
   */
  private locate(scan: Scan, first: ScanFeatures, sweep: ScanMotion | null, pr: Prediction, ft: FeatureTimings): Located {
    const p = this.params;
    const kept = { pose: pr.predicted, corrected: false, matched: 0, iterations: 0, indexMs: 0, features: first };
    if (this.lineMap.segments.length === 0) return { ...kept, note: this.poses.length === 0 ? 'first scan: map started at the odometry pose' : 'empty map: kept odometry' };
    if (first.segments.length === 0) return { ...kept, note: 'no wall segments in this scan: kept odometry' };
    const ti = performance.now();
    if (this.indexVersion !== this.lineMap.version) {
      this.index.rebuild(this.lineMap.segments);
      this.indexVersion = this.lineMap.version;
    }
    const indexMs = performance.now() - ti;
    let r = this.corrector.correct(scan, first, this.index, pr.predicted, pr.motion, pr.turn, pr.heading);
    let features = first;
    let iterations = 0;
    let deskew: SeedSlamInfo['deskew'];
    // The matcher's motion over the revolution: deskew again with it when that moves the points.
    const seen = sweep && r.ok && this.poses.length > 0 ? this.motion.correct(between(this.current, r.pose)) : null;
    if (seen && deskewChange(scan, sweep!.twist, seen.twist, p.features.maxRangeM) > p.deskewIterateM) {
      const f = extractFeatures(scan, p.features, ft, deskewTransforms(scan, seen.twist, seen.accel));
      const again = this.corrector.correct(scan, f, this.index, pr.predicted, pr.motion, pr.turn, pr.heading);
      if (again.ok) {
        iterations += r.iterations;
        r = again;
        features = f;
        deskew = { source: 'matcher', twist: seen.twist, accel: seen.accel, iterated: true };
      }
    }
    const out: Located = { pose: r.pose, corrected: r.ok, matched: r.matched, iterations: iterations + r.iterations, indexMs, features, deskew };
    if (r.note !== undefined) out.note = r.note;
    return out;
  }

  /** Free space along the beams of a keyframe scan (deskewed with `twist` when it is swept). */
  private maybeKeyframe(raw: Scan, pose: Pose2, motion?: { twist: PlanarTwist; accel: PlanarTwist }): void {
    if (!this.params.gridFreeSpace) return;
    const last = this.lastKeyframe;
    if (last) {
      const d = Math.hypot(pose.x - last.x, pose.y - last.y);
      if (d < this.params.keyframeDistanceM && Math.abs(wrapAngle(pose.theta - last.theta)) < this.params.keyframeAngleRad) return;
    }
    this.lastKeyframe = { ...pose };
    const scan = motion ? deskewScan(raw, motion.twist, motion.accel) : raw;
    this.raster.addKeyframe({ pose, angleMin: scan.angleMin, angleIncrement: scan.angleIncrement, ranges: scan.ranges });
    this.mapVersion++;
  }

  /** The line map rasterised (cached per map version). */
  grid(): OccupancyGrid {
    if (this.gridCache && this.gridCache.version === this.mapVersion) return this.gridCache.grid;
    const grid = this.raster.grid(this.lineMap.segments);
    this.gridCache = { version: this.mapVersion, grid };
    return grid;
  }
}
