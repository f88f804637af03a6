import type { Scan } from '../../core/types.js';
import { clusterPoints, DEFAULT_CLUSTERING, type Cluster, type ClusteringParams } from './clustering.js';
import { iterativeEndPointFit } from './iepf.js';
import { addPoints, emptyMoments, fitLine, projectOntoLine, sumMoments, type Moments } from './tls.js';

/**
 * The thesis's feature extraction (6.2, figure 25) as one pipeline over a scan:
 * valid points → clusters (6.2.1) → iterative end-point fit per cluster (6.2.2) → drop short
 * segments → merge collinear close neighbours → total least-squares refit. Every stage's output
 * is kept as plain data (indices into `points`) so the UI can draw thesis figures 26–30.
 * All coordinates are in the scan's (robot) frame [m].
 */

export interface FeatureParams {
  clustering: ClusteringParams;
  /** IEPF split threshold [m] (thesis 6.2.2 "valor umbral"). */
  splitThresholdM: number;
  /** Segments shorter than this [m] are dropped (thesis 6.2.2, end). */
  minSegmentLengthM: number;
  /** Segments with fewer points are dropped. */
  minSegmentPoints: number;
  /** Neighbours whose directions differ by less than this [rad] may merge. */
  mergeAngleRad: number;
  /** ... and whose end points lie within this [m] of each other's line. */
  mergeDistanceM: number;
  /** ... and whose facing end points are at most this far apart [m]. */
  mergeGapM: number;
  /** Points beyond this range [m] are not used for features (far points are sparse and noisy). */
  maxRangeM: number;
  /** Segments whose points scatter more than this RMS [m] about their line are dropped (clutter). */
  maxRmsM: number;
}

/** A scan whose beams span 2π within this [rad] is a full circle: its first and last beams are neighbours. */
const FULL_CIRCLE_TOLERANCE = 1e-6;

export const DEFAULT_FEATURES: Readonly<FeatureParams> = Object.freeze({
  clustering: DEFAULT_CLUSTERING,
  splitThresholdM: 0.05, // a few range-noise σ: walls stay whole, corners split
  minSegmentLengthM: 0.3, // shorter pieces are chair legs and clutter, not walls
  minSegmentPoints: 6,
  mergeAngleRad: (5 * Math.PI) / 180,
  mergeDistanceM: 0.06,
  mergeGapM: 0.5,
  maxRangeM: 15, // beyond this a 1° laser's points are > 25 cm apart
  maxRmsM: 0.05,
});

/** A wall segment from the scan, in the scan frame. */
export interface FeatureSegment {
  x1: number;
  y1: number;
  x2: number;
  y2: number;
  /** Line normal direction [rad] and distance [m] (x cos θ + y sin θ = ρ, ρ ≥ 0). */
  theta: number;
  rho: number;
  /** First and last point index (inclusive) in `points` (merged segments span the gap). */
  first: number;
  last: number;
  /** Number of points fitted. */
  n: number;
  /** RMS distance of the points to the line [m]. */
  rms: number;
  moments: Moments;
}

export interface RawSegment {
  /** Point indices of both ends (inclusive); consecutive segments share an end inside a cluster. */
  first: number;
  last: number;
}

export interface ScanFeatures {
  /** Valid points used, packed [x0, y0, …], in beam order (starting at a gap for full circles). */
  points: Float64Array;
  /** Beam index of each point. */
  beams: Int32Array;
  clusters: Cluster[];
  droppedClusters: Cluster[];
  /** IEPF break points (point indices), cluster ends included. */
  splits: number[];
  /** IEPF segments before dropping and merging. */
  rawSegments: RawSegment[];
  /** Final segments after dropping, merging and the TLS refit. */
  segments: FeatureSegment[];
}

/**
 * Valid points of a scan within maxRange, with their angles and ranges. For a full-circle scan
 * the arrays start after the widest gap between consecutive points so that no cluster crosses
 * the seam between the last and the first beam. With `deskew` (per-beam transforms from
 * deskewTransforms, src/core/deskew.ts) the points are moved to the robot frame at the scan's
 * stamp; angles and ranges stay the beams' own (clustering's thresholds need only their
 * spacing, which a revolution's motion barely changes).
 */
