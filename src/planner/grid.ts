/**
 * GridPlanner: plans on the SLAM occupancy grid and follows the plan (the thesis's future
 * work, ch. 7: use the map to find the doors). The planning grid is the SLAM map at its own
 * 5 cm cell with the latest scans on top (src/planner/evidence.ts: cells their beams crossed
 * are free, their returns are exact obstacle points), so a gap keeps its measured width.
 * A* over it, inflated by the robot radius plus a margin (a tighter margin when nothing else
 * fits), unknown cells passable at a premium so it explores; shortcutting makes the path
 * any-angle; pure pursuit follows it within the wheel limits, slowly where it is narrow.
 *
 * Replans when the map changes (map.version, at most once per replanPeriod, stretched by the
 * map's size — never by the wall clock, so a scene and a seed replay exactly on any machine),
 * when the scan shows something on the path, or when the robot strays from it. When no path
 * fits, it looks at every narrow place that might be a passage the map drew too narrow
 * (grid-tiers.ts, passages.ts) before it says `unreachable`.
 */
import type { Planner, PlannerInput, PlannerOutput } from '../core/contracts.js';
import { wrapAngle } from '../core/angle.js';
import { twistToWheels } from '../core/drive.js';
import { scanToPoints } from '../core/types.js';
import { DEFAULT_ROBOT, type RobotParams } from '../core/params.js';
import type { Point2 } from '../core/pose.js';
import { DEFAULT_EVIDENCE, RecentScans, type EvidenceOptions } from './evidence.js';
import { GoalWait } from './goal-wait.js';
import { pathBlocked } from './path-blocked.js';
import { ClearanceProfile, narrowSpeed } from './clearance-profile.js';
import { DEFAULT_NARROW_STEER, narrowSteer } from './narrow-steer.js';
import { searchTiers, type Tier, type TierQueries, type TierResult } from './grid-tiers.js';
import { SettledPassages, type Pinch } from './passages.js';
import { inflate } from './inflation.js';
import { prepareGrid, type PlanQuery, type PreparedGrid } from './plan-path.js';
import { segmentCost } from './shortcut.js';
import { cellIndex, DEFAULT_PLANNING_GRID, type PlanningGridOptions } from './planning-grid.js';
import { DEFAULT_PURE_PURSUIT, purePursuit, type PurePursuitOptions } from './pure-pursuit.js';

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

/** After a failed plan, plan again at most this often [s] (a pass costs a grid fetch and an A*; the map needs a few scans to change). */
const RETRY_PERIOD = 0.6;
/** A blocked path or a stray from it replans at most this often [s] (two scans): one noisy scan must not thrash the plan. */
const MIN_REPLAN_GAP = 0.4;
/** Paths aim to keep the blocked radius plus this share of the cost band from walls where there is room. */
const PREFERRED_BAND_SHARE = 0.6;
/** The follower slows for the narrowest place from a body radius behind the robot to this far ahead [m]: braking from top speed takes 0.1 m. */
const NARROW_AHEAD = 0.5;
/** Returns within this range [m] steer the robot in a narrow place (narrow-steer.ts). */
const NARROW_SCAN_RANGE = 1.5;
/** The disc steered clear of in a narrow place: body radius + this share of the tight margin (just over the safety layer's). */
const NARROW_RADIUS_SHARE = 0.95;
/** In a narrow place the plan is made again this often [s] (every scan at 5 Hz). */
const NARROW_REPLAN_PERIOD = 0.2;
/** A route still open is kept unless the new one is shorter than it by more than this ratio and slack [m]. */
const KEEP_ROUTE_RATIO = 1.2;
const KEEP_ROUTE_SLACK = 0.3;
/** Narrow places settled in one plan at most (each settle repeats the look search). */
const MAX_SETTLES_PER_PLAN = 8;

export class GridPlanner implements Planner {
  readonly name = 'grid';
  readonly options: GridPlannerOptions;
  private path: Point2[] | null = null;
  /** Clearance along the path, for the speed. */
  private profile: ClearanceProfile | null = null;
  private tier: Tier = 'comfortable';
  /** The follower was in a narrow place at the last step: replan on every scan (the plan follows the latest scans, not a pose estimate that may have moved). */
  private narrow = false;
  private pinch: Pinch | null = null;
  private segment = 0;
  private planVersion = -1;
  private planTime = -Infinity;
  private mapCells = 0;
  private noPathSince: number | null = null;
  private noPathReason = '';
  /** How long "no path" must last before it is final [s]. */
  private noPathConfirm: number;
  /** Scans in a row the robot has spent within lookDistance of the narrow place it went to look at. */
  private lookedScans = 0;
  private readonly recent: RecentScans;
  private readonly settled = new SettledPassages();
  private readonly goalWait: GoalWait;
  private replans = 0;
  private lastNote = '';
  /** Work counters for benchmarks: time in map.grid() and in planning [ms] (measured, never acted on), plans made, cells. */
  readonly stats = { plans: 0, gridMs: 0, planMs: 0, cells: 0, settled: 0 };

