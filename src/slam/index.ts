import type { SlamEngine } from '../core/contracts.js';
import { SeedSlam } from './seed/index.js';
import { GridSlam } from './grid/index.js';
import { DeskewingSlam } from './deskewing.js';

export type SlamName = 'seed' | 'grid';
export const SLAM_NAMES: readonly SlamName[] = ['seed', 'grid'];

/**
 * The one SLAM entry point for sim, logs and the robot (DESIGN.md). Both engines deskew swept
 * scans (docs/design.md, "Time in a scan"): SeedSlam itself, GridSlam through DeskewingSlam
 * (option `deskew: false` hands it the raw scans).
 */
export function createSlam(name: SlamName, options: Record<string, unknown> = {}): SlamEngine {
  switch (name) {
    case 'seed':
      return new SeedSlam(options);
    case 'grid': {
      const { deskew, ...rest } = options;
      if (deskew !== undefined && typeof deskew !== 'boolean') throw new Error(`GridSlam: 'deskew' must be true or false`);
      const grid = new GridSlam(rest);
      return deskew === false ? grid : new DeskewingSlam(grid);
    }
  }
}
