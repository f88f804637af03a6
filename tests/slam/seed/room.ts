import { raySegmentDistance, type Segment } from '../../../src/core/segment.js';
import type { Pose2 } from '../../../src/core/pose.js';
import type { Scan } from '../../../src/core/types.js';
import { Rng } from '../../../src/core/rng.js';

/** A 6 m × 4 m room with a pillar: enough structure to fix x, y and heading. */
export const ROOM: Segment[] = [
  { x1: -3, y1: -2, x2: 3, y2: -2 },
  { x1: 3, y1: -2, x2: 3, y2: 2 },
  { x1: 3, y1: 2, x2: -3, y2: 2 },
  { x1: -3, y1: 2, x2: -3, y2: -2 },
  { x1: 0.5, y1: 0.5, x2: 1.0, y2: 0.5 },
  { x1: 1.0, y1: 0.5, x2: 1.0, y2: 1.0 },
  { x1: 1.0, y1: 1.0, x2: 0.5, y2: 1.0 },
  { x1: 0.5, y1: 1.0, x2: 0.5, y2: 0.5 },
];

/** An ideal 360-beam scan of `walls` from `pose` (optional Gaussian range noise σ [m]). */
export function castScan(walls: readonly Segment[], pose: Pose2, beams = 360, noiseSigma = 0, rng?: Rng, fov = 2 * Math.PI, angleMin = -Math.PI): Scan {
  const inc = fov / beams;
  const ranges = new Float32Array(beams);
  for (let i = 0; i < beams; i++) {
    const a = pose.theta + angleMin + i * inc;
    const dx = Math.cos(a), dy = Math.sin(a);
    let best = Infinity;
    for (const w of walls) best = Math.min(best, raySegmentDistance(pose.x, pose.y, dx, dy, w.x1, w.y1, w.x2, w.y2));
    ranges[i] = best <= 12 ? best + (rng && noiseSigma > 0 ? rng.gaussian(0, noiseSigma) : 0) : NaN;
  }
  return { stamp: 0, angleMin, angleIncrement: inc, rangeMin: 0.05, rangeMax: 12, ranges };
}