  constructor(options: Partial<GridPlannerOptions> = {}) {
    this.options = { ...DEFAULT_GRID_PLANNER, ...options };
    this.recent = new RecentScans(this.options.evidence.scans);
    this.noPathConfirm = this.options.unreachableConfirm;
    this.goalWait = new GoalWait(this.options.goalBlockedConfirm, this.options.goalApproachRadius);
  }

  /** Forgets the plan (a stuck reset or a new goal); what it learnt about narrow places stays. */
  reset(): void {
    this.path = null;
    this.pinch = null;
    this.narrow = false;
    this.segment = 0;
    this.planVersion = -1;
    this.planTime = -Infinity;
    this.noPathSince = null;
    this.lookedScans = 0;
    this.goalWait.reset();
  }

  /** The current plan in the map frame (for views), or null. */
  currentPath(): Point2[] | null {
    return this.path;
  }

  /** The planner's searches for this robot: comfortable, tight, look. */
  queries(): TierQueries {
    const o = this.options;
    const q = (margin: number): PlanQuery => {
      const blocked = o.robot.bodyRadius + margin;
      return {
        inflation: { blockedRadius: blocked, costRadius: blocked + o.costBand, proximityWeight: o.proximityWeight, unknownPenalty: o.unknownPenalty },
        grid: o.grid,
        preferredClearance: blocked + o.costBand * PREFERRED_BAND_SHARE,
        goalSlack: o.goalTolerance + o.grid.resolution,
      };
    };
    return { comfortable: q(o.margin), tight: q(o.tightMargin), look: { radius: o.lookClearance, penalty: o.lookPenalty } };
  }

  step(input: PlannerInput): PlannerOutput {
    const o = this.options;
    const { pose, goal, time } = input;
    this.recent.push(pose, input.scan);
    const dGoal = Math.hypot(goal.x - pose.x, goal.y - pose.y);
    if (dGoal <= o.goalTolerance) return { kind: 'done' };
    if (this.pinch && Math.hypot(this.pinch.at.x - pose.x, this.pinch.at.y - pose.y) <= o.lookDistance) this.lookedScans++;
    else this.lookedScans = 0;

    const why = this.replanReason(input);
    if (why) this.plan(input, why);

    if (this.path && this.goalWait.approaching) {
      const end = this.path[this.path.length - 1]!;
      // As near as the map lets it: wait here, looking, for the map to clear or confirm.
      if (Math.hypot(end.x - pose.x, end.y - pose.y) <= o.goalTolerance) {
        this.path = null;
        this.noPathReason = this.goalWait.reason;
        this.noPathConfirm = o.goalBlockedConfirm;
      }
    }
    if (!this.path) return this.noPath(time);
    this.noPathSince = null;
    return this.follow(input);
  }

  /** Why to plan now, or '' to keep the plan. */
  private replanReason(input: PlannerInput): string {
    const { pose, time } = input;
    const o = this.options;
    const since = time - this.planTime;
    if (!this.path) return this.replans === 0 ? 'first plan' : since >= RETRY_PERIOD ? 'retry' : '';
    if (this.pinch && this.lookedScans >= o.lookScans && since >= MIN_REPLAN_GAP) return 'looked at the narrow place';
    if (this.planVersion !== input.map.version && since >= (this.narrow ? NARROW_REPLAN_PERIOD : this.replanPeriod())) return 'map changed';
    if (since < MIN_REPLAN_GAP) return '';
    const rad = o.robot.bodyRadius + Math.min(o.tightMargin, o.margin) * 0.5;
    if (pathBlocked(pose, input.scan, this.path, this.segment, rad, o.blockedLookahead)) return 'path blocked';
    const pp = purePursuit(pose, this.path, this.segment, o.robot, o.follower);
    if (pp.crossTrack > o.maxCrossTrack) return 'off the path';
    return '';
  }

