/**
 * One planning query on an occupancy grid: resample, add the latest scans, measure clearance,
 * inflate, search, shortcut. Shared by GridPlanner (on the SLAM map) and the metrics
 * (shortest path on the true map with the same inflation). `prepareGrid` + `searchPath` let a
 * caller measure clearance once and search it with several inflations (GridPlanner's tiers).
 */
import type { Point2 } from '../core/pose.js';
import type { OccupancyGrid } from '../core/types.js';
import { aStar } from './a-star.js';
import { applyEvidence, type EvidenceOptions, type PlacedScan } from './evidence.js';
import { clearanceField, inflate, type CostMap, type InflationOptions } from './inflation.js';
import { nearestCell } from './nearest-cell.js';
import { OCCUPIED, cellCentre, cellIndex, toPlanningGrid, type PlanningGrid, type PlanningGridOptions } from './planning-grid.js';
import { pathLength, shortcutPath } from './shortcut.js';

/** How far from a waypoint toward a goal beyond the window an open cell may be taken instead [m]. */
const BEYOND_SLACK_M = 5;

/** The point of the grid nearest to p, half a cell in from its edge. */
function nearestInside(g: PlanningGrid, p: Point2): Point2 {
  const h = g.resolution / 2;
  return {
    x: Math.min(Math.max(p.x, g.originX + h), g.originX + g.width * g.resolution - h),
    y: Math.min(Math.max(p.y, g.originY + h), g.originY + g.height * g.resolution - h),
  };
}

export interface PlanQuery {
  inflation: InflationOptions;
  grid: PlanningGridOptions;
  /** Shortcuts keep at least this clearance where the grid path had it [m]. */
  preferredClearance: number;
  /** A goal inside the inflated zone is moved to the nearest open cell within this radius [m]. */
  goalSlack: number;
}

export type PlanResult =
  | {
      ok: true;
      path: Point2[];
      cells: number[];
      lengthM: number;
      expanded: number;
      costMap: CostMap;
      /** How far [m] from the goal the path ends: 0 when it ends at the goal, else its cell moved to an open one. */
      goalMovedM: number;
      /** The goal lies beyond the grid (PlanningGridOptions.maxCells): the path ends at a waypoint toward it. */
      towardGoal: boolean;
    }
  | { ok: false; code: 'start-blocked' | 'goal-blocked' | 'no-path'; reason: string; expanded: number; costMap: CostMap };

/** A planning grid with the evidence applied and its clearance measured. */
export interface PreparedGrid {
  grid: PlanningGrid;
  clearance: Float32Array;
}

/** The planning grid of `map` around start and goal, with `scans` applied (src/planner/evidence.ts). */
export function prepareGrid(map: OccupancyGrid, start: Point2, goal: Point2, grid: PlanningGridOptions, scans?: readonly PlacedScan[], evidence?: EvidenceOptions): PreparedGrid {
  const pg = toPlanningGrid(map, [start, goal], grid);
  if (scans && scans.length > 0) applyEvidence(pg, scans, evidence);
  return { grid: pg, clearance: clearanceField(pg) };
}

export function planPath(map: OccupancyGrid, start: Point2, goal: Point2, q: PlanQuery, scans?: readonly PlacedScan[]): PlanResult {
  // A NaN would spread into the grid's box (no cells at all) and be blamed on the robot.
  const bad = !finite(start) ? 'start' : !finite(goal) ? 'goal' : null;
  if (bad) {
    const p = bad === 'start' ? start : goal;
    const at = finite(start) ? start : finite(goal) ? goal : { x: map.originX, y: map.originY };
    const prep = prepareGrid(map, at, at, q.grid, scans);
    const costMap = inflate(prep.grid, q.inflation, prep.clearance);
    return { ok: false, code: bad === 'start' ? 'start-blocked' : 'goal-blocked', reason: `the ${bad} (${p.x}, ${p.y}) is not a point on the map`, expanded: 0, costMap };
  }
  return searchPath(prepareGrid(map, start, goal, q.grid, scans), start, goal, q);
}

const finite = (p: Point2): boolean => Number.isFinite(p.x) && Number.isFinite(p.y);

const fmt = (p: Point2): string => `(${p.x.toFixed(2)}, ${p.y.toFixed(2)})`;