export function scanPoints(
  scan: Scan,
  maxRange = Infinity,
  deskew: Float64Array | null = null,
): { xy: Float64Array; angles: Float64Array; ranges: Float64Array; beams: Int32Array } {
  const n = scan.ranges.length;
  let count = 0;
  for (let i = 0; i < n; i++) {
    const r = scan.ranges[i]!;
    if (r === r && r <= maxRange && r >= scan.rangeMin) count++;
  }
  const beams = new Int32Array(count);
  const pts = new Float64Array(2 * count);
  let k = 0;
  for (let i = 0; i < n; i++) {
    const r = scan.ranges[i]!;
    if (!(r === r && r <= maxRange && r >= scan.rangeMin)) continue;
    const a = scan.angleMin + i * scan.angleIncrement;
    const x = r * Math.cos(a), y = r * Math.sin(a);
    if (deskew) {
      const c = deskew[4 * i]!, s = deskew[4 * i + 1]!;
      pts[2 * k] = c * x - s * y + deskew[4 * i + 2]!;
      pts[2 * k + 1] = s * x + c * y + deskew[4 * i + 3]!;
    } else {
      pts[2 * k] = x;
      pts[2 * k + 1] = y;
    }
    beams[k++] = i;
  }
  const fullCircle = Math.abs(n * scan.angleIncrement) >= 2 * Math.PI - FULL_CIRCLE_TOLERANCE;
  let shift = 0;
  if (fullCircle && count > 1) {
    let best = -1;
    for (let j = 0; j < count; j++) {
      const b = (j + 1) % count;
      const gap = (pts[2 * b]! - pts[2 * j]!) ** 2 + (pts[2 * b + 1]! - pts[2 * j + 1]!) ** 2;
      if (gap > best) {
        best = gap;
        shift = b;
      }
    }
  }
  const xy = new Float64Array(2 * count);
  const angles = new Float64Array(count);
  const ranges = new Float64Array(count);
  const order = new Int32Array(count);
  for (let j = 0; j < count; j++) {
    const src = (j + shift) % count;
    const b = beams[src]!;
    order[j] = b;
    // Unwrap angles across the seam so consecutive differences stay small.
    angles[j] = scan.angleMin + (b + (j + shift >= count ? n : 0)) * scan.angleIncrement;
    ranges[j] = scan.ranges[b]!;
    xy[2 * j] = pts[2 * src]!;
    xy[2 * j + 1] = pts[2 * src + 1]!;
  }
  return { xy, angles, ranges, beams: order };
}

function segmentFrom(xy: Float64Array, first: number, last: number, m: Moments): FeatureSegment {
  const f = fitLine(m);
  const a = projectOntoLine(f.theta, f.rho, xy[2 * first]!, xy[2 * first + 1]!);
  const b = projectOntoLine(f.theta, f.rho, xy[2 * last]!, xy[2 * last + 1]!);
  return { x1: a.x, y1: a.y, x2: b.x, y2: b.y, theta: f.theta, rho: f.rho, first, last, n: m.n, rms: f.rms, moments: m };
}

/** More missing beams than this between two wall pieces is a view through the gap, not a dropout. */
const MAX_MISSING_BEAMS_TO_MERGE = 1;

/**
 * Did the beams between segment a's last point and b's first look through the gap between
 * them? They did if one returned from behind a's line, or if more than a dropout's worth of
 * them returned nothing. Then the gap is a doorway, not a wall hidden behind something in
 * front of it (a chair leg), and the two pieces must not be merged into one wall across it.
 */
