/**
 * GridPlanner: plans on the SLAM occupancy grid and follows the plan (the thesis's future
 * work, ch. 7: use the map to find the doors). A* over the grid inflated by the robot
 * radius plus a margin, unknown cells passable at a premium so it explores; a shortcut
 * pass makes the path any-angle; pure pursuit follows it within the wheel limits.
 * Replans when the map changes (map.version, at most once per replanPeriod), when the
 * scan shows something on the path, or when the robot strays from it. When no path is
 * left through free or unknown space, it says `unreachable` with the reason (confirmed
 * over unreachableConfirm seconds of map updates, and with a tighter inflation, so
 * a noisy cell in a doorway does not end the mission).
 */
import type { Planner, PlannerInput, PlannerOutput } from '../core/contracts.js';
import { twistToWheels } from '../core/drive.js';
import { DEFAULT_ROBOT, type RobotParams } from '../core/params.js';
import { transformPointsInPlace, type Point2, type Pose2 } from '../core/pose.js';
import { pointSegmentDistanceSq } from '../core/segment.js';
import { scanToPoints, type Scan } from '../core/types.js';
import { planPath, type PlanQuery } from './plan-path.js';
import { DEFAULT_PLANNING_GRID, type PlanningGridOptions } from './planning-grid.js';
import { DEFAULT_PURE_PURSUIT, purePursuit, type PurePursuitOptions } from './pure-pursuit.js';

export interface GridPlannerOptions {
  robot: RobotParams;
  /** Added to the body radius for the blocked zone [m]. */
  margin: number;
  /** Width of the proximity-cost band beyond the blocked zone [m]. */
  costBand: number;
  proximityWeight: number;
  /** Extra cost factor of unknown cells. */
  unknownPenalty: number;
  grid: PlanningGridOptions;
  follower: PurePursuitOptions;
  /** Distance to the goal that counts as reached [m]. */
  goalTolerance: number;
  /** Minimum time between replans triggered by map changes [s]. */
  replanPeriod: number;
  /**
   * When fetching the map (map.grid()) is slow, replan on map changes less often, so that
   * fetching costs at most this many wall milliseconds per simulated second, up to
   * maxReplanPeriod. A blocked path is still noticed at once, from the scan.
   */
  gridBudgetMsPerS: number;
  maxReplanPeriod: number;
  /** Replan when the robot is farther than this from its path [m]. */
  maxCrossTrack: number;
  /** Scan points within the blocked radius of the next this-many metres of path trigger a replan. */
  blockedLookahead: number;
  /** How long "no path" must persist, through map updates, before reporting unreachable [s]. */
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
  /**
   * Returns of the latest scan within this range are obstacles for planning on top of the
   * map [m] (a costmap's obstacle layer): a thing the map missed — a column too small for a
   * line map — still gets planned round once the robot sees it.
   */
  scanObstacleRange: number;
}

export const DEFAULT_GRID_PLANNER: Readonly<GridPlannerOptions> = Object.freeze({
  robot: DEFAULT_ROBOT,
  // 5 cm covers the SLAM pose error (≲ 3 cm) and the half-cell rasterisation slop.
  margin: 0.05,
  // Paths keep 0.25 m more off walls where there is room: clear of pure pursuit's corner cutting.
  costBand: 0.25,
  // A cell at the edge of the blocked zone costs 2.5× a free one: paths bend away from walls, not round the block.
  proximityWeight: 1.5,
  // Unknown space costs 30 % more: explore when it saves distance, not otherwise.
  unknownPenalty: 0.3,
  grid: DEFAULT_PLANNING_GRID,
  follower: DEFAULT_PURE_PURSUIT,
  // One planning cell (10 cm): plans do not end any closer than that.
  goalTolerance: 0.1,
  // One replan per second: the map changes every scan, the route rarely does.
  replanPeriod: 1,
  // A grid render of a few ms costs nothing; a 100 ms one (a long mission's map) every 4 s.
  gridBudgetMsPerS: 25,
  maxReplanPeriod: 4,
  // Pure pursuit's lookahead (0.35 m): farther off than that, following no longer brings it back.
  maxCrossTrack: 0.35,
  // Four seconds at top speed (20 scans): room for a replan to take effect before the robot gets there.
  blockedLookahead: 1.2,
  // Three seconds of map updates (15 scans at 5 Hz) while turning on the spot to look.
  unreachableConfirm: 3,
  // Shorter than the Pilot's 10 s stuck window, so waiting at a blocked goal ends with this reason.
  goalBlockedConfirm: 8,
  // Twice the robot's diameter: near enough to see the goal's surroundings at full resolution.
  goalApproachRadius: 0.6,
  // 0.08 m/s at the wheels: a revolution in 8 s, slow enough for the LDS to see where it turns.
  searchTurnRate: 0.8,
  // Near enough that a few centimetres of heading error misplace a return by less than a cell.
  scanObstacleRange: 3,
});

