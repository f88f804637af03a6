/** GridPlanner's options, each default with its reason (src/planner/grid.ts). */
import { DEFAULT_ROBOT, type RobotParams } from '../core/params.js';
import { DEFAULT_EVIDENCE, type EvidenceOptions } from './evidence.js';
import { DEFAULT_PLANNING_GRID, type PlanningGridOptions } from './planning-grid.js';
import { DEFAULT_PURE_PURSUIT, type PurePursuitOptions } from './pure-pursuit.js';

export interface GridPlannerOptions {
  robot: RobotParams;
  /** Added to the body radius for the blocked zone [m]. */
  margin: number;
  /** The smaller margin tried when nothing fits with `margin` [m]: the narrowest passage driven is 2·(body radius + this). */
  tightMargin: number;
  /** Width of the proximity-cost band beyond the blocked zone [m]. */
  costBand: number;
  proximityWeight: number;
  /** Extra cost factor of unknown cells. */
  unknownPenalty: number;
  grid: PlanningGridOptions;
  /** The latest scans laid over the map (scans: 0 = the map alone). */
  evidence: EvidenceOptions;
  follower: PurePursuitOptions;
  /**
   * Where the path leaves less than narrowSlackHigh [m] of room beyond body radius + tightMargin,
   * the speed falls linearly, to narrowSpeed at narrowSlackLow, with a shorter lookahead, turning
   * to the path on the spot before moving (src/planner/clearance-profile.ts).
   */
  narrowSlackHigh: number;
  narrowSlackLow: number;
  narrowSpeed: number;
  narrowLookahead: number;
  /** Distance to the goal that counts as reached [m]. */
  goalTolerance: number;
  /** Minimum time between replans triggered by map changes [s]. */
  replanPeriod: number;
  /**
   * On a large map, replan on map changes less often: at most this many map cells fetched
   * (map.grid()) and planned over per simulated second, up to maxReplanPeriod. Counted in
   * cells, not milliseconds: the same scene replays the same on any machine.
   */
  gridBudgetCellsPerS: number;
  maxReplanPeriod: number;
  /** Replan when the robot is farther than this from its path [m]. */
  maxCrossTrack: number;
  /** Scan points within the blocked radius of the next this-many metres of path trigger a replan. */
  blockedLookahead: number;
  /** A narrow place at least 2× this wide on the map [m] may hide a passage the map drew too narrow: look at it before giving up. */
  lookClearance: number;
  /** Extra cost per cell of such a place in the look search (paths cross as few as they can). */
  lookPenalty: number;
  /** Stop this far [m] (along the path) before the narrow place to look at it. */
  lookBackoff: number;
  /** A narrow place is looked at once the robot has been within lookDistance [m] of it for lookScans scans. */
  lookDistance: number;
  lookScans: number;
  /** A narrow place found too narrow closes this much around it [m] (no search may squeeze past it a cell aside). */
  settleRadius: number;
  /** How long "no path, every narrow place looked at" must last, through map updates, before reporting unreachable [s]. */
  unreachableConfirm: number;
  /**
   * How long the goal may look blocked on the map (an obstacle on or next to it) before
   * reporting unreachable [s]. Meanwhile the robot approaches the nearest open cell within
   * goalApproachRadius: a map error near the goal often goes away when SLAM closes a loop.
   */
  goalBlockedConfirm: number;
  goalApproachRadius: number;
  /** Turn rate while looking around with no path [rad/s]. */
  searchTurnRate: number;
}

export const DEFAULT_GRID_PLANNER: Readonly<GridPlannerOptions> = Object.freeze({
  robot: DEFAULT_ROBOT,
  // 5 cm covers the SLAM pose error (≲ 3 cm) and a wall drawn a cell too thick.
  margin: 0.05,
  // The safety layer's 3 cm plus half a centimetre: a passage it would refuse is never planned (0.37 m for the 0.30 m robot).
  tightMargin: 0.035,
  // Paths keep 0.25 m more off walls where there is room: clear of pure pursuit's corner cutting.
  costBand: 0.25,
  // A cell at the edge of the blocked zone costs 2.5× a free one: paths bend away from walls, not round the block.
  proximityWeight: 1.5,
  // Unknown space costs 30 % more: explore when it saves distance, not otherwise.
  unknownPenalty: 0.3,
  grid: DEFAULT_PLANNING_GRID,
  evidence: DEFAULT_EVIDENCE,
  follower: DEFAULT_PURE_PURSUIT,
  // Full speed through a 0.57 m gap; a third of it through 0.41 m (2 cm of room a side beyond the safety margin).
  narrowSlackHigh: 0.1,
  narrowSlackLow: 0.02,
  // A third of cruise: the safety layer stops it within 1.5 cm; turning to the path first keeps the body square to the gap.
  narrowSpeed: 0.1,
  narrowLookahead: 0.2,
  // One planning cell (5 cm) and a half: plans do not end any closer than the goal's cell.
  goalTolerance: 0.1,
  // One replan per second: the map changes every scan, the route rarely does.
  replanPeriod: 1,
  // The office map at 5 cm is 80 000 cells: once a second; a 50 × 50 m floor (1 M cells) every 4 s.
  gridBudgetCellsPerS: 250_000,
  maxReplanPeriod: 4,
  // Pure pursuit's lookahead (0.35 m): farther off than that, following no longer brings it back.
  maxCrossTrack: 0.35,
  // Four seconds at top speed (20 scans): room for a replan to take effect before the robot gets there.
  blockedLookahead: 1.2,
  // A doorway the map shows 0.2 m wide may be a 0.45 m one whose jambs it drew 12 cm too long.
  lookClearance: 0.1,
  // Four extra cell lengths per cell: a look path crosses one narrow place, not a wall's whole length.
  lookPenalty: 4,
  lookBackoff: 0.5,
  // From 0.8 m the LDS's beams are 1.4 cm apart and its range noise under 1 cm: the gap's width to within a few cm.
  lookDistance: 0.8,
  lookScans: 5,
  settleRadius: 0.35,
  // Three seconds of map updates (15 scans at 5 Hz) after every narrow place has been looked at.
  unreachableConfirm: 3,
  // Shorter than the Pilot's 10 s stuck window, so waiting at a blocked goal ends with this reason.
  goalBlockedConfirm: 8,
  // Twice the robot's diameter: near enough to see the goal's surroundings at full resolution.
  goalApproachRadius: 0.6,
  // 0.08 m/s at the wheels: a revolution in 8 s, slow enough for the LDS to see where it turns.
  searchTurnRate: 0.8,
});