function seenThrough(a: FeatureSegment, b: FeatureSegment, xy: Float64Array, beams: Int32Array, nBeams: number, tolerance: number): boolean {
  const c = Math.cos(a.theta);
  const s = Math.sin(a.theta);
  for (let k = a.last + 1; k < b.first; k++) {
    // The sensor is at the origin, on the side of the line where x·cosθ + y·sinθ < ρ.
    if (c * xy[2 * k]! + s * xy[2 * k + 1]! > a.rho + tolerance) return true;
  }
  const beamGap = (beams[b.first]! - beams[a.last]! - 1 + nBeams) % nBeams;
  return beamGap - Math.max(0, b.first - a.last - 1) > MAX_MISSING_BEAMS_TO_MERGE;
}

function pointLineDistance(s: FeatureSegment, x: number, y: number): number {
  return Math.abs(Math.cos(s.theta) * x + Math.sin(s.theta) * y - s.rho);
}

function directionDiff(a: FeatureSegment, b: FeatureSegment): number {
  // Lines, not vectors: θ and θ + π are the same direction.
  let d = Math.abs(a.theta - b.theta) % Math.PI;
  if (d > Math.PI / 2) d = Math.PI - d;
  return d;
}

/** Where extractFeatures spent its time [ms], filled in when passed. */
export interface FeatureTimings {
  clusteringMs: number;
  fitMs: number;
}

/** The scan's features; with `deskew` (see scanPoints) in the robot frame at the scan's stamp. */
export function extractFeatures(scan: Scan, params: Partial<FeatureParams> = {}, timings?: FeatureTimings, deskew: Float64Array | null = null): ScanFeatures {
  const p = { ...DEFAULT_FEATURES, ...params };
  const t0 = timings ? performance.now() : 0;
  const { xy, angles, ranges, beams } = scanPoints(scan, p.maxRangeM, deskew);
  const { clusters, dropped } = clusterPoints(xy, angles, ranges, p.clustering, scan.angleIncrement);
  const t1 = timings ? performance.now() : 0;
  const splits: number[] = [];
  const rawSegments: RawSegment[] = [];
  const kept: FeatureSegment[] = [];
  for (const c of clusters) {
    const breaks = iterativeEndPointFit(xy, p.splitThresholdM, c.start, c.end);
    for (const b of breaks) splits.push(b);
    for (let k = 0; k + 1 < breaks.length; k++) {
      const first = breaks[k]!, last = breaks[k + 1]!;
      rawSegments.push({ first, last });
      if (last - first + 1 < p.minSegmentPoints) continue;
      const len = Math.hypot(xy[2 * last]! - xy[2 * first]!, xy[2 * last + 1]! - xy[2 * first + 1]!);
      if (len < p.minSegmentLengthM) continue;
      // Fit without the shared corner points so neighbouring walls don't bend each other.
      const inner = last - first + 1 > p.minSegmentPoints + 2;
      const m = addPoints(emptyMoments(), xy, inner ? first + 1 : first, inner ? last : last + 1);
      kept.push(segmentFrom(xy, first, last, m));
    }
  }
  // Merge collinear, close neighbours (in scan order, also across cluster gaps).
  const merged: FeatureSegment[] = [];
  for (const s of kept) {
    const prev = merged[merged.length - 1];
    if (prev) {
      const gap = Math.hypot(s.x1 - prev.x2, s.y1 - prev.y2);
      if (
        gap <= p.mergeGapM &&
        directionDiff(prev, s) <= p.mergeAngleRad &&
        pointLineDistance(prev, s.x1, s.y1) <= p.mergeDistanceM &&
        pointLineDistance(prev, s.x2, s.y2) <= p.mergeDistanceM &&
        !seenThrough(prev, s, xy, beams, scan.ranges.length, p.mergeDistanceM)
      ) {
        merged[merged.length - 1] = segmentFrom(xy, prev.first, s.last, sumMoments(prev.moments, s.moments));
        continue;
      }
    }
    merged.push(s);
  }
  const segments = merged.filter((s) => s.rms <= p.maxRmsM);
  if (timings) {
    timings.clusteringMs = t1 - t0;
    timings.fitMs = performance.now() - t1;
  }
  return { points: xy, beams, clusters, droppedClusters: dropped, splits, rawSegments, segments };
}
