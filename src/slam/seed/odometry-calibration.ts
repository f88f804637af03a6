import type { Pose2 } from '../../core/pose.js';
import type { SeedSlamParams } from './params.js';

/**
 * Online odometry calibration (not in the thesis): the least-squares scale k that maps the
 * odometry increments onto the corrected ones, for distance and for turn separately, with
 * exponential forgetting. A wheel radius 2 % off makes every odometry step 2 % too long;
 * the map pulls the accumulated error back only after the fact, so each step between two
 * corrections carries the bias. Scaling the prediction removes it at the source.
 *   k_trans = Σ (d_odo · d_corr) / Σ |d_odo|²,   k_rot = Σ Δθ_odo Δθ_corr / Σ Δθ_odo²
 * Both start at 1 with the weight of 1 m of driving and 1 rad of turning.
 */
export class OdometryCalibration {
  private nT = 1;
  private dT = 1;
  private nR = 1;
  private dR = 1;

  constructor(private readonly p: Pick<SeedSlamParams, 'calibrateOdometry' | 'calibrationForgetting' | 'calibrationMaxError'>) {}

  private clamp(k: number): number {
    const e = this.p.calibrationMaxError;
    return Math.min(1 + e, Math.max(1 - e, k));
  }

  get trans(): number {
    return this.p.calibrateOdometry ? this.clamp(this.nT / this.dT) : 1;
  }

  get rot(): number {
    return this.p.calibrateOdometry ? this.clamp(this.nR / this.dR) : 1;
  }

  /** The odometry increment (in the earlier pose's frame) with the learnt scales applied. */
  apply(d: Pose2): Pose2 {
    const kt = this.trans, kr = this.rot;
    return { x: d.x * kt, y: d.y * kt, theta: d.theta * kr };
  }

  /** Learns from one raw odometry increment and the corrected increment of the same scan. */
  learn(raw: Pose2, corrected: Pose2): void {
    if (!this.p.calibrateOdometry) return;
    const f = this.p.calibrationForgetting;
    this.nT = f * this.nT + raw.x * corrected.x + raw.y * corrected.y;
    this.dT = f * this.dT + raw.x * raw.x + raw.y * raw.y;
    this.nR = f * this.nR + raw.theta * corrected.theta;
    this.dR = f * this.dR + raw.theta * raw.theta;
  }
}
