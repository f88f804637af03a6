/**
 * The values each GridSlam parameter may take (src/slam/params-check.ts checks `--params`
 * against them). Ranges are what a 2D laser SLAM can sensibly be tuned to — a grid cell from
 * 2 cm to 1 m, windows up to a few metres — and keep one scan's work and a submap's memory
 * bounded; tests/slam/param-rules.test.ts checks every parameter has one and its default fits.
 */
import type { ParamRules } from '../params-check.js';

const PI = Math.PI;
/** A share or a score in [0, 1]. */
const SHARE = { min: 0, max: 1 };
/** A weight of the matcher's cost (unitless; defaults 0.05–100). */
const WEIGHT = { min: 0, max: 1e6 };
const ANGLE = { min: 0, max: PI };
const count = (min: number, max: number) => ({ min, max, integer: true });

export const GRID_SLAM_PARAM_RULES: ParamRules = {
  resolution: { min: 0.02, max: 1 },
  maxRange: { min: 0.5, max: 80 },
  clearDistance: { min: 0, max: 80 },
  hitLogOdds: { min: 0.01, max: 10 },
  missLogOdds: { min: -10, max: -0.01 },
  minLogOdds: { min: -20, max: -0.01 },
  maxLogOdds: { min: 0.01, max: 20 },
  odometry: { oneOf: ['auto', 'use', 'ignore'] },
  odomTravel: { oneOf: ['turned', 'fixed'] },
  matchPoints: count(10, 5000),
  searchLinear: { min: 0, max: 5 },
  searchAngular: ANGLE,
  searchLinearNoOdom: { min: 0, max: 5 },
  searchAngularNoOdom: ANGLE,
  // The learnt-error window's caps: at most the search's own range (one scan's work).
  searchLinearMax: { min: 0, max: 5 },
  searchAngularMax: ANGLE,
  odomErrorDecay: SHARE,
  gaussNewtonIterations: count(0, 100),
  priorTranslationWeight: WEIGHT,
  priorRotationWeight: WEIGHT,
  odomPriorGain: { min: 0, max: 1000 },
  // As far as a scene's LDS noise goes (io/scene/checker.ts: 100 %, 1 m): sensorNoiseOptions passes it on.
  rangeNoiseShare: { min: 0, max: 1 },
  rangeNoiseMin: { min: 0, max: 1 },
  odomCalibrationDecay: SHARE,
  odomCalibrationMax: { min: 0, max: 0.5 },
  odomPriorSigmaBase: { min: 1e-6, max: 10 },
  odomPriorSigmaPerMetre: { min: 0, max: 10 },
  odomPriorMaxWeight: { min: 0, max: 1e9 },
  priorTranslationWeightNoOdom: WEIGHT,
  priorRotationWeightNoOdom: WEIGHT,
  correlativeTieBreak: { min: 0, max: 10 },
  quickMatchScore: SHARE,
  quickMaxCorrection: { min: 0, max: 10 },
  quickMaxCorrectionAngle: ANGLE,
  minMatchScore: SHARE,
  minOverlap: SHARE,
  lostAfter: count(1, 1_000_000),
  nodeDistance: { min: 0, max: 100 },
  nodeAngle: { min: 0, max: 2 * PI },
  nodeTime: { min: 0, max: 1e6 },
  submapScans: count(2, 10_000),
  submapPathLength: { min: 0.5, max: 100 },
  jumpSpeed: { min: 0.01, max: 1000 },
  jumpAngularSpeed: { min: 0.01, max: 1000 },
  jumpDistance: { min: 0.01, max: 10_000 },
  closureEveryMetres: { min: 0.01, max: 10_000 },
  closureEveryNodes: count(1, 1_000_000),
  closureCooldown: { min: 0, max: 10_000 },
  closureSubmapsPerSearch: count(0, 1000),
  finalJoinSearches: count(0, 100_000),
  closureMaxDistance: { min: 0, max: 1000 },
  closureWindowBase: { min: 0, max: 20 },
  closureWindowPerMetre: { min: 0, max: 10 },
  closureWindowMax: { min: 0, max: 20 },
  closureAngularWindow: ANGLE,
  closureAngularBase: ANGLE,
  closureAngularPerMetre: { min: 0, max: 1 },
  closureMinScore: SHARE,
  closureMinHitShare: SHARE,
  closureMinOverlap: SHARE,
  closureAmbiguityRatio: SHARE,
  closureExclusion: { min: 0, max: 100 },
  rivalAcrossParts: { oneOf: ['score', 'match'] },
  closureMinConstraint: { min: 0, max: 1e6 },
  closureMaxResidual: { min: 0, max: 100 },
  closureMaxResidualAngle: ANGLE,
  optimizeEveryNodes: count(1, 1_000_000),
  optimizeEveryMetres: { min: 0.01, max: 1e6 },
  odomSigmaXY: { min: 1e-6, max: 10 },
  odomSigmaTheta: { min: 1e-6, max: PI },
  loopSigmaXY: { min: 1e-6, max: 10 },
  loopSigmaTheta: { min: 1e-6, max: PI },
  huberDelta: { min: 0.01, max: 1000 },
};
