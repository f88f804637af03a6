import type { Pose2 } from '../core/pose.js';
import { absoluteTrajectoryError, type AteResult } from './ate.js';
import { localError, revisitError, type RelativeError, type RelativeErrorOptions } from './relative-error.js';

export * from './ate.js';
export * from './relative-error.js';

export interface TrajectoryScore {
  /** Consecutive scans. */
  local: RelativeError;
  /** Scan pairs that revisit a place (see DEFAULT_RELATIVE_ERROR). */
  revisit: RelativeError;
  ate: AteResult;
  poses: number;
}

/** Local, revisit and ATE scores of an estimated trajectory against the truth, pose for pose. */
export function scoreTrajectory(est: readonly Pose2[], truth: readonly Pose2[], options: Partial<RelativeErrorOptions> = {}): TrajectoryScore {
  return { local: localError(est, truth), revisit: revisitError(est, truth, options), ate: absoluteTrajectoryError(est, truth), poses: est.length };
}