  /** Replan period on map changes [s]: longer on big maps, counted in cells. */
  private replanPeriod(): number {
    const o = this.options;
    return Math.min(o.maxReplanPeriod, Math.max(o.replanPeriod, this.mapCells / o.gridBudgetCellsPerS));
  }

  /** No path: turn on the spot (always safe for a round robot, and it fills the map) until the wait is over. */
  private noPath(time: number): PlannerOutput {
    const o = this.options;
    this.noPathSince ??= time;
    if (time - this.noPathSince >= this.noPathConfirm) {
      const since = this.noPathConfirm === o.unreachableConfirm ? this.noPathSince : (this.goalWait.since ?? this.noPathSince);
      return { kind: 'unreachable', why: `${this.noPathReason} for ${(time - since).toFixed(1)} s of map updates` };
    }
    return { kind: 'drive', cmd: twistToWheels(0, o.searchTurnRate, o.robot), note: `no path yet (${this.noPathReason}); looking around` };
  }

  private follow(input: PlannerInput): PlannerOutput {
    const o = this.options;
    const path = this.path!;
    const f = o.follower;
    const pp = purePursuit(input.pose, path, this.segment, o.robot, f);
    this.segment = pp.segment;
    const at = this.profile ? this.profile.length - pp.remaining : 0;
    const c = this.profile ? this.profile.min(at - o.robot.bodyRadius, at + NARROW_AHEAD) : Infinity;
    const vTop = Math.min(f.maxLinear, o.robot.maxWheelSpeed);
    const v = narrowSpeed(c, { needed: o.robot.bodyRadius + o.tightMargin, vTop, vLow: o.narrowSpeed, slackHigh: o.narrowSlackHigh, slackLow: o.narrowSlackLow });
    this.narrow = v < vTop;
    if (!this.narrow) return { kind: 'drive', cmd: twistToWheels(pp.v, pp.w, o.robot), path, note: this.lastNote };
    // In a narrow place: the path gives the direction, the latest scan the heading (narrow-steer.ts).
    const near = purePursuit(input.pose, path, this.segment, o.robot, { ...f, lookahead: o.narrowLookahead, stopAtVertices: true });
    const dx = near.target.x - input.pose.x;
    const dy = near.target.y - input.pose.y;
    const dir = wrapAngle(Math.atan2(dy, dx) - input.pose.theta);
    const pts = scanToPoints(input.scan, NARROW_SCAN_RANGE);
    const st = narrowSteer(pts, dir, Math.hypot(dx, dy), { ...DEFAULT_NARROW_STEER, radius: o.robot.bodyRadius + o.tightMargin * NARROW_RADIUS_SHARE, speed: v });
    const note = `${this.lastNote}; narrow place: ${st.action} (${((st.dir * 180) / Math.PI).toFixed(0)}°)`;
    return { kind: 'drive', cmd: twistToWheels(st.v, st.w, o.robot), path, note };
  }

  private plan(input: PlannerInput, why: string): void {
    const o = this.options;
    const t0 = now();
    const grid = input.map.grid();
    const t1 = now();
    this.stats.gridMs += t1 - t0;
    this.stats.plans++;
    this.mapCells = grid.width * grid.height;
    this.planVersion = input.map.version;
    this.planTime = input.time;
    this.replans++;
    const q = this.queries();
    const prep = prepareGrid(grid, input.pose, input.goal, o.grid, this.recent.scans, o.evidence);
    this.stats.cells += prep.grid.width * prep.grid.height;
    let r = searchTiers(prep, input.pose, input.goal, q, this.settled, o.lookBackoff);
    // Looked at closely and still too narrow: settle it, and look for the next narrow place.
    for (let k = 0; k < MAX_SETTLES_PER_PLAN && r.ok && r.tier === 'look' && this.lookedScans >= o.lookScans; k++) {
      if (Math.hypot(r.pinch!.at.x - input.pose.x, r.pinch!.at.y - input.pose.y) > o.lookDistance) break;
      this.settled.settle(r.result.costMap, r.pinch!.at, o.settleRadius);
      this.stats.settled++;
      r = searchTiers(prep, input.pose, input.goal, q, this.settled, o.lookBackoff);
    }
    this.stats.planMs += now() - t1;
    if (why === 'map changed' && this.keepCurrent(prep, q, input, r)) {
      this.lastNote = `plan #${this.replans} (${why}): kept the route (${this.tier === 'look' ? 'still going to look at the narrow place' : `${this.tier === 'tight' ? 'tight margin, ' : ''}still open, no shorter one`})`;
      return;
    }
    const g = this.goalWait.judge(r, input, () => searchTiersNearGoal(prep, input, q, this.settled, o));
    if (g.ok) {
      const moved = this.pinch === null || g.pinch === undefined || Math.hypot(g.pinch.at.x - this.pinch.at.x, g.pinch.at.y - this.pinch.at.y) > o.settleRadius;
      if (moved) this.lookedScans = 0;
      this.path = g.path;
      this.profile = new ClearanceProfile(g.costMap, g.path);
      this.tier = g.tier;
      this.pinch = g.pinch ?? null;
      this.segment = 0;
      const what = this.tier === 'look' ? `, going to look at a narrow place at (${this.pinch!.at.x.toFixed(2)}, ${this.pinch!.at.y.toFixed(2)})` : this.tier === 'tight' ? ', tight margin' : '';
      this.lastNote = `plan #${this.replans} (${why}): ${g.lengthM.toFixed(2)} m${what}${this.goalWait.approaching ? `, approaching: ${this.goalWait.reason}` : ''}`;
    } else {
      this.path = null;
      this.pinch = null;
      this.noPathReason = g.goalBlocked || r.ok ? g.reason : this.noPassageReason(r, input);
      this.noPathConfirm = g.confirm ?? o.unreachableConfirm;
      this.lastNote = `plan #${this.replans} (${why}) failed: ${this.noPathReason}`;
    }
  }

