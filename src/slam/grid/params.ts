/**
 * Tunables of GridSlam, one constant with a reason for every number (STYLE.md).
 * Distances in metres, angles in radians, times in seconds.
 */

import { checkedParams } from '../params-check.js';
import { GRID_SLAM_PARAM_RULES } from './param-rules.js';

export type OdometryMode = 'auto' | 'use' | 'ignore';

export interface GridSlamParams {
  /** Cell edge of every grid [m]. */
  resolution: number;
  /** Beams longer than this are not inserted as hits, only clear free space [m]. */
  maxRange: number;
  /** How far a beam without return (NaN / ≥ rangeMax / > maxRange) clears free space [m]; 0 = not at all. */
  clearDistance: number;
  /** Log-odds added to a cell a beam ends in. */
  hitLogOdds: number;
  /** Log-odds added to a cell a beam passes through. */
  missLogOdds: number;
  /** Log-odds clamp, so a cell can still change its mind after many agreeing scans. */
  minLogOdds: number;
  maxLogOdds: number;
  /**
   * The laser's range noise σ = rangeNoiseShare · range + rangeNoiseMin [m]: a beam's free-space
   * update fades out over the last few σ before its return (insert-scan.ts), 0 and 0 = none.
   */
  rangeNoiseShare: number;
  rangeNoiseMin: number;

  /** 'use' odometry, 'ignore' it (LDS without wheels), or 'auto': ignore while it is absent / identity. */
  odometry: OdometryMode;
  /**
   * Where the odometry prior holds the travel: 'turned' with the heading the scan finds, about
   * the step's start by half the heading's change (gauss-newton-matcher.ts; the motion since the
   * anchor within 3σ of its rotation error), or 'fixed' where the odometry put it (until the
   * eighteenth round).
   */
  odomTravel: 'turned' | 'fixed';
  /** Points kept for scan matching (voxel filter grows until at most this many remain). */
  matchPoints: number;
  /** Half-width of the per-scan correlative search window with odometry [m] and [rad]. */
  searchLinear: number;
  searchAngular: number;
  /** The window grows with the learnt odometry error (3 σ) up to these [m], [rad]. */
  searchLinearMax: number;
  searchAngularMax: number;
  /** The same without odometry (constant-velocity prediction only). */
  searchLinearNoOdom: number;
  searchAngularNoOdom: number;
  /** Gauss-Newton iterations per level (coarse, fine). */
  gaussNewtonIterations: number;
  /**
   * Prior weights pulling Gauss-Newton toward the predicted pose, in units of the mean squared
   * map residual per m² / rad² (the map term's own curvature is ~10–100 where walls pin it).
   */
  priorTranslationWeight: number;
  priorRotationWeight: number;
  /**
   * Odometry prior from the step's expected odometry error σ = base + perMetre · (metres + radians):
   * weight = gain / σ², capped; priorTranslationWeight / priorRotationWeight are the floor.
   * gain converts true information [1/m²] to the matcher's cost units: with 1/150 a 1 m / 0.5 rad
   * step (σ ≈ 8 cm) weighs 1, a 0.7 m key-framed step (σ ≈ 4 cm) ~4, and a standstill up to the cap.
   */
  odomPriorGain: number;
  /**
   * Online odometry calibration: predictions scale the odometry's distance and turn by the
   * least-squares ratio of matched to odometry increments (confident matches only), kept with
   * this exponential decay per matched scan and clamped to 1 ± odomCalibrationMax (0 = off).
   */
  odomCalibrationDecay: number;
  odomCalibrationMax: number;
  odomPriorSigmaBase: number;
  /** Initial odometry error per unit of motion (metres + radians); then learnt online, see odomErrorDecay. */
  odomPriorSigmaPerMetre: number;
  /**
   * Memory of the online odometry-error estimate, per confidently matched step (1 = never learn):
   * the prior's weight and the search window follow how wrong the odometry has been lately.
   */
  odomErrorDecay: number;
  odomPriorMaxWeight: number;
  /** The same without odometry (constant velocity is a weaker guess). */
  priorTranslationWeightNoOdom: number;
  priorRotationWeightNoOdom: number;
  /** Correlative score handicap per window-width of offset from the prediction (breaks ties toward it). */
  correlativeTieBreak: number;
  /**
   * Fast path: Gauss-Newton from the prediction is accepted without a correlative search when it
   * scores at least quickMatchScore and corrected the prediction by less than these [m], [rad].
   */
  quickMatchScore: number;
  quickMaxCorrection: number;
  quickMaxCorrectionAngle: number;
  /** Below this share of seen points on walls (GaussNewtonResult.knownScore) a scan is rejected (not inserted). */
  minMatchScore: number;
  /** Below this fraction of points on observed cells the match is not judged (new space): the scan is kept. */
  minOverlap: number;
  /** After this many rejected scans in a row the engine considers itself lost and re-localises. */
  lostAfter: number;

