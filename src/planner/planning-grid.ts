/**
 * The grid the planner searches: the SLAM occupancy grid resampled to the planning
 * resolution and padded with unknown space so that the pose, the goal and a border
 * around them always lie inside. Cells are free, unknown or occupied (trinary, like
 * ROS map_server's thresholds). An occupied cell stands for an obstacle at its centre,
 * unless `points` holds where in the cell the obstacle really is (the returns of recent
 * scans, src/planner/evidence.ts): clearance is measured to those points, so a gap keeps
 * its width to within the scans' own precision rather than a cell's.
 */
import type { Point2 } from '../core/pose.js';
import type { GridExtent, OccupancyGrid } from '../core/types.js';

export const FREE = 0;
export const UNKNOWN = 1;
export const OCCUPIED = 2;

export interface PlanningGrid extends GridExtent {
  /** FREE | UNKNOWN | OCCUPIED per cell, row-major. */
  state: Uint8Array;
  /**
   * Obstacle points [x0, y0, x1, y1, …] (map frame) of occupied cells whose obstacle is known
   * more precisely than "somewhere near the centre": cell index → points in that cell
   * (addObstaclePoint keeps eight, repeated when fewer).
   */
  points: Map<number, number[]>;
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
   * box between them at 5 cm; past this the grid is a window around the first included point
   * (the robot), and the planner plans toward the goal's nearest point inside it
   * (plan-path.ts). Absent: no limit (the reference path bounds its own window).
   */
  maxCells?: number;
}

/**
 * Cells of the grid planner's grid: 50 m × 50 m at its 5 cm cell (tens of ms of clearance and A* per
 * replan). Every preset and scenario fits whole; a goal beyond it is planned toward through
 * the known map and BEYOND_MAP_M of unknown space, a map larger than it through a window
 * this size around the robot.
 */
export const MAX_PLANNING_CELLS = 1_000_000;

export const DEFAULT_PLANNING_GRID: Readonly<PlanningGridOptions> = Object.freeze({
  // The SLAM grids' own 5 cm cell: resampling to 10 cm cost a 0.6 m door up to 0.2 m of its
  // width (max-pooling plus the cell lattice), enough to close it for a 0.3 m robot.
  resolution: 0.05,
  // ROS map_server's trinary defaults (occupied_thresh 0.65, free_thresh 0.196).
  occupiedThreshold: 65,
  freeThreshold: 20,
  // Room for a path around the known map's edge, so the planner can explore beyond it.
  padding: 1.5,
  maxCells: MAX_PLANNING_CELLS,
});

/** The box the planning grid covers (see toPlanningGrid and PlanningGridOptions.maxCells), for cells of `res`. */
function planningBox(map: OccupancyGrid, include: readonly Point2[], options: PlanningGridOptions, res: number): { minX: number; minY: number; maxX: number; maxY: number } {
  // The known part of the map: a map's array may carry metres of unknown margin (a line map's
  // free layer grows 4 m at a time), and every planning cell costs in every search.
  let { minX, minY, maxX, maxY } = knownBounds(map);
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
 * else FREE if any is free, else UNKNOWN: obstacles are never lost by resampling. The cell is
 * never finer than the map's (a finer lattice would leave holes between the map's cells).
 */
export function toPlanningGrid(
  map: OccupancyGrid,
  include: readonly Point2[],
  options: PlanningGridOptions = DEFAULT_PLANNING_GRID,
): PlanningGrid {
  const res = map.width > 0 ? Math.max(options.resolution, map.resolution) : options.resolution;
  const { minX, minY, maxX, maxY } = planningBox(map, include, options, res);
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
  return { resolution: res, originX, originY, width, height, state, points: new Map() };
}

/** The bounding box [m] of the map's known cells (all infinite when it has none). */
function knownBounds(map: OccupancyGrid): { minX: number; minY: number; maxX: number; maxY: number } {
  let x0 = map.width;
  let y0 = map.height;
  let x1 = -1;
  let y1 = -1;
  for (let y = 0; y < map.height; y++) {
    const row = y * map.width;
    let first = -1;
    let last = -1;
    for (let x = 0; x < map.width; x++) {
      if (map.data[row + x]! < 0) continue;
      if (first < 0) first = x;
      last = x;
    }
    if (first < 0) continue;
    if (first < x0) x0 = first;
    if (last > x1) x1 = last;
    if (y < y0) y0 = y;
    y1 = y;
  }
  if (x1 < 0) return { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  const r = map.resolution;
  return { minX: map.originX + x0 * r, minY: map.originY + y0 * r, maxX: map.originX + (x1 + 1) * r, maxY: map.originY + (y1 + 1) * r };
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
  // Written so that a NaN coordinate is outside too (a NaN index would pass every `< 0` check).
  if (!(cx >= 0 && cy >= 0 && cx < g.width && cy < g.height)) return -1;
  return cy * g.width + cx;
}

/** Directions in which addObstaclePoint keeps a cell's extreme point: ±x, ±y and both diagonals. */
const EXTREME_DIRS = [1, 0, -1, 0, 0, 1, 0, -1, 1, 1, -1, -1, 1, -1, -1, 1];

/**
 * Marks the cell containing (x, y) occupied with an obstacle exactly there; false outside the
 * grid. A cell keeps, of the points it is given, the farthest in each of eight directions
 * (EXTREME_DIRS): the nearest of them to anything outside the cell is within a few millimetres
 * of the nearest of all (at 5 cm cells, at most 5 cm · (1 − cos 22.5°) = 4 mm).
 */
export function addObstaclePoint(g: PlanningGrid, x: number, y: number): boolean {
  const i = cellIndex(g, { x, y });
  if (i < 0) return false;
  if (g.state[i] !== OCCUPIED) g.points.delete(i);
  g.state[i] = OCCUPIED;
  const e = g.points.get(i);
  if (!e) {
    g.points.set(i, [x, y, x, y, x, y, x, y, x, y, x, y, x, y, x, y]);
    return true;
  }
  for (let k = 0; k < 16; k += 2) {
    const dx = EXTREME_DIRS[k]!;
    const dy = EXTREME_DIRS[k + 1]!;
    if (x * dx + y * dy > e[k]! * dx + e[k + 1]! * dy) {
      e[k] = x;
      e[k + 1] = y;
    }
  }
  return true;
}

/** Centre of cell i [m]. */
export function cellCentre(g: PlanningGrid, i: number): Point2 {
  const cx = i % g.width;
  const cy = (i - cx) / g.width;
  return { x: g.originX + (cx + 0.5) * g.resolution, y: g.originY + (cy + 0.5) * g.resolution };
}
