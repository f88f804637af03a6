import { compose, type Pose2 } from '../../core/pose.js';
import type { DrawContext } from './draw-context.js';

/**
 * Where the scan was taken from, in the world: the true pose when the simulator knows it
 * (rays then meet the true walls), else the estimate carried into the world.
 */
export function sensorPose(dc: DrawContext): Pose2 | null {
  const { run } = dc;
  if (run.truePose) return run.truePose;
  if (run.estPose) return compose(dc.mapToWorld, run.estPose);
  return null;
}