  /** A node (pose-graph vertex, submap insertion) is made after this much motion [m], [rad] or time [s]. */
  nodeDistance: number;
  nodeAngle: number;
  nodeTime: number;
  /** Insertions per submap (two submaps overlap: a new one starts halfway). */
  submapScans: number;
  /** A submap is also finished after this much travel [m], so sparse logs keep submaps local. */
  submapPathLength: number;

  /** Odometry faster than this is a jump (robot picked up / wheels spun) [m/s], [rad/s]. */
  jumpSpeed: number;
  jumpAngularSpeed: number;
  /** Odometry steps above this are always a jump, whatever the stamps say [m]. */
  jumpDistance: number;

  /** Loop closure search runs after this much travel [m], or after closureEveryNodes new nodes (turning in place). */
  closureEveryMetres: number;
  closureEveryNodes: number;
  /** After a closure into a submap, it is not searched again until the robot has travelled this far [m]. */
  closureCooldown: number;
  /** At most this many submaps are tried per search (nearest first). */
  closureSubmapsPerSearch: number;
  /**
   * When the trajectory is read at the end of a run, at most this many global searches for the
   * parts not joined to the first (closures.ts, finalJoins); 0: none, and no end-of-run find of
   * the scans between two carries either (orphans.ts).
   */
  finalJoinSearches: number;
  /** Submaps whose centre is farther than this from the node are not tried [m]. */
  closureMaxDistance: number;
  /** Loop search half-window: base plus a share of the path since the submap was built [m], capped. */
  closureWindowBase: number;
  closureWindowPerMetre: number;
  closureWindowMax: number;
  closureAngularWindow: number;
  /** Loop search angular half-window: base plus per metre of path, capped by closureAngularWindow [rad], [rad/m]. */
  closureAngularBase: number;
  closureAngularPerMetre: number;
  /** Minimum branch-and-bound score (mean probability, unknown = 0) of a loop closure candidate. */
  closureMinScore: number;
  /** After refinement, the share of the scan's seen points that must touch walls, and the share seen. */
  closureMinHitShare: number;
  closureMinOverlap: number;
  /** A second peak this close to the best one (ratio) farther than closureExclusion makes the match ambiguous. */
  closureAmbiguityRatio: number;
  closureExclusion: number;
  /**
   * Across map parts no closure has joined, what makes a second peak a rival: its branch-and-bound
   * score alone ('score'), or that too and, refined, as many points on walls ('match'; see
   * loop-closure.ts, hasRival). Within a part the score alone decides.
   */
  rivalAcrossParts: 'score' | 'match';
  /** Smallest eigenvalue of the translation information per point; below it the match slides (corridor). */
  closureMinConstraint: number;
  /** Loop edges whose residual after optimisation exceeds these are dropped [m], [rad]. */
  closureMaxResidual: number;
  closureMaxResidualAngle: number;
  /** Optimise when closures are pending and this many nodes were added, or this much travel [m], since the last optimisation. */
  optimizeEveryNodes: number;
  optimizeEveryMetres: number;

  /** Standard deviations of sequential (scan-matching) edges [m], [rad]. */
  odomSigmaXY: number;
  odomSigmaTheta: number;
  /** Standard deviations of loop-closure edges [m], [rad]. */
  loopSigmaXY: number;
  loopSigmaTheta: number;
  /** Huber threshold on the whitened error (in σ) of loop edges, and of the step into a relocalised node. */
  huberDelta: number;
}