  /**
   * Keep following the current route when the map changed but the route is still open at the
   * margin it was planned with and the new plan is not clearly shorter: a map that shifts by a
   * few cells between scans must not swap the route to another doorway and back.
   */
  private keepCurrent(prep: PreparedGrid, q: TierQueries, input: PlannerInput, r: TierResult): boolean {
    const path = this.path;
    if (!path || this.goalWait.approaching || !r.ok) return false;
    // A way found beats going to look; going to look at one narrow place beats swapping to
    // another while it is still worth a look (each swap costs the way back).
    if ((this.tier === 'look') !== (r.tier === 'look')) return false;
    const cm = this.tier === 'look' ? r.result.costMap : inflate(prep.grid, (this.tier === 'tight' ? q.tight : q.comfortable).inflation, prep.clearance);
    const pp = purePursuit(input.pose, path, this.segment, this.options.robot, this.options.follower);
    const rest: Point2[] = [{ x: input.pose.x, y: input.pose.y }, ...path.slice(pp.segment + 1)];
    for (let k = 1; k < rest.length; k++) if (segmentCost(cm, rest[k - 1]!, rest[k]!, 0) === Infinity) return false;
    if (this.tier === 'look') return !this.settled.has(cm, cellIndex(cm.grid, this.pinch!.at));
    return pp.remaining <= r.result.lengthM * KEEP_ROUTE_RATIO + KEEP_ROUTE_SLACK;
  }

  /** Why no search found a way, in terms of the robot's size and the narrow places looked at. */
  private noPassageReason(r: Extract<TierResult, { ok: false }>, input: PlannerInput): string {
    const o = this.options;
    const t = r.tight.ok ? r.result : r.tight;
    if (t.code !== 'no-path') return r.result.reason;
    const f = (p: Point2): string => `(${p.x.toFixed(2)}, ${p.y.toFixed(2)})`;
    const width = 2 * (o.robot.bodyRadius + o.tightMargin);
    const n = this.settled.size;
    return (
      `no path through free or unknown space from ${f(input.pose)} to the goal ${f(input.goal)} for the robot's ${width.toFixed(2)} m ` +
      `(searched ${t.expanded} cells of ${t.costMap.grid.resolution} m; ${n} narrow place${n === 1 ? '' : 's'} looked at from within ${o.lookDistance} m and found too narrow)`
    );
  }
}

/** The searches to any open cell within goalApproachRadius of the goal (the goal itself looks blocked). */
function searchTiersNearGoal(prep: PreparedGrid, input: PlannerInput, q: TierQueries, settled: SettledPassages, o: GridPlannerOptions): TierResult {
  const r = o.goalApproachRadius;
  const near = { ...q, comfortable: { ...q.comfortable, goalSlack: r }, tight: { ...q.tight, goalSlack: r } };
  return searchTiers(prep, input.pose, input.goal, near, settled, o.lookBackoff);
}

function now(): number {
  return typeof performance !== 'undefined' ? performance.now() : Date.now();
}
