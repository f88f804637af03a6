/**
 * The simulated LDS (the Roborock/XV-11-style 360° laser of thesis 3.1 and 5.1): N beams
 * evenly spaced over a revolution from the robot centre, first wall hit per beam, ranges
 * outside [rangeMin, rangeMax] reported as NaN like a missing return.
 *
 * Noise models (LidarNoise in src/core/params.ts):
 * - `none`: ideal ranges.
 * - `seed`: thesis 5.1, ρ = ρ_ideal·(1 + u·f) with u uniform in [−1, 1].
 * - `realistic`: ρ = ρ_ideal + N(0, σ) with σ = sigmaRel·ρ_ideal + sigmaMin; each beam drops
 *   out (NaN) with probability `dropout` and returns max-range garbage with probability
 *   `maxRangeProb` (beyond rangeMax, so NaN after the range check, as the real LDS flags it).
 * The noisy models report whole millimetres, like the real sensor.
 *
 * The real sensor spins while the robot moves: with `motionDistortion` the simulator casts
 * each beam from the pose at that beam's own time (see Simulator), and the scan, stamped at
 * the end of the revolution (its last beam), carries the resulting skew exactly like a real
 * one, and says so: timeIncrement = 1/(rateHz·beams), counter-clockwise from beam 0. Without
 * it every beam is cast at the stamp and timeIncrement is 0. scanTime is 1/rateHz either way.
 */
import type { LidarNoise, LidarParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import type { Rng } from '../core/rng.js';
import type { Scan } from '../core/types.js';
import type { World } from './world.js';

/** How far beyond rangeMax a spurious max-range return lands [m] (any value > rangeMax works). */
const SPURIOUS_EXCESS = 0.5;
/**
 * Range resolution of the noisy models [m]: the XV-11/Roborock LDS reports whole
 * millimetres (thesis 3.1). The `none` model stays exact (ideal geometry).
 */
export const DEFAULT_RANGE_RESOLUTION = 0.001;

export class Lds {
  /** Ideal ranges of the last revolution (Infinity = nothing within rangeMax) [m]. */
  readonly ideal: Float32Array;

  constructor(
    readonly world: World,
    readonly params: LidarParams,
    readonly noise: LidarNoise,
    private readonly rng: Rng,
  ) {
    this.ideal = new Float32Array(params.beams);
  }

  /** Beam i's direction in the robot frame [rad]: mountYaw + i·2π/beams. */
  beamAngle(i: number): number {
    return this.params.mountYaw + (i * 2 * Math.PI) / this.params.beams;
  }

  /** A full revolution seen from `pose` (world frame), stamped `stamp` [s]. */
  measure(pose: Pose2, stamp: number, out?: Float32Array): Scan {
    this.world.castScan(pose, this.params, this.ideal);
    return this.finish(stamp, 0, out);
  }

  /**
   * A revolution where beam i is cast from poseAtBeam(i) (world frame): the pose of the
   * robot when the spinning head pointed that beam. Ranges are relative to that pose, as
   * the real sensor measures them; the scan is stamped `stamp` (end of the revolution).
   */
  measureSwept(poseAtBeam: (i: number, out: Pose2) => void, stamp: number, out?: Float32Array): Scan {
    const p: Pose2 = { x: 0, y: 0, theta: 0 };
    const n = this.params.beams;
    for (let i = 0; i < n; i++) {
      poseAtBeam(i, p);
      const a = p.theta + this.beamAngle(i);
      this.ideal[i] = this.world.castRayDir(p.x, p.y, Math.cos(a), Math.sin(a), this.params.rangeMax);
    }
    return this.finish(stamp, 1 / (this.params.rateHz * n), out);
  }

  private finish(stamp: number, timeIncrement: number, out?: Float32Array): Scan {
    const ranges = out ?? new Float32Array(this.params.beams);
    applyLidarNoise(this.ideal, this.params, this.noise, this.rng, ranges);
    return {
      stamp,
      angleMin: this.params.mountYaw,
      angleIncrement: (2 * Math.PI) / this.params.beams,
      rangeMin: this.params.rangeMin,
      rangeMax: this.params.rangeMax,
      ranges,
      timeIncrement,
      scanTime: 1 / this.params.rateHz,
    };
  }
}

/**
 * Turns ideal ranges into measured ones (may be the same array): noise per `noise.model`,
 * then the range check (outside [rangeMin, rangeMax] or no hit → NaN). Allocation-free.
 */
export function applyLidarNoise(ideal: Float32Array, params: LidarParams, noise: LidarNoise, rng: Rng, out: Float32Array): Float32Array {
  const { rangeMin, rangeMax } = params;
  const n = ideal.length;
  for (let i = 0; i < n; i++) {
    let r = ideal[i]!;
    switch (noise.model) {
      case 'none':
        break;
      case 'seed':
        // Thesis 5.1: ρ = ρ_ideal · (1 + {−1, 1} · factor), the factor drawn uniformly.
        r = r * (1 + rng.uniform(-1, 1) * noise.f);
        break;
      case 'realistic': {
        // One uniform picks the beam's fate: dropout, spurious max-range return, or a range.
        const u = rng.next();
        if (u < noise.dropout) r = NaN;
        else if (u < noise.dropout + noise.maxRangeProb) r = rangeMax + SPURIOUS_EXCESS;
        else if (r < Infinity) r = r + rng.gaussian() * (noise.sigmaRel * r + noise.sigmaMin);
        break;
      }
    }
    if (noise.model !== 'none') r = Math.round(r / DEFAULT_RANGE_RESOLUTION) * DEFAULT_RANGE_RESOLUTION;
    out[i] = r >= rangeMin && r <= rangeMax ? r : NaN;
  }
  return out;
}