/** After a failed plan, plan again at most this often [s] (a pass costs a grid fetch and an A*; the map needs a few scans to change). */
const RETRY_PERIOD = 0.6;
/** A blocked path or a stray from it replans at most this often [s] (two scans): one noisy scan must not thrash the plan. */
const MIN_REPLAN_GAP = 0.4;
/** The tight retry keeps this share of the margin: a doorway narrowed by map noise, still clear of the half-cell slop. */
const TIGHT_MARGIN_SHARE = 0.2;
/** Paths aim to keep the blocked radius plus this share of the cost band from walls where there is room. */
const PREFERRED_BAND_SHARE = 0.6;
/** A scan return within the body radius plus this share of the margin of the path ahead blocks it. */
const BLOCKING_MARGIN_SHARE = 0.5;
/** Replan when a path ending at a waypoint toward a far goal is this close to its end [m] (pure pursuit's lookahead is 0.35 m). */
const WAYPOINT_REPLAN_M = 3;
/** The robot counts as next to a blocked goal within goalApproachRadius plus this [m] (pure pursuit stops short). */
const NEAR_GOAL_SLACK = 0.2;

export class GridPlanner implements Planner {
  readonly name = 'grid';
  readonly options: GridPlannerOptions;
  private path: Point2[] | null = null;
  private segment = 0;
  private planVersion = -1;
  private planTime = -Infinity;
  private noPathSince: number | null = null;
  private noPathReason = '';
  private noPathConfirm: number;
  /** The current path ends near, not at, a goal the map shows blocked. */
  private approaching = false;
  /** The path ends at a waypoint toward a goal beyond the planning grid. */
  private towardGoal = false;
  private lastGoalReason = '';
  private lastGridMs = 0;
  private goalBlockedSince: number | null = null;
  private replans = 0;
  private lastNote = '';
  /** Work counters for benchmarks: time in map.grid() and in planning [ms], and plans made. */
  readonly stats = { plans: 0, gridMs: 0, planMs: 0, cells: 0 };

  constructor(options: Partial<GridPlannerOptions> = {}) {
    this.options = { ...DEFAULT_GRID_PLANNER, ...options };
    this.noPathConfirm = this.options.unreachableConfirm;
  }

  reset(): void {
    this.path = null;
    this.segment = 0;
    this.planVersion = -1;
    this.planTime = -Infinity;
    this.noPathSince = null;
    this.approaching = false;
    this.towardGoal = false;
    this.goalBlockedSince = null;
  }

  /** The current plan in the map frame (for views), or null. */
  currentPath(): Point2[] | null {
    return this.path;
  }

  query(tight = false): PlanQuery {
    const o = this.options;
    const blocked = o.robot.bodyRadius + (tight ? o.margin * TIGHT_MARGIN_SHARE : o.margin);
    return {
      inflation: {
        blockedRadius: blocked,
        costRadius: blocked + o.costBand,
        proximityWeight: o.proximityWeight,
        unknownPenalty: o.unknownPenalty,
      },
      grid: o.grid,
      preferredClearance: blocked + o.costBand * PREFERRED_BAND_SHARE,
      goalSlack: o.goalTolerance + o.grid.resolution,
    };
  }

