/**
 * Odometry noise of the simulated robot (OdometryNoise in src/core/params.ts).
 *
 * The robot has no encoders: its odometry integrates the steps it commanded (thesis 3.2).
 * `OdometryIntegrator` turns each physics step's wheel arc lengths into the pose the robot
 * believes, in the `odom` frame (the start pose is the origin, thesis 4.2):
 * - `none`: exact integration of the wheel motion.
 * - `seed`: exact integration too; the thesis 5.1 error lives in the *true* pose instead,
 *   see `seedPerturb` (the robot believes the ideal pose, the world sees a perturbed one).
 * - `motion`: per-increment noise proportional to distance and rotation, plus systematic
 *   errors and rare slips:
 *   - systematic: the believed wheel radius is off by `radiusBias` (both wheels, a scale
 *     error) and the believed wheel base by `baseBias` (a rotation error);
 *   - random: a random walk whose variance grows linearly with travel, so the figures do
 *     not depend on the physics rate. Over 1 m straight the translation error has standard
 *     deviation alpha3 [m] and the heading alpha2 [rad]; over 1 rad of turning the heading
 *     error has alpha1 [rad] and the translation alpha4 [m] (Thrun's α1–α4, quoted per 1 m
 *     and 1 rad increments);
 *   - slips: at `slipRate` events per metre a wheel slips, adding a heading error of
 *     σ = DEFAULT_SLIP_HEADING and a translation error of σ = DEFAULT_SLIP_DISTANCE.
 */
import type { OdometryNoise, RobotParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import type { Rng } from '../core/rng.js';
import { wrapAngle } from '../core/angle.js';
import { integrateArc } from '../core/drive.js';

/** Heading error of one slip [rad, σ]: about 3°, what a wheel skidding on a rug does. */
export const DEFAULT_SLIP_HEADING = 0.05;
/** Translation error of one slip [m, σ]: a couple of centimetres lost or gained. */
export const DEFAULT_SLIP_DISTANCE = 0.02;

export class OdometryIntegrator {
  /** Believed pose in the odom frame. */
  readonly pose: Pose2 = { x: 0, y: 0, theta: 0 };
  /** Slip events so far (motion model only). */
  slips = 0;
  private readonly scale: number;
  private readonly base: number;

  constructor(
    readonly robot: RobotParams,
    readonly noise: OdometryNoise,
    private readonly rng: Rng,
  ) {
    const motion = noise.model === 'motion';
    this.scale = motion ? 1 + noise.radiusBias : 1;
    this.base = robot.wheelBase * (motion ? 1 + noise.baseBias : 1);
  }

  /** Integrates one increment of wheel arc lengths dl, dr [m] (what the steps commanded). */
  add(dl: number, dr: number): void {
    let ds = ((dl + dr) / 2) * this.scale;
    let dth = ((dr - dl) * this.scale) / this.base;
    if (this.noise.model === 'motion' && (ds !== 0 || dth !== 0)) {
      const n = this.noise;
      const ads = Math.abs(ds);
      const adth = Math.abs(dth);
      const sigTh = Math.sqrt(n.alpha1 * n.alpha1 * adth + n.alpha2 * n.alpha2 * ads);
      const sigS = Math.sqrt(n.alpha3 * n.alpha3 * ads + n.alpha4 * n.alpha4 * adth);
      let eTh = this.rng.gaussian(0, sigTh);
      let eS = this.rng.gaussian(0, sigS);
      if (this.rng.chance(n.slipRate * ads)) {
        this.slips++;
        eTh += this.rng.gaussian(0, DEFAULT_SLIP_HEADING);
        eS += this.rng.gaussian(0, DEFAULT_SLIP_DISTANCE);
      }
      ds += eS;
      dth += eTh;
    }
    integrateArc(this.pose, ds, dth);
  }
}

/** Multipliers (1 + u·f) of the thesis 5.1 pose noise, one per component, u uniform in [−1, 1]. */
export interface SeedMultipliers {
  x: number;
  y: number;
  theta: number;
}

export function drawSeedMultipliers(f: number, rng: Rng): SeedMultipliers {
  return { x: 1 + rng.uniform(-1, 1) * f, y: 1 + rng.uniform(-1, 1) * f, theta: 1 + rng.uniform(-1, 1) * f };
}

/**
 * Thesis 5.1: X_real = X_ideal·(1 + u·f), same for Y and θ, in the frame whose origin is
 * the start pose (the thesis's global frame). Note the error grows with the distance from
 * the start, not with the distance travelled: kept for comparison, not as a good model.
 */
export function seedPerturb(ideal: Pose2, m: SeedMultipliers): Pose2 {
  return { x: ideal.x * m.x, y: ideal.y * m.y, theta: wrapAngle(ideal.theta * m.theta) };
}