/** Inflates the prepared grid with q.inflation and searches it from start to goal. */
export function searchPath(prep: PreparedGrid, start: Point2, goal: Point2, q: PlanQuery): PlanResult {
  const pg = prep.grid;
  const cm = inflate(pg, q.inflation, prep.clearance);
  const { cost } = cm;
  const W = pg.width;
  const H = pg.height;
  const res = pg.resolution;
  const si = cellIndex(pg, start);
  // A goal outside the grid (cropped to q.grid.maxCells): plan to its nearest point inside,
  // one cell in from the edge; replans move the window along with the robot.
  const gi0 = cellIndex(pg, goal);
  const beyond = gi0 < 0;
  const gi = beyond ? cellIndex(pg, nearestInside(pg, goal)) : gi0;
  const windowNote = (): string =>
    `within the ${(W * res).toFixed(0)} m × ${(H * res).toFixed(0)} m planning window toward the goal ${fmt(goal)}, ${Math.hypot(goal.x - start.x, goal.y - start.y).toFixed(0)} m away`;

  // The start may sit inside the inflated band (noise, or the robot was put there): step
  // out through cells that are not themselves obstacles.
  let prefix: number[] = [si];
  if (!Number.isFinite(cost[si]!)) {
    const esc = nearestCell(W, H, si, (i) => Number.isFinite(cost[i]!), (i) => pg.state[i] !== OCCUPIED, Math.ceil(0.6 / res));
    if (!esc) return { ok: false, code: 'start-blocked', reason: `the robot at ${fmt(start)} is boxed in by obstacles closer than its radius`, expanded: 0, costMap: cm };
    prefix = esc;
  }
  let target = gi;
  let goalMovedM = 0;
  if (!Number.isFinite(cost[gi]!) && beyond) {
    // Not the goal but a waypoint toward it: any open cell near it will do.
    const moved = nearestCell(W, H, gi, (i) => Number.isFinite(cost[i]!), () => true, Math.ceil(BEYOND_SLACK_M / res));
    if (!moved) return { ok: false, code: 'no-path', reason: `no open cell ${windowNote()}`, expanded: 0, costMap: cm };
    target = moved[moved.length - 1]!;
  } else if (!Number.isFinite(cost[gi]!)) {
    const slackSteps = Math.max(1, Math.ceil(q.goalSlack / res));
    const moved = nearestCell(W, H, gi, (i) => Number.isFinite(cost[i]!), () => true, slackSteps);
    if (!moved) {
      const why = pg.state[gi] === OCCUPIED ? 'lies on an obstacle' : `is closer than ${q.inflation.blockedRadius.toFixed(2)} m to an obstacle`;
      return { ok: false, code: 'goal-blocked', reason: `the goal ${fmt(goal)} ${why}`, expanded: 0, costMap: cm };
    }
    target = moved[moved.length - 1]!;
    const end = cellCentre(pg, target);
    goalMovedM = Math.hypot(end.x - goal.x, end.y - goal.y);
  }
  const s0 = prefix[prefix.length - 1]!;
  // Blocking by clearance of a cell or more makes a cut corner safe (a-star.ts).
  const r = aStar(cost, W, H, s0, target, res, q.inflation.blockedRadius >= res);
  if (!r.path) {
    return {
      ok: false,
      code: 'no-path',
      reason: beyond
        ? `no path through free or unknown space from ${fmt(start)} ${windowNote()} (searched ${r.expanded} cells of ${res} m)`
        : `no path through free or unknown space from ${fmt(start)} to the goal ${fmt(goal)} (searched ${r.expanded} cells of ${res} m)`,
      expanded: r.expanded,
      costMap: cm,
    };
  }
  const cells = prefix.slice(0, -1).concat(r.path);
  const path = shortcutPath(cm, cells, q.preferredClearance);
  // Start exactly at the robot and end exactly at the goal when the goal cell itself is open
  // (both in one cell: two points, or the goal would overwrite the start).
  if (path.length === 1) path.push({ ...path[0]! });
  path[0] = { x: start.x, y: start.y };
  if (target === gi && !beyond) path[path.length - 1] = { x: goal.x, y: goal.y };
  return { ok: true, path, cells, lengthM: pathLength(path), expanded: r.expanded, costMap: cm, goalMovedM, towardGoal: beyond };
}
