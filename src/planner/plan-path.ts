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
import { OCCUPIED, cellIndex, toPlanningGrid, type PlanningGrid, type PlanningGridOptions } from './planning-grid.js';
import { pathLength, shortcutPath } from './shortcut.js';

export interface PlanQuery {
  inflation: InflationOptions;
  grid: PlanningGridOptions;
  /** Shortcuts keep at least this clearance where the grid path had it [m]. */
  preferredClearance: number;
  /** A goal inside the inflated zone is moved to the nearest open cell within this radius [m]. */
  goalSlack: number;
}

export type PlanResult =
  | { ok: true; path: Point2[]; cells: number[]; lengthM: number; expanded: number; costMap: CostMap; goalMovedM: number }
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
  return searchPath(prepareGrid(map, start, goal, q.grid, scans), start, goal, q);
}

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
  const gi = cellIndex(pg, goal);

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
  if (!Number.isFinite(cost[gi]!)) {
    const slackSteps = Math.max(1, Math.ceil(q.goalSlack / res));
    const moved = nearestCell(W, H, gi, (i) => Number.isFinite(cost[i]!), () => true, slackSteps);
    if (!moved) {
      const why = pg.state[gi] === OCCUPIED ? 'lies on an obstacle' : `is closer than ${q.inflation.blockedRadius.toFixed(2)} m to an obstacle`;
      return { ok: false, code: 'goal-blocked', reason: `the goal ${fmt(goal)} ${why}`, expanded: 0, costMap: cm };
    }
    target = moved[moved.length - 1]!;
    goalMovedM = Math.hypot(((target % W) - (gi % W)) * res, (Math.floor(target / W) - Math.floor(gi / W)) * res);
  }
  const s0 = prefix[prefix.length - 1]!;
  // Blocking by clearance of a cell or more makes a cut corner safe (a-star.ts).
  const r = aStar(cost, W, H, s0, target, res, q.inflation.blockedRadius >= res);
  if (!r.path) {
    return {
      ok: false,
      code: 'no-path',
      reason: `no path through free or unknown space from ${fmt(start)} to the goal ${fmt(goal)} (searched ${r.expanded} cells of ${res} m)`,
      expanded: r.expanded,
      costMap: cm,
    };
  }
  const cells = prefix.slice(0, -1).concat(r.path);
  const path = shortcutPath(cm, cells, q.preferredClearance);
  // Start exactly at the robot and end exactly at the goal when the goal cell itself is open.
  path[0] = { x: start.x, y: start.y };
  if (target === gi) path[path.length - 1] = { x: goal.x, y: goal.y };
  return { ok: true, path, cells, lengthM: pathLength(path), expanded: r.expanded, costMap: cm, goalMovedM };
}
