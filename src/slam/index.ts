import type { SlamEngine } from '../core/contracts.js';
import { SeedSlam } from './seed/index.js';
import { GridSlam } from './grid/index.js';
import { StallSmoother } from './stall-smoother.js';

export { SlamParamError } from './params-check.js';

export type SlamName = 'seed' | 'grid';
export const SLAM_NAMES: readonly SlamName[] = ['seed', 'grid'];

/**
 * The one SLAM entry point for sim, logs and the robot (DESIGN.md). Every engine sits behind the
 * stall smoother (stall-smoother.ts) unless `stallSmoothing: false`: frozen-then-caught-up
 * odometry is spread over the scans it froze on before the engine sees it.
 */
export function createSlam(name: SlamName, options: Record<string, unknown> = {}): SlamEngine {
  const { stallSmoothing, ...engineOptions } = options;
  if (stallSmoothing !== undefined && typeof stallSmoothing !== 'boolean') throw new Error(`option 'stallSmoothing' must be true or false, got ${String(stallSmoothing)}`);
  const engine = name === 'seed' ? new SeedSlam(engineOptions) : new GridSlam(engineOptions);
  return stallSmoothing === false ? engine : new StallSmoother(engine);
}
