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
import type { Point2 } from '../core/pose.js';
import { RecentScans } from './evidence.js';
import { GoalWait } from './goal-wait.js';
import { pathBlocked } from './path-blocked.js';
import { ClearanceProfile, narrowSpeed } from './clearance-profile.js';
import { DEFAULT_NARROW_STEER, narrowSteer } from './narrow-steer.js';
import { pathAhead, searchTiers, searchTiersNearGoal, type Tier, type TierQueries, type TierResult } from './grid-tiers.js';
import { DEFAULT_GRID_PLANNER, type GridPlannerOptions } from './grid-options.js';
import { SettledPassages, type Pinch } from './passages.js';
import { inflate } from './inflation.js';
import { prepareGrid, type PlanQuery, type PreparedGrid } from './plan-path.js';
import { segmentCost } from './shortcut.js';
import { cellIndex } from './planning-grid.js';
import { purePursuit } from './pure-pursuit.js';

export { DEFAULT_GRID_PLANNER, type GridPlannerOptions } from './grid-options.js';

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
/** Replan when a path ending at a waypoint toward a far goal is this close to its end [m] (pure pursuit's lookahead is 0.35 m). */
const WAYPOINT_REPLAN_M = 3;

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
  /** The path ends at a waypoint toward a goal beyond the planning grid. */
  private towardGoal = false;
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
    this.towardGoal = false;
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
    if (this.towardGoal) {
      // The plan ends at a waypoint short of a far goal: extend it before the robot gets there
      // (with nothing in sensor range the map, and so the plan, would never change).
      const end = this.path[this.path.length - 1]!;
      if (Math.hypot(end.x - pose.x, end.y - pose.y) <= WAYPOINT_REPLAN_M) return 'waypoint ahead';
    }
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
    const g = this.goalWait.judge(r, input, () => searchTiersNearGoal(prep, input, q, this.settled, o.goalApproachRadius, o.lookBackoff));
    this.towardGoal = r.ok && r.result.towardGoal;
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
    // Still open = passable at the tight margin (a route the robot fits through), from a body
    // radius ahead of the robot on: the robot itself may stand inside the comfortable band.
    const cm = this.tier === 'look' ? r.result.costMap : inflate(prep.grid, q.tight.inflation, prep.clearance);
    const pp = purePursuit(input.pose, path, this.segment, this.options.robot, this.options.follower);
    const rest = pathAhead(input.pose, path, pp.segment, this.options.robot.bodyRadius);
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

function now(): number {
  return typeof performance !== 'undefined' ? performance.now() : Date.now();
}