export const DEFAULT_GRID_SLAM_PARAMS: Readonly<GridSlamParams> = Object.freeze({
  // 5 cm: the LDS's range noise is ~1 %, so at 3 m a cell is about one σ; finer only costs memory.
  resolution: 0.05,
  // Beyond ~15 m a 1° beam spreads wider than a cell; long beams add more error than structure.
  maxRange: 15,
  // No-return beams clear this far: enough to carve rooms, short enough not to erase glass/black walls.
  clearDistance: 4,
  // Cartographer's hit 0.55 / miss 0.49 are tuned for 40 Hz lidars; scans here are sparse (5 Hz, or
  // key-framed logs), so each one must count more: hit 0.65, miss 0.45.
  hitLogOdds: Math.log(0.65 / 0.35),
  missLogOdds: Math.log(0.45 / 0.55),
  // Clamp at p = 0.12 .. 0.97 (Cartographer's bounds).
  minLogOdds: Math.log(0.12 / 0.88),
  maxLogOdds: Math.log(0.97 / 0.03),
  // Off unless the sensor is known (sensorNoiseOptions: the app and the simulator pass their LDS's
  // 1 %): on the shared SICK logs 1 % + 1 cm was a wash (fr079 a little better, ACES `kidnap`
  // seed 2 and `turn` seed 2 joined lookalikes, 11 and 42 m), and a centimetre alone no better.
  rangeNoiseShare: 0,
  rangeNoiseMin: 0,

  odometry: 'auto',
  // A base that misjudges a turn by e sends its travel e/2 aside: fixed, ACES `turn` erred 3.6 cm a step (2.9 turned).
  odomTravel: 'turned',
  // ~200 points constrain a 2D pose to millimetres; more only costs time.
  matchPoints: 220,
  // Wheel odometry of a small robot drifts by cm and a few degrees per scan at most.
  searchLinear: 0.3,
  searchAngular: (25 * Math.PI) / 180,
  // A base that turns 10 % wrong with noisy rotation (bench faults, turn) errs by ~20° on a 1 m, 30° step.
  searchLinearMax: 1.2,
  searchAngularMax: (75 * Math.PI) / 180,
  // Without wheels: the robot's top speed (0.3 m/s) and a fast spin (~3 rad/s) over one 5 Hz scan.
  searchLinearNoOdom: 0.4,
  searchAngularNoOdom: (40 * Math.PI) / 180,
  gaussNewtonIterations: 8,
  // Odometry drifts ~5 % of a step: a weak pull that decides only where the map cannot.
  priorTranslationWeight: 0.5,
  priorRotationWeight: 2,
  // On the corrupted shared logs the matcher alone errs ~3 cm per 0.7 m ACES step (even fed true
  // odometry), about as much as odometry itself (5 %): weighting the two comparably beats trusting
  // the map. Local error vs gain (bench grid-errors, seed 1), ACES / Intel / fr079 [cm]: 1/600 → 3.1 /
  // 2.5 / 1.0; 1/150 → 2.8 / 2.2 / 0.6; 1/100 → 2.8 / 2.1 / 0.6 but Intel rotation 0.47° (target
  // 0.5°); 1/40 breaks ACES (7 cm): matches can no longer leave a bad prediction. Alone it let the
  // odometry's wheel bias into long corridor steps (ACES ATE 0.12 → 0.19 m): see odomCalibration*.
  odomPriorGain: 1 / 150,
  // A strong prior lets the odometry's wheel-radius / wheel-base bias (`rumbo log corrupt`: 2 % / 3 %)
  // into long corridor steps (ACES ATE 0.12 → 0.19 m); calibrating it out brings ATE back (0.12 m)
  // at ≤ 1 mm of local error. A wheel's bias is steady: memory ~1000 matched scans (0.98 followed
  // matching noise: +1.4 mm ACES local).
  odomCalibrationDecay: 0.999,
  // Off by default. Tyre wear and load change a wheel by a few %, and ±0.1 cuts the shared logs'
  // ATE (ACES 0.19 → 0.12 m), but in closed loop it learnt a wrong turn scale from the short
  // in-place turns of the maze (bench planners, maze, seeds 5 and 16: a wall drawn across the
  // goal cell → unreachable; off: reached). Local and revisit targets are met without it.
  odomCalibrationMax: 0,
  // Wheel odometry: ~2 mm of jitter plus ~5 % of the motion (`rumbo log corrupt` defaults, sim `motion`).
  odomPriorSigmaBase: 0.002,
  odomPriorSigmaPerMetre: 0.05,
  // ~100 matched steps: enough to tell the rate from matching noise, short enough that a wheel that
  // starts slipping is noticed within a minute.
  odomErrorDecay: 0.99,
  // Caps the pull at ~10× the map's own curvature (~5–20 per m² in cost units): a stationary robot
  // stays put, yet a slip still shows as a bad score.
  odomPriorMaxWeight: 100,
  priorTranslationWeightNoOdom: 0.2,
  priorRotationWeightNoOdom: 0.05,
  correlativeTieBreak: 0.03,
  // Matched scans put 85–95 % of their seen points on walls; small corrections mean odometry was in the basin.
  quickMatchScore: 0.8,
  quickMaxCorrection: 0.04,
  quickMaxCorrectionAngle: (1.5 * Math.PI) / 180,
  // On the shared logs 99 % of matched scans score ≥ 0.57; below 0.5 half the points sit in known free space.
  minMatchScore: 0.5,
  // A scan with less than a quarter of its points on seen cells is exploring, not failing.
  minOverlap: 0.25,
  lostAfter: 3,

  // Cartographer's motion filter (0.2 m, 1°, 5 s) with a finer distance: small rooms need the
  // insertions (ATE in a 6 m room halves from 0.2 m to 0.1 m spacing).
  nodeDistance: 0.1,
  nodeAngle: (3 * Math.PI) / 180,
  nodeTime: 5,
  submapScans: 60,
  submapPathLength: 12,

  // The robot tops out at 0.3 m/s; real datasets at ~1 m/s. 3 m/s is no wheel.
  jumpSpeed: 3,
  jumpAngularSpeed: 8,
  jumpDistance: 2,

  // About one search per metre travelled: the budget that keeps fr079 above 50× real time.
  closureEveryMetres: 0.75,
  closureEveryNodes: 12,
  // A corridor tied to an old submap every metre is plenty; more closures only cost searches.
  closureCooldown: 1,
  closureSubmapsPerSearch: 2,
  // 0.05–0.35 s each: at most a few seconds more at the end of a run that lost itself.
  finalJoinSearches: 40,
  closureMaxDistance: 8,
  closureWindowBase: 0.5,
  closureWindowPerMetre: 0.05,
  closureWindowMax: 4,
  closureAngularWindow: (25 * Math.PI) / 180,
  // Heading drift of scan matching: a few degrees, growing slowly with distance.
  closureAngularBase: (5 * Math.PI) / 180,
  closureAngularPerMetre: (0.3 * Math.PI) / 180,
  // Sparse logs see a wall cell only a few times (p≈0.6–0.85): 0.4 finds candidates, the checks after decide.
  closureMinScore: 0.4,
  // A wrong closure is worse than none: demand most points on walls and most of the scan on seen map.
  closureMinHitShare: 0.8,
  closureMinOverlap: 0.6,
  // A second peak within 85 % of the best elsewhere means the place is repetitive: at 0.9 a ring
  // corridor with evenly spaced pillars slipped one wrong closure through (bench grid-sim).
  closureAmbiguityRatio: 0.85,
  closureExclusion: 0.5,
  rivalAcrossParts: 'match',
  closureMinConstraint: 0.02,
  closureMaxResidual: 0.3,
  closureMaxResidualAngle: (4 * Math.PI) / 180,
  // Each optimisation costs ~20–50 ms on fr079-sized graphs: batch closures over ~6 m of travel.
  optimizeEveryNodes: 60,
  // Sparse logs (0.7 m per node) must not wait 60 nodes: closures piling up unoptimised mislead the checks.
  optimizeEveryMetres: 5,

  odomSigmaXY: 0.02,
  odomSigmaTheta: (0.5 * Math.PI) / 180,
  loopSigmaXY: 0.03,
  loopSigmaTheta: (0.7 * Math.PI) / 180,
  // A verified closure yields to the chain only beyond 6σ (18 cm). At 3σ (9 cm) the chain's own
  // error after one weak step outweighed a right closure 9σ off it: ACES turn seed 3 left 0.27 m
  // between the start and the return, revisits 0.174 m (0.099 at 6σ). At 8σ a doubtful closure
  // bent Intel kidnap seed 1 (revisits 0.065 → 0.171 m): loop edges still off by closureMaxResidual
  // after the optimisation are dropped in either case.
  huberDelta: 6,
});

/** Merges user options over the defaults; an unknown key or a value outside GRID_SLAM_PARAM_RULES throws SlamParamError. */
export function resolveGridSlamParams(options: Record<string, unknown> = {}): GridSlamParams {
  return checkedParams('grid SLAM', DEFAULT_GRID_SLAM_PARAMS, GRID_SLAM_PARAM_RULES, options);
}