  step(input: PlannerInput): PlannerOutput {
    const o = this.options;
    const { pose, goal, time } = input;
    const dGoal = Math.hypot(goal.x - pose.x, goal.y - pose.y);
    if (dGoal <= o.goalTolerance) return { kind: 'done' };

    let why = '';
    if (!this.path) why = this.replans === 0 ? 'first plan' : time - this.planTime >= RETRY_PERIOD ? 'retry' : '';
    else if (this.planVersion !== input.map.version && time - this.planTime >= this.replanPeriod()) why = 'map changed';
    else if (time - this.planTime >= MIN_REPLAN_GAP && this.pathBlocked(pose, input.scan)) why = 'path blocked';
    if (!why && this.path && this.towardGoal && time - this.planTime >= MIN_REPLAN_GAP) {
      // The plan ends at a waypoint short of a far goal: extend it before the robot gets there
      // (with nothing in sensor range the map, and so the plan, would never change).
      const end = this.path[this.path.length - 1]!;
      if (Math.hypot(end.x - pose.x, end.y - pose.y) <= WAYPOINT_REPLAN_M) why = 'waypoint ahead';
    }
    if (!why && this.path) {
      const pp = purePursuit(pose, this.path, this.segment, o.robot, o.follower);
      if (pp.crossTrack > o.maxCrossTrack && time - this.planTime >= MIN_REPLAN_GAP) why = 'off the path';
    }
    if (why) this.plan(input, why);

    if (this.path && this.approaching) {
      const end = this.path[this.path.length - 1]!;
      if (Math.hypot(end.x - pose.x, end.y - pose.y) <= o.goalTolerance) {
        // As near as the map lets it: wait here, looking, for the map to clear or confirm.
        this.path = null;
        this.noPathReason = this.lastGoalReason;
        this.noPathConfirm = o.goalBlockedConfirm;
      }
    }
    if (!this.path) {
      this.noPathSince ??= time;
      if (time - this.noPathSince >= this.noPathConfirm) {
        const since = this.noPathConfirm === o.unreachableConfirm ? this.noPathSince : (this.goalBlockedSince ?? this.noPathSince);
        return { kind: 'unreachable', why: `${this.noPathReason} for ${(time - since).toFixed(1)} s of map updates` };
      }
      // Look around: turning on the spot is always safe for a round robot and fills the map.
      return { kind: 'drive', cmd: twistToWheels(0, o.searchTurnRate, o.robot), note: `no path yet (${this.noPathReason}); looking around` };
    }
    this.noPathSince = null;
    const pp = purePursuit(pose, this.path, this.segment, o.robot, o.follower);
    this.segment = pp.segment;
    return { kind: 'drive', cmd: twistToWheels(pp.v, pp.w, o.robot), path: this.path, note: this.lastNote };
  }

  /** Replan period on map changes [s], stretched when map.grid() is slow. */
  private replanPeriod(): number {
    const o = this.options;
    return Math.min(o.maxReplanPeriod, Math.max(o.replanPeriod, this.lastGridMs / o.gridBudgetMsPerS));
  }

