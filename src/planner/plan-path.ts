/**
 * One planning query on an occupancy grid: resample, inflate, search, shortcut. Shared
 * by GridPlanner (on the SLAM map) and the metrics (shortest path on the true map with
 * the same inflation).
 */
import type { Point2 } from '../core/pose.js';
import type { OccupancyGrid } from '../core/types.js';
import { aStar } from './a-star.js';
import { inflate, type CostMap, type InflationOptions } from './inflation.js';
import { nearestCell } from './nearest-cell.js';
import { OCCUPIED, cellIndex, toPlanningGrid, type PlanningGrid, type PlanningGridOptions } from './planning-grid.js';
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
      lengthM: number;
      expanded: number;
      costMap: CostMap;
      goalMovedM: number;
      /** The goal lies beyond the grid (PlanningGridOptions.maxCells): the path ends at a waypoint toward it. */
      towardGoal: boolean;
    }
  | { ok: false; code: 'start-blocked' | 'goal-blocked' | 'no-path'; reason: string; expanded: number; costMap: CostMap };

/**
 * `obstacles`: extra obstacle points [x0, y0, x1, y1, …] in the map frame, marked occupied on
 * top of the map (the latest scan's returns: what the robot sees now counts even if the map
 * missed it, like a costmap's obstacle layer).
 */
export function planPath(map: OccupancyGrid, start: Point2, goal: Point2, q: PlanQuery, obstacles?: Float64Array): PlanResult {
  const pg = toPlanningGrid(map, [start, goal], q.grid);
  if (obstacles) {
    for (let k = 0; k + 1 < obstacles.length; k += 2) {
      const i = cellIndex(pg, { x: obstacles[k]!, y: obstacles[k + 1]! });
      if (i >= 0) pg.state[i] = OCCUPIED;
    }
  }
  const cm = inflate(pg, q.inflation);
  const { cost } = cm;
  const W = pg.width;
  const H = pg.height;
  const res = pg.resolution;
  const si = cellIndex(pg, start);
  const fmt = (p: Point2): string => `(${p.x.toFixed(2)}, ${p.y.toFixed(2)})`;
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
    goalMovedM = Math.hypot(((target % W) - (gi % W)) * res, (Math.floor(target / W) - Math.floor(gi / W)) * res);
  }
  const s0 = prefix[prefix.length - 1]!;
  const r = aStar(cost, W, H, s0, target, res);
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
  // Start exactly at the robot and end exactly at the goal when the goal cell itself is open.
  path[0] = { x: start.x, y: start.y };
  if (target === gi && !beyond) path[path.length - 1] = { x: goal.x, y: goal.y };
  return { ok: true, path, lengthM: pathLength(path), expanded: r.expanded, costMap: cm, goalMovedM, towardGoal: beyond };
}
