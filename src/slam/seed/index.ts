import { wrapAngle } from '../../core/angle.js';
import { between, compose, type Pose2 } from '../../core/pose.js';
import type { Segment } from '../../core/segment.js';
import type { SlamEngine, SlamInfo, SlamMap, SlamUpdate } from '../../core/contracts.js';
import { isSwept, type OccupancyGrid, type Odometry, type Scan } from '../../core/types.js';
import { deskewScan, deskewTransforms, type PlanarTwist } from '../../core/deskew.js';
import { ScanMotionTracker, type MotionSource } from '../../core/scan-motion.js';
import { extractFeatures, type FeatureTimings, type ScanFeatures } from '../features/extract.js';
import type { Moments } from '../features/tls.js';
import { PoseCorrector } from './correction.js';
import { OdometryCalibration } from './odometry-calibration.js';
import { LineMap, type AssociationKind } from './line-map.js';
import { resolveSeedParams, type SeedSlamParams } from './params.js';
import { LineMapRaster } from './rasterize.js';
import { SegmentIndex } from './segment-index.js';
import { isFinitePose, OdometryGuard, type OdometryStep } from '../odometry-guard.js';
import { ErrorRate } from '../error-rate.js';

/** Below this motion [m] the direction of travel is undefined: the heading of a turn in place is the robot's. */
const STILL_M = 1e-6;
/** A later candidate must fit this much better than the earlier (more likely) one to win. */
const CANDIDATE_TIE = 0.1;
/** Odometry's rotation this much worse than configured: corrections also start from other headings, these many σ off. */
const ROTATION_SPREAD_SHARE = 1.5;
const ROTATION_SPREAD_SIGMAS = [-1.5, 1.5];
/** The fallback headings lie at least this far to either side [rad]: about the association gate. */
const FALLBACK_MIN_SPREAD = (15 * Math.PI) / 180;
/** Memory of the odometry's rotation error, per corrected step (~100 steps, as GridSlam's). */
const ROTATION_ERROR_DECAY = 0.99;

/** A prediction to correct from, and the motion from the last pose that the odometry prior weighs. */
interface Prediction {
  kind: 'odometry' | 'since-anchor' | 'constant-velocity' | 'stationary';
  predicted: Pose2;
  motion: number;
  turn: number;
  heading: number;
  /** The raw odometry increment (for the calibration), when the prediction is odometry's. */
  raw: Pose2 | null;
}