  private plan(input: PlannerInput, why: string): void {
    const t0 = now();
    const grid = input.map.grid();
    const t1 = now();
    this.stats.gridMs += t1 - t0;
    this.lastGridMs = t1 - t0;
    this.stats.plans++;
    this.stats.cells += grid.width * grid.height;
    this.planVersion = input.map.version;
    this.planTime = input.time;
    this.replans++;
    const seen = transformPointsInPlace(input.pose, scanToPoints(input.scan, this.options.scanObstacleRange));
    let r = planPath(grid, input.pose, input.goal, this.query(false), seen);
    let tight = false;
    if (!r.ok) {
      // A doorway narrowed by map noise: try once more with almost no margin.
      const r2 = planPath(grid, input.pose, input.goal, this.query(true), seen);
      if (r2.ok) {
        r = r2;
        tight = true;
      }
    }
    this.stats.planMs += now() - t1;
    this.approaching = false;
    // The wait for a blocked goal to clear only counts once the robot is next to it: from
    // afar the map near the goal is coarse, and it often sharpens as the robot comes closer.
    const o = this.options;
    const nearGoal = Math.hypot(input.goal.x - input.pose.x, input.goal.y - input.pose.y) <= o.goalApproachRadius + NEAR_GOAL_SLACK;
    if (!r.ok && r.code === 'goal-blocked') {
      this.lastGoalReason = r.reason;
      const near = planPath(grid, input.pose, input.goal, { ...this.query(false), goalSlack: o.goalApproachRadius }, seen);
      if (near.ok) {
        this.approaching = true;
        if (nearGoal) this.goalBlockedSince ??= input.time;
        else this.goalBlockedSince = null;
        if (this.goalBlockedSince === null || input.time - this.goalBlockedSince < o.goalBlockedConfirm) r = near;
      } else this.goalBlockedSince ??= input.time;
    } else if (r.ok && r.goalMovedM > 0) {
      // The goal's own cell is blocked but a cell next to it is open: go there, and if the
      // goal is still blocked when the robot arrives, it is the same wait as above.
      this.approaching = true;
      this.lastGoalReason = `the goal (${input.goal.x.toFixed(2)}, ${input.goal.y.toFixed(2)}) is closer than ${this.query(false).inflation.blockedRadius.toFixed(2)} m to an obstacle on the map`;
      if (nearGoal) this.goalBlockedSince ??= input.time;
      else this.goalBlockedSince = null;
      if (this.goalBlockedSince !== null && input.time - this.goalBlockedSince >= o.goalBlockedConfirm) {
        r = { ok: false, code: 'goal-blocked', reason: this.lastGoalReason, expanded: r.expanded, costMap: r.costMap };
      }
    } else this.goalBlockedSince = null;
    this.towardGoal = r.ok && r.towardGoal;
    if (r.ok) {
      this.path = r.path;
      this.segment = 0;
      this.lastNote = `plan #${this.replans} (${why}): ${r.lengthM.toFixed(2)} m${tight ? ', tight margin' : ''}${this.approaching ? `, approaching: ${this.lastGoalReason}` : ''}`;
    } else {
      this.path = null;
      this.approaching = false;
      this.noPathReason = r.reason;
      this.noPathConfirm = r.code === 'goal-blocked' ? Math.max(0, this.options.goalBlockedConfirm - (input.time - (this.goalBlockedSince ?? input.time))) : this.options.unreachableConfirm;
      this.lastNote = `plan #${this.replans} (${why}) failed: ${r.reason}`;
    }
  }

  /** True when a scan point lies within the blocked radius of the next stretch of path. */
  private pathBlocked(pose: Pose2, scan: Scan): boolean {
    const path = this.path;
    if (!path || path.length < 2) return false;
    const o = this.options;
    const rad = o.robot.bodyRadius + o.margin * BLOCKING_MARGIN_SHARE;
    // The stretch of path ahead, as segments.
    const segs: number[] = [];
    let left = o.blockedLookahead;
    let prev: Point2 = { x: pose.x, y: pose.y };
    for (let k = Math.max(1, this.segment + 1); k < path.length && left > 0; k++) {
      const p = path[k]!;
      const l = Math.hypot(p.x - prev.x, p.y - prev.y);
      const u = Math.min(1, left / Math.max(l, 1e-9));
      segs.push(prev.x, prev.y, prev.x + (p.x - prev.x) * u, prev.y + (p.y - prev.y) * u);
      left -= l;
      prev = p;
    }
    const pts = transformPointsInPlace(pose, scanToPoints(scan, o.blockedLookahead + rad));
    const rad2 = rad * rad;
    for (let i = 0; i < pts.length; i += 2) {
      const x = pts[i]!;
      const y = pts[i + 1]!;
      for (let k = 0; k < segs.length; k += 4) {
        if (pointSegmentDistanceSq(x, y, segs[k]!, segs[k + 1]!, segs[k + 2]!, segs[k + 3]!) < rad2) return true;
      }
    }
    return false;
  }
}

function now(): number {
  return typeof performance !== 'undefined' ? performance.now() : Date.now();
}
