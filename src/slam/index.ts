import type { SlamEngine } from '../core/contracts.js';
import type { LidarNoise } from '../core/params.js';
import { SeedSlam } from './seed/index.js';
import { GridSlam } from './grid/index.js';
import { DeskewingSlam } from './deskewing.js';
import { StallSmoother } from './stall-smoother.js';

export { SlamParamError } from './params-check.js';

export type SlamName = 'seed' | 'grid';
export const SLAM_NAMES: readonly SlamName[] = ['seed', 'grid'];

function booleanOption(options: Record<string, unknown>, name: string): boolean | undefined {
  const v = options[name];
  if (v !== undefined && typeof v !== 'boolean') throw new Error(`option '${name}' must be true or false, got ${String(v)}`);
  return v;
}

/**
 * The one SLAM entry point for sim, logs and the robot (DESIGN.md). From the outside in:
 *
 * - the stall smoother (stall-smoother.ts) unless `stallSmoothing: false`: frozen-then-caught-up
 *   odometry is spread over the scans it froze on before anything else sees it. It comes first
 *   so that deskewing gets the smoothed odometry: the motion across a held revolution is then
 *   the caught-up motion spread by time, not a guess from before the stall;
 * - deskewing of swept scans (docs/design.md, "Time in a scan"): SeedSlam does its own (with a
 *   second pass on the matched motion), GridSlam gets DeskewingSlam unless `deskew: false`;
 * - the engine.
 */
export function createSlam(name: SlamName, options: Record<string, unknown> = {}): SlamEngine {
  const stallSmoothing = booleanOption(options, 'stallSmoothing');
  const { stallSmoothing: _s, ...engineOptions } = options;
  let engine: SlamEngine;
  if (name === 'seed') engine = new SeedSlam(engineOptions);
  else {
    const deskew = booleanOption(engineOptions, 'deskew');
    const { deskew: _d, ...gridOptions } = engineOptions;
    engine = deskew === false ? new GridSlam(gridOptions) : new DeskewingSlam(new GridSlam(gridOptions));
  }
  return stallSmoothing === false ? engine : new StallSmoother(engine);
}

/** The engine inside createSlam's wrappers (the stall smoother, deskewing): what it is, for code that asks. */
export function innerEngine(slam: SlamEngine): SlamEngine {
  let e = slam;
  while (e instanceof StallSmoother || e instanceof DeskewingSlam) e = e.inner;
  return e;
}

/**
 * Engine options for a laser whose range noise is known (the simulator's, the app's LDS): GridSlam
 * fades each beam's free-space update over the last few σ before its return (insert-scan.ts).
 * `seed` noise ρ(1 + u·f), u uniform in [−1, 1], has σ = f/√3 of the range. Nothing for SeedSlam,
 * nor for an ideal laser; logs say nothing of their laser, so they get nothing either.
 */
export function sensorNoiseOptions(engine: SlamName, noise: LidarNoise): Record<string, number> {
  if (engine !== 'grid' || noise.model === 'none') return {};
  if (noise.model === 'seed') return { rangeNoiseShare: noise.f / Math.sqrt(3), rangeNoiseMin: 0 };
  return { rangeNoiseShare: noise.sigmaRel, rangeNoiseMin: noise.sigmaMin };
}
