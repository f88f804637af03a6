import type { Pose2 } from './pose.js';

/**
 * A laser scan, shaped like ROS sensor_msgs/LaserScan. Beam i points at
 * angleMin + i·angleIncrement in the robot frame (CCW, 0 = forward). A missing
 * return is NaN. 360° LDS scans and 180° CARMEN scans are both just Scans.
 */
export interface Scan {
  /** Time of the scan [s]. */
  stamp: number;
  angleMin: number;
  angleIncrement: number;
  rangeMin: number;
  rangeMax: number;
  ranges: Float32Array;
}

/** Cumulative wheel odometry in the `odom` frame (drifts, never jumps by itself). */
export interface Odometry {
  stamp: number;
  pose: Pose2;
}

/** Wheel surface speeds [m/s], what the steppers do. Positive drives forward. */
export interface DriveCommand {
  left: number;
  right: number;
}

export const STOP: Readonly<DriveCommand> = Object.freeze({ left: 0, right: 0 });

/**
 * An occupancy grid shaped like ROS nav_msgs/OccupancyGrid: row-major from the cell at
 * (originX, originY) (its lower-left corner), +x along a row, +y up the rows. Values are
 * occupancy probability in percent 0..100, or -1 for unknown.
 */
export interface OccupancyGrid {
  /** Cell edge [m]. */
  resolution: number;
  originX: number;
  originY: number;
  width: number;
  height: number;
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
