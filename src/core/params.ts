/**
 * Physical models shared by the simulator, the real robot and the scene files.
 * Defaults are the thesis's robot where it says (SEED.md ch. 3), else ours (DESIGN.md).
 */

export interface RobotParams {
  /** Wheel radius [m]. */
  wheelRadius: number;
  /** Distance between the wheel contact points [m]. */
  wheelBase: number;
  /** The robot is a circle of this radius for collisions and planning [m]. */
  bodyRadius: number;
  /** Top wheel surface speed [m/s]. */
  maxWheelSpeed: number;
  /** Wheel surface acceleration limit [m/s²]. */
  maxWheelAccel: number;
  /** Full steps per motor revolution (1.8° steppers). */
  stepsPerRev: number;
  /** DRV8825 microstep setting. */
  microsteps: number;
}

export const DEFAULT_ROBOT: Readonly<RobotParams> = Object.freeze({
  wheelRadius: 0.035,
  wheelBase: 0.2,
  bodyRadius: 0.15,
  maxWheelSpeed: 0.3,
  // Steppers lose steps if accelerated too hard; 0.5 m/s² reaches top speed in 0.6 s.
  maxWheelAccel: 0.5,
  stepsPerRev: 200,
  microsteps: 16,
});

export interface LidarParams {
  /** Beams per revolution (360 for the LDS, 1° apart). */
  beams: number;
  /** Revolutions per second [Hz] (5 Hz = 300 rpm). */
  rateHz: number;
  rangeMin: number;
  rangeMax: number;
  /** Yaw of the sensor's zero beam in the robot frame [rad]. */
  mountYaw: number;
}

export const DEFAULT_LIDAR: Readonly<LidarParams> = Object.freeze({
  beams: 360,
  rateHz: 5,
  rangeMin: 0.15,
  rangeMax: 6,
  mountYaw: 0,
});

/** One LDS revolution at the default rate [s] (0.2 s): the loop's period where nothing measures it. */
export const DEFAULT_SCAN_PERIOD = 1 / DEFAULT_LIDAR.rateHz;

/** Range noise of the simulated LDS. */
export interface LidarNoise {
  /**
   * none: ideal; seed: thesis 5.1, ρ(1 + u·f) with u uniform in [−1, 1];
   * realistic: gaussian σ = sigmaRel·ρ + sigmaMin, dropouts, spurious max-range returns.
   */
  model: 'none' | 'seed' | 'realistic';
  /** Thesis 5.1 noise factor f. */
  f: number;
  sigmaRel: number;
  /** Range-independent part of the gaussian σ [m]. */
  sigmaMin: number;
  /** Probability that a beam returns nothing (NaN). */
  dropout: number;
  /** Probability that a beam reports rangeMax-like garbage (NaN after the range check). */
  maxRangeProb: number;
}

export const DEFAULT_LIDAR_NOISE: Readonly<LidarNoise> = Object.freeze({
  model: 'realistic',
  f: 0.01,
  // Roborock LDS: about 1 % of range, 2 mm at best (datasheet-level figures).
  sigmaRel: 0.01,
  sigmaMin: 0.002,
  dropout: 0.02,
  maxRangeProb: 0.005,
});

/** Odometry noise of the simulated wheels. */
export interface OdometryNoise {
  /**
   * none: perfect; seed: thesis 5.1, pose components multiplied by (1 + u·f);
   * motion: per-increment noise proportional to distance and rotation (alphas, as in
   * Thrun's odometry model), a systematic wheel radius / wheel base error, rare slips.
   */
  model: 'none' | 'seed' | 'motion';
  f: number;
  /** Rotation noise per rotation [rad/rad]. */
  alpha1: number;
  /** Rotation noise per distance [rad/m]. */
  alpha2: number;
  /** Translation noise per distance [m/m]. */
  alpha3: number;
  /** Translation noise per rotation [m/rad]. */
  alpha4: number;
  /** Relative error of the believed wheel radius (systematic). */
  radiusBias: number;
  /** Relative error of the believed wheel base (systematic). */
  baseBias: number;
  /** Slip events per metre travelled. */
  slipRate: number;
}

export const DEFAULT_ODOMETRY_NOISE: Readonly<OdometryNoise> = Object.freeze({
  model: 'motion',
  f: 0.01,
  alpha1: 0.02,
  alpha2: 0.01,
  alpha3: 0.01,
  alpha4: 0.005,
  radiusBias: 0.005,
  baseBias: 0.01,
  slipRate: 0.01,
});

export interface NoiseParams {
  lidar: LidarNoise;
  odometry: OdometryNoise;
}

export const DEFAULT_NOISE: Readonly<NoiseParams> = Object.freeze({
  lidar: DEFAULT_LIDAR_NOISE,
  odometry: DEFAULT_ODOMETRY_NOISE,
});
