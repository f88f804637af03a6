import type { SlamEngine } from '../core/contracts.js';
import { SeedSlam } from './seed/index.js';
import { GridSlam } from './grid/index.js';

export { SlamParamError } from './params-check.js';

export type SlamName = 'seed' | 'grid';
export const SLAM_NAMES: readonly SlamName[] = ['seed', 'grid'];

/** The one SLAM entry point for sim, logs and the robot (DESIGN.md). */
export function createSlam(name: SlamName, options: Record<string, unknown> = {}): SlamEngine {
  switch (name) {
    case 'seed':
      return new SeedSlam(options);
    case 'grid':
      return new GridSlam(options);
  }
}
