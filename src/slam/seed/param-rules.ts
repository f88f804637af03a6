/**
 * The values each SeedSlam parameter may take (src/slam/params-check.ts checks `--params`
 * against them), nested blocks by dotted path. A 0 m grid cell or split threshold would loop,
 * a 1 µm one allocate without bound: the ranges keep one scan's work and the map export
 * bounded; tests/slam/param-rules.test.ts checks every parameter has one and its default fits.
 */
import type { ParamRules } from '../params-check.js';

const PI = Math.PI;
const ANGLE = { min: 0, max: PI };
const count = (min: number, max: number) => ({ min, max, integer: true });

export const SEED_SLAM_PARAM_RULES: ParamRules = {
  // Deskewing (src/core/scan-motion.ts): believable motion of the robot; 0 would believe no motion at all.
  'deskewLimits.maxSpeed': { min: 0, max: 10 },
  'deskewLimits.maxLateral': { min: 0, max: 10 },
  'deskewLimits.maxTurnRate': { min: 0, max: 50 },
  'deskewLimits.maxAccel': { min: 0, max: 100 },
  'deskewLimits.maxTurnAccel': { min: 0, max: 500 },
  'deskewLimits.speedTolerance': { min: 0, max: 10 },
  'deskewLimits.turnTolerance': { min: 0, max: 50 },
  'deskewLimits.maxGapS': { min: 0, max: 60 },
  deskewIterateM: { min: 0, max: 1 },
  'features.clustering.incidenceRad': { min: 0, max: PI / 2 },
  'features.clustering.gapNoiseM': { min: 0, max: 1 },
  'features.clustering.minGapM': { min: 0, max: 5 },
  'features.clustering.maxGapM': { min: 0, max: 10 },
  'features.clustering.minPoints': count(1, 1000),
  'features.clustering.maxMissingBeams': count(0, 1000),
  'features.splitThresholdM': { min: 0.001, max: 1 },
  'features.minSegmentLengthM': { min: 0, max: 10 },
  'features.minSegmentPoints': count(2, 1000),
  'features.mergeAngleRad': { min: 0, max: PI / 2 },
  'features.mergeDistanceM': { min: 0, max: 1 },
  'features.mergeGapM': { min: 0, max: 10 },
  'features.maxRangeM': { min: 0.1, max: 100 },
  'features.maxRmsM': { min: 0, max: 1 },
  'map.matchAngleRad': { min: 0, max: PI / 2 },
  'map.matchDistanceM': { min: 0, max: 5 },
  'map.overlapMarginM': { min: 0, max: 5 },
  'map.maxMomentPoints': count(1, 1_000_000),
  correspondence: { oneOf: ['raycast', 'nearest'] },
  residual: { oneOf: ['point', 'line'] },
  gateStartM: { min: 0, max: 10 },
  gateEndM: { min: 0, max: 10 },
  gateAngleRad: ANGLE,
  reassociations: count(0, 100),
  newtonIterations: count(0, 100),
  robustScaleM: { min: 1e-4, max: 10 },
  measurementSigmaM: { min: 1e-4, max: 10 },
  minMatchedPoints: count(0, 100_000),
  maxCorrectionM: { min: 0, max: 100 },
  maxCorrectionRad: ANGLE,
  priorBaseM: { min: 1e-6, max: 10 },
  priorPerM: { min: 0, max: 10 },
  priorAcrossPerM: { min: 0, max: 10 },
  priorBaseRad: { min: 1e-6, max: PI },
  priorPerRad: { min: 0, max: 10 },
  priorRadPerM: { min: 0, max: 10 },
  calibrationForgetting: { min: 0, max: 1 },
  calibrationMaxError: { min: 0, max: 0.5 },
  indexCellM: { min: 0.1, max: 100 },
  gridResolutionM: { min: 0.02, max: 1 },
  keyframeDistanceM: { min: 0, max: 100 },
  keyframeAngleRad: { min: 0, max: 2 * PI },
  // The prediction guard's idea of impossible odometry: as GridSlam's.
  jumpSpeed: { min: 0.01, max: 1000 },
  jumpAngularSpeed: { min: 0.01, max: 1000 },
  jumpDistance: { min: 0.01, max: 10_000 },
};
