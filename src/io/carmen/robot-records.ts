import type { Pose2 } from '../../core/pose.js';
import type { Scan } from '../../core/types.js';
import { LASER_TIMING_PARAM } from './parse.js';
import type { CarmenRecord } from './types.js';

/** One LDS revolution of a robot, as rumbo records it (simulator open loop, Pilot recorder). */
export interface RobotStep {
  scan: Scan;
  /** Odometry pose at the scan (the laser sits at the robot centre; its yaw is in the scan). */
  odometry: Pose2;
  /** True pose (world frame), where there is one: written as TRUEPOS. */
  truth?: Pose2;
  /** Forward [m/s] and turn [rad/s] speed at the scan. */
  tv: number;
  rv: number;
  host: string;
}

/**
 * The CARMEN records of one revolution, all with the scan's stamp: ODOM, the scan's beam
 * timing (`PARAM rumbo_laser_timing <time_increment> <scan_time>`, read back onto the laser
 * records after it; `0 0` for an instantaneous scan), ROBOTLASER1 and, when there is truth,
 * TRUEPOS. `rumbo slam` and `rumbo eval` read them back.
 */
export function robotStepRecords(s: RobotStep): CarmenRecord[] {
  const { scan, odometry: odom, tv, rv } = s;
  const st = { stamp: scan.stamp, host: s.host, loggerStamp: scan.stamp };
  // CARMEN has no NaN convention: a missing return is written as the maximum range.
  const ranges = new Float32Array(scan.ranges.length);
  for (let i = 0; i < ranges.length; i++) {
    const r = scan.ranges[i]!;
    ranges[i] = Number.isFinite(r) ? r : scan.rangeMax;
  }
  const timing = `${scan.timeIncrement ?? 0} ${scan.scanTime ?? 0}`;
  const out: CarmenRecord[] = [
    { type: 'ODOM', pose: odom, tv, rv, accel: 0, ...st },
    { type: 'PARAM', name: LASER_TIMING_PARAM, value: timing, ...st },
    {
      type: 'ROBOTLASER1',
      laserType: 0,
      startAngle: scan.angleMin,
      fov: scan.angleIncrement * scan.ranges.length,
      angularResolution: scan.angleIncrement,
      maxRange: scan.rangeMax,
      accuracy: 0.01,
      remissionMode: 0,
      ranges,
      remissions: new Float32Array(0),
      laserPose: odom,
      robotPose: odom,
      tv,
      rv,
      forwardSafetyDist: 0,
      sideSafetyDist: 0,
      turnAxis: 0,
      ...st,
    },
  ];
  if (s.truth) out.push({ type: 'TRUEPOS', truePose: s.truth, odomPose: odom, ...st });
  return out;
}
