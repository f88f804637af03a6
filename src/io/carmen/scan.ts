import type { Pose2 } from '../../core/pose.js';
import type { Odometry, Scan } from '../../core/types.js';
import type { CarmenRecord } from './types.js';

export type CarmenLaserRecord = Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' | 'ROBOTLASER1' }>;

export interface CarmenScanOptions {
  /**
   * Ranges at or beyond this [m] are "no return" → NaN. SICK lasers in the classic CARMEN logs
   * report 80–81.9 m when nothing came back; ROBOTLASER1 uses its own maximum_range when smaller.
   */
  maxRange: number;
  /** Ranges below this [m] are treated as invalid → NaN. */
  minRange: number;
}

export const DEFAULT_CARMEN_SCAN: Readonly<CarmenScanOptions> = Object.freeze({ maxRange: 80, minRange: 0.01 });

export function isLaserRecord(r: CarmenRecord): r is CarmenLaserRecord {
  return r.type === 'FLASER' || r.type === 'RLASER' || r.type === 'ROBOTLASER1';
}

/**
 * Beam geometry of a laser record. FLASER/RLASER carry no angles: by CARMEN convention they span
 * 180° starting at −90°: 181 or 361 beams put a beam at both ends (step π/(n−1)); 180 or 360 beams
 * (and any other count) step π/n from −90°. ROBOTLASER1 carries start angle and resolution.
 */
export function laserGeometry(rec: CarmenLaserRecord): { angleMin: number; angleIncrement: number } {
  if (rec.type === 'ROBOTLASER1') return { angleMin: rec.startAngle, angleIncrement: rec.angularResolution };
  const n = rec.ranges.length;
  const inc = n % 2 === 1 && n > 1 ? Math.PI / (n - 1) : Math.PI / Math.max(1, n);
  return { angleMin: -Math.PI / 2, angleIncrement: inc };
}

/**
 * A laser record as a Scan plus the odometry it came with, stamped at the record's ipc
 * timestamp (its last beam, when the record has a timing: CarmenLaserTiming). The laser pose is taken as odometry
 * (in the shared corrected logs it is the reference pose; after `rumbo log corrupt` it drifts).
 * TRUEPOS is never consulted here: SLAM must not see ground truth.
 */
export function laserRecordToScan(
  rec: CarmenLaserRecord,
  options: Partial<CarmenScanOptions> = {},
): { scan: Scan; odometry: Odometry } {
  const o = { ...DEFAULT_CARMEN_SCAN, ...options };
  const maxRange = rec.type === 'ROBOTLASER1' && rec.maxRange > 0 ? Math.min(o.maxRange, rec.maxRange) : o.maxRange;
  const ranges = new Float32Array(rec.ranges.length);
  for (let i = 0; i < ranges.length; i++) {
    const r = rec.ranges[i]!;
    ranges[i] = r >= o.minRange && r < maxRange ? r : NaN;
  }
  const { angleMin, angleIncrement } = laserGeometry(rec);
  const pose: Pose2 = { ...rec.laserPose };
  const scan: Scan = { stamp: rec.stamp, angleMin, angleIncrement, rangeMin: o.minRange, rangeMax: maxRange, ranges };
  // Beam times only where the log says (rumbo's timing PARAM): CARMEN's own lasers are instantaneous.
  if (rec.timing) {
    scan.timeIncrement = rec.timing.timeIncrement;
    scan.scanTime = rec.timing.scanTime;
  }
  return {
    scan,
    odometry: { stamp: rec.stamp, pose },
  };
}
