/**
 * The grid the planner searches: the SLAM occupancy grid resampled to the planning
 * resolution and padded with unknown space so that the pose, the goal and a border
 * around them always lie inside. Cells are free, unknown or occupied (trinary, like
 * ROS map_server's thresholds).
 */
import type { Point2 } from '../core/pose.js';
import type { OccupancyGrid } from '../core/types.js';

export const FREE = 0;
export const UNKNOWN = 1;
export const OCCUPIED = 2;

export interface PlanningGrid {
  /** Cell edge [m]. */
  resolution: number;
  /** Lower-left corner of cell (0, 0) [m]. */
  originX: number;
  originY: number;
  width: number;
  height: number;
  /** FREE | UNKNOWN | OCCUPIED per cell, row-major. */
  state: Uint8Array;
}

export interface PlanningGridOptions {
  /** Planning cell edge [m]; the map is resampled (max-pooled) to it. */
  resolution: number;
  /** Occupancy [%] at or above which a map cell is an obstacle. */
  occupiedThreshold: number;
  /** Occupancy [%] below which a map cell is free (between the two: unknown). */
  freeThreshold: number;
  /** Unknown border added around the map, pose and goal [m]. */
  padding: number;
  /**
   * Most cells of one planning grid. A goal far beyond the map (a kilometre away across an
   * unexplored scene) would otherwise make every replan allocate and search the whole
   * box between them at 10 cm; past this the grid is a window around the first included point
   * (the robot), and the planner plans toward the goal's nearest point inside it
   * (plan-path.ts). Absent: no limit (the reference path bounds its own window).
   */
  maxCells?: number;
}

/**
 * Cells of the grid planner's grid: 100 m × 100 m at 10 cm (~20 ms of inflation and A* per
 * replan). Every preset and scenario fits whole; a goal beyond it is planned toward through
 * the known map and BEYOND_MAP_M of unknown space, a map larger than it through a window
 * this size around the robot.
 */
export const MAX_PLANNING_CELLS = 1_000_000;

export const DEFAULT_PLANNING_GRID: Readonly<PlanningGridOptions> = Object.freeze({
  // 5 cm is the SLAM grid's own cell; planning at 10 cm keeps A* and the distance transform
  // 4× cheaper and still resolves a 0.8 m door into eight cells.
  resolution: 0.1,
  // ROS map_server's trinary defaults (occupied_thresh 0.65, free_thresh 0.196).
  occupiedThreshold: 65,
  freeThreshold: 20,
  // Room for a path around the known map's edge, so the planner can explore beyond it.
  padding: 1.5,
  maxCells: MAX_PLANNING_CELLS,
});

/** The box the planning grid covers (see toPlanningGrid and PlanningGridOptions.maxCells). */
function planningBox(map: OccupancyGrid, include: readonly Point2[], options: PlanningGridOptions): { minX: number; minY: number; maxX: number; maxY: number } {
  const res = options.resolution;
  let minX = map.originX;
  let minY = map.originY;
  let maxX = map.originX + map.width * map.resolution;
  let maxY = map.originY + map.height * map.resolution;
  if (map.width === 0 || map.height === 0) {
    minX = Infinity;
    minY = Infinity;
    maxX = -Infinity;
    maxY = -Infinity;
  }
  const grow = (p: Point2): void => {
    minX = Math.min(minX, p.x);
    minY = Math.min(minY, p.y);
    maxX = Math.max(maxX, p.x);
    maxY = Math.max(maxY, p.y);
  };
  const map0 = { minX, minY, maxX, maxY };
  for (const p of include) grow(p);
  const pad = options.padding;
  const maxCells = options.maxCells ?? Infinity;
  const centre = include[0];
  if (centre && (maxX - minX + 2 * pad) * (maxY - minY + 2 * pad) > maxCells * res * res) {
    // A goal far beyond what is known: plan over the map and the robot, and only
    // BEYOND_MAP_M into the unknown toward the goal (A* through unknown space at its premium
    // would otherwise search a wide cone of it on every replan).
    [minX, minY, maxX, maxY] = [map0.minX, map0.minY, map0.maxX, map0.maxY];
    grow(centre);
    const reach = { minX: minX - BEYOND_MAP_M, minY: minY - BEYOND_MAP_M, maxX: maxX + BEYOND_MAP_M, maxY: maxY + BEYOND_MAP_M };
    for (const p of include.slice(1)) grow({ x: Math.min(Math.max(p.x, reach.minX), reach.maxX), y: Math.min(Math.max(p.y, reach.minY), reach.maxY) });
  }
  minX -= pad;
  minY -= pad;
  maxX += pad;
  maxY += pad;
  if (centre && (maxX - minX) * (maxY - minY) > maxCells * res * res) {
    // Still too large (a map bigger than the budget): a window around the robot. A long
    // narrow map keeps its length; a wide one becomes a square.
    const area = maxCells * res * res;
    const side = Math.sqrt(area);
    let w = maxX - minX;
    let h = maxY - minY;
    if (w <= side) h = area / w;
    else if (h <= side) w = area / h;
    else w = h = side;
    [minX, maxX] = cropAround(centre.x, minX, maxX, w);
    [minY, maxY] = cropAround(centre.y, minY, maxY, h);
  }
  return { minX, minY, maxX, maxY };
}

