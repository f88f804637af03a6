import type { Pose2 } from './pose.js';

/**
 * A laser scan, shaped like ROS sensor_msgs/LaserScan. Beam i points at
 * angleMin + i·angleIncrement in the robot frame (CCW, 0 = forward). A missing
 * return is NaN. 360° LDS scans and 180° CARMEN scans are both just Scans.
 *
 * Time (docs/design.md, Contracts): a spinning sensor measures its beams one after another,
 * `timeIncrement` apart, from a robot that keeps moving. `stamp` is the time of the beam
 * measured last, the end of the revolution: the odometry and the truth paired with a scan are
 * at its stamp, and deskewing brings every beam to the robot's pose at the stamp. Beam i was
 * measured at `beamTime(scan, i)`. A sensor turning the other way (the XV-11 turns clockwise)
 * is written with a negative timeIncrement: then beam 0 is the last one measured.
 */
export interface Scan {
  /** Time of the beam measured last (the end of the revolution) [s]. */
  stamp: number;
  angleMin: number;
  angleIncrement: number;
  rangeMin: number;
  rangeMax: number;
  ranges: Float32Array;
  /**
   * Time from beam i to beam i + 1 [s], like LaserScan's time_increment: 1/(rate·beams) for a
   * spinning LDS, negative when the beams were measured from the last index down. Absent or 0:
   * all beams at the stamp (an instantaneous scan: old logs, a deskewed scan).
   */
  timeIncrement?: number;
  /** Time between the starts of two revolutions [s], like LaserScan's scan_time; absent or 0 = unknown. */
  scanTime?: number;
}

/** True when the scan's beams were measured at different times (it may need deskewing). */
export function isSwept(scan: Scan): boolean {
  const dt = scan.timeIncrement;
  return dt !== undefined && dt !== 0 && Number.isFinite(dt);
}

/** Time of beam i relative to the scan's stamp [s]: 0 for the beam measured last, negative before. */
export function beamTimeOffset(scan: Scan, i: number): number {
  const dt = scan.timeIncrement ?? 0;
  if (!(dt !== 0 && Number.isFinite(dt))) return 0;
  return dt > 0 ? (i - (scan.ranges.length - 1)) * dt : i * dt;
}

/** Time beam i was measured [s] (see Scan). */
export function beamTime(scan: Scan, i: number): number {
  return scan.stamp + beamTimeOffset(scan, i);
}

/** Cumulative wheel odometry in the `odom` frame (drifts, never jumps by itself). */
export interface Odometry {
  stamp: number;
  pose: Pose2;
  /**
   * The pose was not measured: a wrapper guessed it (the stall smoother spreads a catch-up over
   * the scans the odometry froze on). An engine takes it as a hint the scan must confirm, never
   * as a measurement to trust or to learn the odometry's error from.
   */
  estimated?: boolean;
  /**
   * The odometry froze here while the scans said the robot moved, and what it reported next was
   * no catch-up (the stall smoother's verdict): whatever moved the robot, the wheels did not
   * measure it. A carry looks like this (picked up, put down, then ordinary steps), and so does
   * a stall whose motion cancelled (a turn and back); the engine must let the scan decide.
   */
  unmeasured?: boolean;
}

/** Wheel surface speeds [m/s], what the steppers do. Positive drives forward. */
export interface DriveCommand {
  left: number;
  right: number;
}

export const STOP: Readonly<DriveCommand> = Object.freeze({ left: 0, right: 0 });

/**
 * Where a row-major grid lies in its frame: cells of `resolution` [m] from the cell at
 * (originX, originY) (its lower-left corner), +x along a row, +y up the rows.
 */
export interface GridExtent {
  /** Cell edge [m]. */
  resolution: number;
  originX: number;
  originY: number;
  width: number;
  height: number;
}

/**
 * An occupancy grid shaped like ROS nav_msgs/OccupancyGrid (see GridExtent). Values are
 * occupancy probability in percent 0..100, or -1 for unknown.
 */
export interface OccupancyGrid extends GridExtent {
  data: Int8Array;
}

/**
 * The end points of every valid beam of a scan no farther than maxRange [m], in the robot
 * frame, packed [x0, y0, x1, y1, ...] (transformPointsInPlace takes them to another frame).
 */
export function scanToPoints(scan: Scan, maxRange = Infinity): Float64Array {
  let n = 0;
  for (let i = 0; i < scan.ranges.length; i++) {
    const r = scan.ranges[i]!;
    if (Number.isFinite(r) && r <= maxRange) n++;
  }
  const out = new Float64Array(2 * n);
  let k = 0;
  for (let i = 0; i < scan.ranges.length; i++) {
    const r = scan.ranges[i]!;
    if (!Number.isFinite(r) || r > maxRange) continue;
    const a = scan.angleMin + i * scan.angleIncrement;
    out[k++] = r * Math.cos(a);
    out[k++] = r * Math.sin(a);
  }
  return out;
}
