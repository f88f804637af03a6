import { DEFAULT_FEATURES, type FeatureParams } from '../features/extract.js';
import type { ResidualKind } from './objective.js';
import { DEFAULT_LINE_MAP, type LineMapParams } from './line-map.js';
import { DEFAULT_MOTION_LIMITS, type MotionLimits } from '../../core/scan-motion.js';
import { checkedParams } from '../params-check.js';
import { SEED_SLAM_PARAM_RULES } from './param-rules.js';

/** Every tunable of the seed SLAM, in one place (STYLE.md). Units in the names or comments. */
export interface SeedSlamParams {
  features: FeatureParams;
  map: LineMapParams;
  /**
   * How each measured point finds the map point it should match (thesis 6.4):
   * 'raycast' casts the beam into the line map from the current estimate (the thesis's "points
   * the robot should see"); 'nearest' takes the nearest map segment of compatible direction.
   */
  correspondence: 'raycast' | 'nearest';
  /** 'point' (thesis: squared distance to the map point) or 'line' (to the map segment's line). */
  residual: ResidualKind;
  /** Association gate at the first re-association [m], shrinking linearly to gateEndM. */
  gateStartM: number;
  gateEndM: number;
  /** A scan segment and a map segment match only if their directions differ by less [rad]. */
  gateAngleRad: number;
  /** Correspondences are recomputed this many times from the improving estimate. */
  reassociations: number;
  /** Newton–Raphson iterations per association. */
  newtonIterations: number;
  /** Cauchy robust-weight scale [m]: residuals much larger than this count less. */
  robustScaleM: number;
  /** Range noise σ [m]: weighs the scan against the odometry prior. */
  measurementSigmaM: number;
  /** Guard: with fewer matched points the correction is skipped (odometry kept). */
  minMatchedPoints: number;
  /** Guard: a correction moving the pose farther than this from odometry is rejected [m]. */
  maxCorrectionM: number;
  /** Guard: ... or turning it more than this [rad]. */
  maxCorrectionRad: number;
  /**
   * Odometry prior σ = base + perM·distance (+ perRad·turn for θ). Keeps the estimate where the
   * scan says nothing (a corridor's axis). Set priorEnabled false for the thesis's pure
   * least squares.
   */
  priorEnabled: boolean;
  priorBaseM: number;
  priorPerM: number;
  /** Sideways σ per metre driven [m/m] (besides the heading error's share). */
  priorAcrossPerM: number;
  priorBaseRad: number;
  priorPerRad: number;
  priorRadPerM: number;
  /**
   * Learn the odometry's distance and turn scale (a wrong wheel radius or base) from the
   * corrected motions and apply it to the prediction.
   */
  calibrateOdometry: boolean;
  /** Per-scan forgetting factor of the calibration (≈ 1/(1 − f) scans of memory). */
  calibrationForgetting: number;
  /** The scale factors stay within [1 − calibrationMaxError, 1 + calibrationMaxError]. */
  calibrationMaxError: number;
  /** Bucket size of the segment index [m]. */
  indexCellM: number;
  /**
   * Guard on the prediction (odometry-guard.ts): when odometry is frozen or its step implausible
   * (a stalled link catching up, a pick-up), also correct from the motion since odometry last
   * agreed and from constant velocity, and keep the best fit. false = the thesis's literal
   * "predict by odometry".
   */
  predictionGuard: boolean;
  /** The guard's idea of impossible odometry: faster than this [m/s], [rad/s]; longer before any history [m]. */
  jumpSpeed: number;
  jumpAngularSpeed: number;
  jumpDistance: number;
  /** Occupancy grid export. */
  gridResolutionM: number;
  /** Mark free space along the beams of keyframe scans (else only walls and unknown). */
  gridFreeSpace: boolean;
  /** A scan becomes a grid keyframe after this much motion [m] or turn [rad]. */
  keyframeDistanceM: number;
  keyframeAngleRad: number;
  /**
   * Deskew swept scans (src/core/deskew.ts): features are taken with every beam moved to the
   * pose at the scan's stamp, by the odometry's motion over the revolution when it is
   * believable (deskewLimits, src/core/scan-motion.ts), then once more by the corrected motion
   * when that moves a beam by more than deskewIterateM. Instantaneous scans are untouched.
   */
  deskew: boolean;
  deskewLimits: MotionLimits;
  deskewIterateM: number;
}

export const DEFAULT_SEED_SLAM: Readonly<SeedSlamParams> = Object.freeze({
  features: DEFAULT_FEATURES,
  map: DEFAULT_LINE_MAP,
  correspondence: 'nearest',
  residual: 'line',
  gateStartM: 0.5, // > the drift of one step of a bad odometry at 5–10 m range
  gateEndM: 0.12, // a few σ of the range noise once aligned
  gateAngleRad: (20 * Math.PI) / 180,
  reassociations: 5,
  newtonIterations: 4,
  robustScaleM: 0.1,
  // Scan points are not independent (one wall's points share its fit error, the map's error,
  // the reference's own jitter): 20 cm per point makes a 200-point scan weigh like a ~1.5 cm fix.
  measurementSigmaM: 0.2,
  minMatchedPoints: 25,
  maxCorrectionM: 1.0,
  maxCorrectionRad: 0.4,
  // Odometry prior: a few percent of the motion, like the drift of a cheap differential drive
  // (and `rumbo log corrupt`'s defaults). Tight for small motions, so consecutive poses follow
  // odometry's smooth increments while the map pulls the drift out over a few scans.
  priorEnabled: true,
  priorBaseM: 0.002,
  priorPerM: 0.05,
  priorAcrossPerM: 0.01,
  priorBaseRad: 0.002,
  priorPerRad: 0.05,
  priorRadPerM: 0.05,
  calibrateOdometry: true,
  calibrationForgetting: 0.995, // remembers the last ~200 scans
  calibrationMaxError: 0.2, // a 20 % wheel error is a broken robot, not a calibration
  indexCellM: 1.0,
  predictionGuard: true,
  // The same bounds as GridSlam's: no wheel of these robots (0.3 m/s) or datasets (~1 m/s) goes faster.
  jumpSpeed: 3,
  jumpAngularSpeed: 8,
  jumpDistance: 2,
  gridResolutionM: 0.05,
  gridFreeSpace: true,
  keyframeDistanceM: 0.25,
  keyframeAngleRad: 0.15,
  deskew: true,
  deskewLimits: DEFAULT_MOTION_LIMITS,
  // Under the range noise (1 cm): a smaller change of motion would not change the match.
  deskewIterateM: 0.005,
});

/**
 * Merges user options (possibly partial, from JSON) over the defaults, nested objects included;
 * an unknown key or a value outside SEED_SLAM_PARAM_RULES throws SlamParamError.
 */
export function resolveSeedParams(options: Record<string, unknown> = {}): SeedSlamParams {
  return checkedParams('seed SLAM', DEFAULT_SEED_SLAM, SEED_SLAM_PARAM_RULES, options);
}
