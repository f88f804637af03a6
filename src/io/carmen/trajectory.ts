import type { Pose2 } from '../../core/pose.js';
import type { CarmenEntry } from './reader.js';

/**
 * The trajectories a log holds, one pose per front-laser scan (FLASER / ROBOTLASER1) in log
 * order: the laser poses (odometry for SLAM) and, when the log has TRUEPOS lines, the true pose
 * of each scan: the TRUEPOS with the nearest stamp, which `rumbo log corrupt` writes right after
 * each scan with the same stamp.
 */
export interface LogTrajectories {
  stamps: number[];
  /** 1-based line of each scan. */
  lines: number[];
  odometry: Pose2[];
  /** Null when the log has no TRUEPOS lines. */
  truth: Pose2[] | null;
}

/** Largest stamp gap [s] between a scan and the TRUEPOS taken as its truth. */
export const MAX_TRUEPOS_GAP_S = 0.5;

export async function collectLogTrajectories(entries: AsyncIterable<CarmenEntry>): Promise<LogTrajectories> {
  const stamps: number[] = [];
  const lines: number[] = [];
  const odometry: Pose2[] = [];
  const tStamps: number[] = [];
  const tPoses: Pose2[] = [];
  for await (const { line, record: r } of entries) {
    if (r.type === 'FLASER' || r.type === 'ROBOTLASER1') {
      stamps.push(r.stamp);
      lines.push(line);
      odometry.push(r.laserPose);
    } else if (r.type === 'TRUEPOS') {
      tStamps.push(r.stamp);
      tPoses.push(r.truePose);
    }
  }
  if (tPoses.length === 0) return { stamps, lines, odometry, truth: null };
  // Both sequences are in log order; walk them together picking the nearest TRUEPOS.
  const truth: Pose2[] = [];
  let j = 0;
  for (let i = 0; i < stamps.length; i++) {
    const s = stamps[i]!;
    while (j + 1 < tStamps.length && Math.abs(tStamps[j + 1]! - s) <= Math.abs(tStamps[j]! - s)) j++;
    if (Math.abs(tStamps[j]! - s) > MAX_TRUEPOS_GAP_S) {
      throw new Error(`line ${lines[i]}: scan at stamp ${s} has no TRUEPOS within ${MAX_TRUEPOS_GAP_S} s`);
    }
    truth.push(tPoses[j]!);
  }
  return { stamps, lines, odometry, truth };
}