/**
 * Resamples `map` to the planning grid. A planning cell is OCCUPIED if any map cell in it is,
 * else FREE if any is free, else UNKNOWN: obstacles are never lost by resampling.
 */
export function toPlanningGrid(
  map: OccupancyGrid,
  include: readonly Point2[],
  options: PlanningGridOptions = DEFAULT_PLANNING_GRID,
): PlanningGrid {
  const res = options.resolution;
  const { minX, minY, maxX, maxY } = planningBox(map, include, options);
  // Align planning cells to the map's cells so that resampling is a clean max-pool.
  const ax = map.originX;
  const ay = map.originY;
  const originX = ax + Math.floor((minX - ax) / res) * res;
  const originY = ay + Math.floor((minY - ay) / res) * res;
  const width = Math.max(1, Math.ceil((maxX - originX) / res));
  const height = Math.max(1, Math.ceil((maxY - originY) / res));
  const state = new Uint8Array(width * height).fill(UNKNOWN);

  const mres = map.resolution;
  const occT = options.occupiedThreshold;
  const freeT = options.freeThreshold;
  for (let my = 0; my < map.height; my++) {
    const cy = Math.floor((map.originY + (my + 0.5) * mres - originY) / res);
    if (cy < 0 || cy >= height) continue;
    const mrow = my * map.width;
    const prow = cy * width;
    for (let mx = 0; mx < map.width; mx++) {
      const v = map.data[mrow + mx]!;
      if (v < 0) continue;
      const cx = Math.floor((map.originX + (mx + 0.5) * mres - originX) / res);
      if (cx < 0 || cx >= width) continue;
      const i = prow + cx;
      if (v >= occT) state[i] = OCCUPIED;
      else if (v < freeT && state[i] === UNKNOWN) state[i] = FREE;
    }
  }
  return { resolution: res, originX, originY, width, height, state };
}

/** How far past the map (and the robot) the grid reaches toward a goal beyond the cell budget [m]. */
export const BEYOND_MAP_M = 10;

/** [lo, hi] cut to `len` around c, staying inside [lo, hi] (c is inside it). */
function cropAround(c: number, lo: number, hi: number, len: number): [number, number] {
  if (hi - lo <= len) return [lo, hi];
  const a = Math.min(Math.max(c - len / 2, lo), hi - len);
  return [a, a + len];
}

/** Index of the cell containing p, or -1 outside the grid. */
export function cellIndex(g: PlanningGrid, p: Point2): number {
  const cx = Math.floor((p.x - g.originX) / g.resolution);
  const cy = Math.floor((p.y - g.originY) / g.resolution);
  if (cx < 0 || cy < 0 || cx >= g.width || cy >= g.height) return -1;
  return cy * g.width + cx;
}

/** Centre of cell i [m]. */
export function cellCentre(g: PlanningGrid, i: number): Point2 {
  const cx = i % g.width;
  const cy = (i - cx) / g.width;
  return { x: g.originX + (cx + 0.5) * g.resolution, y: g.originY + (cy + 0.5) * g.resolution };
}
