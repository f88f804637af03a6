import type { Pose2 } from '../../core/pose.js';
import type { SlamEngine, SlamMap, SlamUpdate } from '../../core/contracts.js';
import type { Odometry, Scan } from '../../core/types.js';

// Placeholder until its issue lands; replaced by the real engine.
export class GridSlam implements SlamEngine {
  readonly name = 'grid';
  constructor(_options: Record<string, unknown> = {}) {}
  get map(): SlamMap {
    throw new Error('GridSlam is not built yet');
  }
  update(_scan: Scan, _odometry: Odometry): SlamUpdate {
    throw new Error('GridSlam is not built yet');
  }
  pose(): Pose2 {
    throw new Error('GridSlam is not built yet');
  }
  trajectory(): Pose2[] {
    return [];
  }
}
