import type { Pose2 } from '../../core/pose.js';

/**
 * One line of a CARMEN log (http://carmen.sourceforge.net/logger_playback.html style).
 * Every record may carry the trailing `ipc_timestamp host logger_timestamp` triple;
 * `stamp` is the ipc timestamp [s].
 */
export interface CarmenStampInfo {
  stamp: number;
  host: string;
  loggerStamp: number;
}

/**
 * When a laser record's beams were measured, from rumbo's `PARAM rumbo_laser_timing
 * <time_increment> <scan_time>` line before it (docs/carmen.md): the Scan's timeIncrement and
 * scanTime (src/core/types.ts), the record's stamp being its last beam's time. Records
 * without it are instantaneous (every log not written by rumbo).
 */
export interface CarmenLaserTiming {
  timeIncrement: number;
  scanTime: number;
}

export type CarmenRecord =
  | ({ type: 'PARAM'; name: string; value: string } & Partial<CarmenStampInfo>)
  | ({ type: 'ODOM'; pose: Pose2; tv: number; rv: number; accel: number } & CarmenStampInfo)
  | ({ type: 'TRUEPOS'; truePose: Pose2; odomPose: Pose2 } & CarmenStampInfo)
  | ({
      /** FLASER = front laser, RLASER = rear laser; 180° starting at −90° (180 or 181/361 beams). */
      type: 'FLASER' | 'RLASER';
      ranges: Float32Array;
      /** Laser pose in the world (corrected in the shared datasets). */
      laserPose: Pose2;
      /** Odometry pose at the scan. */
      odomPose: Pose2;
      /** Set by the reader from the last timing PARAM (never written by formatCarmenRecord). */
      timing?: CarmenLaserTiming;
    } & CarmenStampInfo)
  | ({
      type: 'ROBOTLASER1';
      laserType: number;
      startAngle: number;
      fov: number;
      angularResolution: number;
      maxRange: number;
      accuracy: number;
      remissionMode: number;
      ranges: Float32Array;
      remissions: Float32Array;
      laserPose: Pose2;
      robotPose: Pose2;
      tv: number;
      rv: number;
      forwardSafetyDist: number;
      sideSafetyDist: number;
      turnAxis: number;
      /** Set by the reader from the last timing PARAM (never written by formatCarmenRecord). */
      timing?: CarmenLaserTiming;
    } & CarmenStampInfo)
  | { type: 'COMMENT'; text: string }
  /** Known-but-ignored or unknown message kinds (NEFF, SYNC, …), kept for round trips. */
  | { type: 'OTHER'; name: string; fields: string[] };

/** A line the reader could not parse: where and why (1-based line number, field name). */
export interface CarmenError {
  line: number;
  /** Message kind of the line (FLASER, ODOM, …) when it could be read. */
  kind?: string;
  field?: string;
  message: string;
}