interface Corrected {
  pose: Pose2;
  from: Prediction['kind'];
  /** The prediction it was corrected from (a deskewed scan's second pass starts there too). */
  start: Prediction;
  corrected: boolean;
  note?: string;
  matched: number;
  iterations: number;
  indexMs: number;
}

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
  private readonly guard: OdometryGuard;
  /** Whether the last scan had odometry (a change is worth a note). */
  private hadOdometry: boolean | null = null;
  /** How wrong odometry's rotation has been lately (error-rate.ts), from the corrections of plausible steps. */
  private readonly rotationError: ErrorRate;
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
    this.rotationError = new ErrorRate(this.params.priorPerRad, this.params.predictionGuard ? ROTATION_ERROR_DECAY : 1, this.params.priorBaseRad);
    this.guard = new OdometryGuard({ odometry: 'auto', jumpSpeed: this.params.jumpSpeed, jumpAngularSpeed: this.params.jumpAngularSpeed, jumpDistance: this.params.jumpDistance });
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
    const odoPose = odometry && odometry.pose && isFinitePose(odometry.pose) ? odometry.pose : null;
    const sweep = p.deskew && isSwept(scan) ? this.motion.predict(scan.stamp, odoPose) : null;
    let features = extractFeatures(scan, p.features, ft, sweep && deskewTransforms(scan, sweep.twist, sweep.accel));
    let deskew: SeedSlamInfo['deskew'] = sweep ? { source: sweep.source, twist: sweep.twist, accel: sweep.accel, iterated: false } : undefined;
    if (deskew && sweep?.note !== undefined) deskew.note = sweep.note;
    const step = this.guard.observe(odometry, scan.stamp);
    const odo = step.useOdom || this.poses.length === 0 ? this.predictByOdometry(odometry) : this.predictByMotion(step);
    const modeNote = this.modeNote(step.useOdom);
    const t1 = performance.now();
    let c = this.correctStage(scan, features, this.candidates(step, odo));
    if (!c.corrected && p.predictionGuard && c.matched > 0) {
      // Odometry led nowhere the map recognises (a slip beyond the gates): let the scan try where
      // the robot was heading anyway, and headings to either side, before keeping odometry.
      const second = this.correctStage(scan, features, this.fallbacks(step, odo));
      if (second.corrected) c = second;
    }
    // The matcher's motion over the revolution: deskew again with it when that moves the points,
    // and correct once more from the prediction that won.
    const seen = sweep && c.corrected && this.poses.length > 0 ? this.motion.correct(between(this.current, c.pose)) : null;
    if (seen && deskewChange(scan, sweep!.twist, seen.twist, p.features.maxRangeM) > p.deskewIterateM) {
      const f = extractFeatures(scan, p.features, ft, deskewTransforms(scan, seen.twist, seen.accel));
      const again = this.correctStage(scan, f, [c.start]);
      if (again.corrected) {
        again.iterations += c.iterations;
        c = again;
        features = f;
        deskew = { source: 'matcher', twist: seen.twist, accel: seen.accel, iterated: true };
      }
    }
    const t2 = performance.now();
    const association = this.extendMap(features, c.pose);
    const t3 = performance.now();

    const fromOdometry = c.from === 'odometry' && !step.jumped && !step.frozen;
    if (odo.raw && c.corrected && fromOdometry) {
      this.calibration.learn(odo.raw, between(this.current, c.pose));
      this.rotationError.learn(odo.motion + Math.abs(odo.turn), Math.abs(wrapAngle(c.pose.theta - odo.predicted.theta)));
    }
    if (c.corrected) this.guard.trusted(this.current, c.pose, step, fromOdometry);
    else this.guard.untrusted();
    this.guard.endScan(scan.stamp);
    this.current = c.pose;
    this.poses.push({ ...c.pose });
    this.maybeKeyframe(scan, c.pose, deskew);
    const pose = c.pose;
    const predicted = odo.predicted;
    const info: SeedSlamInfo = {
      corrected: c.corrected,
      elapsedMs: performance.now() - t0,
      features,
      predicted,
      correction: { dx: pose.x - predicted.x, dy: pose.y - predicted.y, dtheta: wrapAngle(pose.theta - predicted.theta) },
      matched: c.matched,
      iterations: c.iterations,
      association,
      odometryScale: { trans: this.calibration.trans, rot: this.calibration.rot },
      timings: { clusteringMs: ft.clusteringMs, fitMs: ft.fitMs, correctionMs: t2 - t1, indexMs: c.indexMs, associationMs: t3 - t2 },
      mapSegments: this.lineMap.segments.length,
    };
    const notes = [modeNote, c.note, c.from !== 'odometry' && c.corrected && step.useOdom ? `corrected from the ${c.from} prediction` : undefined, step.warning].filter((x) => x);
    if (notes.length) info.note = notes.join('; ');
    if (deskew) info.deskew = deskew;
    this.lastScan = { scan: { ...scan, ranges: scan.ranges.slice() }, features };
    return { pose: { ...pose }, map: this.map, info };
  }

  /** Without odometry (absent, not a number, never moved): constant velocity from the last corrections. */
  private predictByMotion(step: OdometryStep): Prediction {
    const predicted = this.guard.constantVelocity(this.current, step.dt);
    const d = between(this.current, predicted);
    const motion = Math.hypot(d.x, d.y);
    return { kind: 'constant-velocity', predicted, motion, turn: d.theta, heading: this.current.theta + (motion > STILL_M ? Math.atan2(d.y, d.x) : 0), raw: null };
  }

  private modeNote(useOdom: boolean): string | undefined {
    const changed = this.hadOdometry !== useOdom && (!useOdom || this.hadOdometry !== null);
    this.hadOdometry = useOdom;
    if (!changed) return undefined;
    return useOdom ? 'odometry is back: predicting by it again' : 'no odometry (absent, not a number, or it never moved): correcting from constant velocity';
  }

  /** The odometry prediction (thesis 6.4), with the learnt scale; the last pose when odometry is unusable. */
  private predictByOdometry(odometry: Odometry): Prediction {
    const ok = odometry && odometry.pose && isFinitePose(odometry.pose);
    if (!ok) return { kind: 'stationary', predicted: { ...this.current }, motion: 0, turn: 0, heading: this.current.theta, raw: null };
    if (this.lastOdom === null) {
      // The map frame is the first odometry pose's (thesis 4.2); odometry that arrives late starts where the robot is.
      this.lastOdom = { ...odometry.pose };
      const at = this.poses.length === 0 ? { ...odometry.pose } : { ...this.current };
      return { kind: 'odometry', predicted: at, motion: 0, turn: 0, heading: at.theta, raw: null };
    }
    const raw = between(this.lastOdom, odometry.pose);
    this.lastOdom = { ...odometry.pose };
    const d = this.calibration.apply(raw);
    const motion = Math.hypot(d.x, d.y);
    const heading = this.current.theta + (motion > STILL_M ? Math.atan2(d.y, d.x) : 0);
    return { kind: 'odometry', predicted: compose(this.current, d), motion, turn: d.theta, heading, raw };
  }

  /**
   * Where to correct from: the odometry prediction, and — with the guard, when odometry froze or
   * its step is implausible — the motion since odometry last agreed and constant velocity
   * (odometry-guard.ts); the implausible odometry itself goes last.
   */
  private candidates(step: OdometryStep, odo: Prediction): Prediction[] {
    if (!this.params.predictionGuard || this.poses.length === 0) return [odo];
    const out: Prediction[] = [];
    const from = (kind: Prediction['kind'], pose: Pose2): Prediction => {
      const d = between(this.current, pose);
      const motion = Math.hypot(d.x, d.y);
      return { kind, predicted: pose, motion, turn: d.theta, heading: this.current.theta + (motion > STILL_M ? Math.atan2(d.y, d.x) : 0), raw: null };
    };
    const doubtful = step.jumped || step.frozen || odo.kind !== 'odometry';
    if (!step.useOdom) return [odo, from('stationary', this.current)];
    if (!step.jumped) out.push(odo);
    // A base that turns badly: Newton from the odometry heading may start outside the basin (and the
    // association gates); start also from headings a few σ to either side.
    const share = this.rotationError.share;
    if (!step.jumped && odo.kind === 'odometry' && share > ROTATION_SPREAD_SHARE) {
      const p = this.params;
      const sth = p.priorBaseRad + share * (p.priorPerRad * Math.abs(odo.turn) + p.priorRadPerM * odo.motion);
      for (const k of ROTATION_SPREAD_SIGMAS) out.push({ ...odo, predicted: { ...odo.predicted, theta: wrapAngle(odo.predicted.theta + k * sth) } });
    }
    const since = this.guard.sinceAnchor(step);
    if (since) out.push(from('since-anchor', since.pose));
    if (doubtful) out.push(from('constant-velocity', this.guard.constantVelocity(this.current, step.dt)));
    if (step.jumped) out.push(odo);
    return out;
  }

  /** After a failed correction: constant velocity, and the odometry prediction turned a few σ either way. */
  private fallbacks(step: OdometryStep, odo: Prediction): Prediction[] {
    const p = this.params;
    const out: Prediction[] = [];
    const cv = this.guard.constantVelocity(this.current, step.dt);
    const d = between(this.current, cv);
    const motion = Math.hypot(d.x, d.y);
    out.push({ kind: 'constant-velocity', predicted: cv, motion, turn: d.theta, heading: this.current.theta + (motion > STILL_M ? Math.atan2(d.y, d.x) : 0), raw: null });
    const sth = p.priorBaseRad + this.rotationError.share * (p.priorPerRad * Math.abs(odo.turn) + p.priorRadPerM * odo.motion);
    const spread = Math.max(FALLBACK_MIN_SPREAD, ROTATION_SPREAD_SIGMAS[1]! * sth);
    for (const k of [-1, 1]) out.push({ ...odo, predicted: { ...odo.predicted, theta: wrapAngle(odo.predicted.theta + k * spread) } });
    return out;
  }

  /** Pose correction (thesis 6.4) from each candidate; the best fit wins (more matched points, then lower residual). */
  private correctStage(scan: Scan, features: ScanFeatures, cands: Prediction[]): Corrected {
    const first = cands[0]!;
    const kept = (note: string): Corrected => ({ pose: first.predicted, from: first.kind, start: first, corrected: false, note, matched: 0, iterations: 0, indexMs: 0 });
    if (this.lineMap.segments.length === 0) return kept(this.poses.length === 0 ? 'first scan: map started at the odometry pose' : 'empty map: kept odometry');
    if (features.segments.length === 0) return kept('no wall segments in this scan: kept odometry');
    const ti = performance.now();
    if (this.indexVersion !== this.lineMap.version) {
      this.index.rebuild(this.lineMap.segments);
      this.indexVersion = this.lineMap.version;
    }
    const indexMs = performance.now() - ti;
    let best: Corrected | null = null;
    let bestFit = Infinity;
    for (const c of cands) {
      const r = this.corrector.correct(scan, features, this.index, c.predicted, c.motion, c.turn, c.heading, this.rotationError.share);
      // Fit: residual per matched point, over the number matched (twice the matches at the same residual fit twice as well).
      const fit = r.ok ? r.meanSquaredResidual / Math.max(1, r.matched) : Infinity;
      if (!best || fit < bestFit * (1 - CANDIDATE_TIE)) {
        best = { pose: r.pose, from: c.kind, start: c, corrected: r.ok, note: r.note, matched: r.matched, iterations: r.iterations, indexMs };
        bestFit = fit;
      }
    }
    return best!;
  }

  /** Map extension with the scan's segments placed by the (corrected) pose (thesis 6.3). */
  private extendMap(features: ScanFeatures, pose: Pose2): Record<AssociationKind, number> {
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
    return association;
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
