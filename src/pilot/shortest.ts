/**
 * The reference for path efficiency: the shortest collision-free path on the TRUE map
 * (the scene's walls rasterised), with the same inflation the grid planner uses (body
 * radius + margin) and no proximity or unknown costs. Any-angle (A* + shortcutting), so
 * within a few per cent of the true shortest path of a disc of that radius.
 *
 * The work follows the path, not the scene's bounding box: the walls are rasterised only in a
 * window around start and goal, which grows until it holds the ellipse of every point p with
 * |p − start| + |p − goal| ≤ the length found (no shorter path can leave it), or the whole
 * scene. When there is no path in a window, it grows only if both the start's and the goal's
 * free regions reach its edge: an enclosed goal is known unreachable from the first window that
 * holds its enclosure. A window larger than MAX_SHORTEST_CELLS at 5 cm is searched at a coarser
 * cell (up to MAX_SHORTEST_RESOLUTION); beyond that the reference is not computed (`ok: false`,
 * said why). Four walls a kilometre apart with the goal a metre away cost a few thousand cells.
 */
import type { Point2, Pose2 } from '../core/pose.js';
import { inverse } from '../core/pose.js';
import { DEFAULT_ROBOT, type RobotParams } from '../core/params.js';
import type { OccupancyGrid } from '../core/types.js';
import type { Scene, Wall } from '../scene/types.js';
import { DEFAULT_GRID_PLANNER } from '../planner/grid.js';
import type { CostMap } from '../planner/inflation.js';
import { planPath, type PlanQuery, type PlanResult } from '../planner/plan-path.js';

export interface ShortestOptions {
  robot: RobotParams;
  margin: number;
  /** Cell edge of the true-map raster and of the search [m]. */
  resolution: number;
}

export const DEFAULT_SHORTEST: Readonly<ShortestOptions> = Object.freeze({
  robot: DEFAULT_ROBOT,
  margin: DEFAULT_GRID_PLANNER.margin,
  // Finer than the planner's 10 cm so the reference is not penalised by the raster.
  resolution: 0.05,
});

/** Cells of the largest window searched (~50 bytes each through raster, inflation and A*: 100 MB). */
export const MAX_SHORTEST_CELLS = 2_000_000;
/** Coarsest cell the reference is computed at [m]: a 0.6 m door still has free cells at 20 cm. */
export const MAX_SHORTEST_RESOLUTION = 0.2;
/** Room around the walls' box (as the planner's map padding) [m]. */
const SCENE_PADDING = 0.5;

interface Box {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

const contains = (a: Box, b: Box): boolean => a.minX <= b.minX && a.minY <= b.minY && a.maxX >= b.maxX && a.maxY >= b.maxY;
const clip = (a: Box, b: Box): Box => ({ minX: Math.max(a.minX, b.minX), minY: Math.max(a.minY, b.minY), maxX: Math.min(a.maxX, b.maxX), maxY: Math.min(a.maxY, b.maxY) });
const grow = (b: Box, m: number): Box => ({ minX: b.minX - m, minY: b.minY - m, maxX: b.maxX + m, maxY: b.maxY + m });

function boxOf(points: readonly Point2[], walls: readonly Wall[]): Box {
  const b = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  const add = (x: number, y: number): void => {
    b.minX = Math.min(b.minX, x);
    b.minY = Math.min(b.minY, y);
    b.maxX = Math.max(b.maxX, x);
    b.maxY = Math.max(b.maxY, y);
  };
  for (const p of points) add(p.x, p.y);
  for (const w of walls) {
    add(w[0], w[1]);
    add(w[2], w[3]);
  }
  return b;
}

/** The box around the ellipse of points whose distances to a and b sum to at most `sum`. */
function ellipseBox(a: Point2, b: Point2, sum: number): Box {
  const cx = (a.x + b.x) / 2;
  const cy = (a.y + b.y) / 2;
  const half = Math.max(sum, Math.hypot(b.x - a.x, b.y - a.y)) / 2;
  const focal = Math.hypot(b.x - a.x, b.y - a.y) / 2;
  const minor = Math.sqrt(Math.max(0, half * half - focal * focal));
  const phi = Math.atan2(b.y - a.y, b.x - a.x);
  const c = Math.cos(phi);
  const s = Math.sin(phi);
  const hx = Math.hypot(half * c, minor * s);
  const hy = Math.hypot(half * s, minor * c);
  return { minX: cx - hx, minY: cy - hy, maxX: cx + hx, maxY: cy + hy };
}

/** Liang–Barsky: the part of the segment inside the box, or null. */
function clipSegment(w: Wall, b: Box): [number, number, number, number] | null {
  const [x1, y1, x2, y2] = w;
  const dx = x2 - x1;
  const dy = y2 - y1;
  let t0 = 0;
  let t1 = 1;
  for (const [p, q] of [
    [-dx, x1 - b.minX],
    [dx, b.maxX - x1],
    [-dy, y1 - b.minY],
    [dy, b.maxY - y1],
  ] as const) {
    if (p === 0) {
      if (q < 0) return null;
    } else {
      const t = q / p;
      if (p < 0) t0 = Math.max(t0, t);
      else t1 = Math.min(t1, t);
      if (t0 > t1) return null;
    }
  }
  return [x1 + t0 * dx, y1 + t0 * dy, x1 + t1 * dx, y1 + t1 * dy];
}

/** The walls inside `box` as an occupancy grid of `res` cells (all other cells free), aligned to multiples of res. */
function rasterizeBox(walls: readonly Wall[], box: Box, res: number): OccupancyGrid {
  const originX = Math.floor(box.minX / res) * res;
  const originY = Math.floor(box.minY / res) * res;
  const width = Math.max(1, Math.ceil((box.maxX - originX) / res));
  const height = Math.max(1, Math.ceil((box.maxY - originY) / res));
  const data = new Int8Array(width * height);
  for (const w of walls) {
    const c = clipSegment(w, box);
    if (!c) continue;
    const [x1, y1, x2, y2] = c;
    const steps = Math.max(1, Math.ceil(Math.hypot(x2 - x1, y2 - y1) / (res * 0.25)));
    for (let k = 0; k <= steps; k++) {
      const t = k / steps;
      const cx = Math.floor((x1 + (x2 - x1) * t - originX) / res);
      const cy = Math.floor((y1 + (y2 - y1) * t - originY) / res);
      if (cx >= 0 && cy >= 0 && cx < width && cy < height) data[cy * width + cx] = 100;
    }
  }
  return { resolution: res, originX, originY, width, height, data };
}

function query(blocked: number, res: number): PlanQuery {
  return {
    inflation: { blockedRadius: blocked, costRadius: blocked, proximityWeight: 0, unknownPenalty: 0 },
    grid: { resolution: res, occupiedThreshold: 65, freeThreshold: 20, padding: 0.5 },
    preferredClearance: blocked,
    goalSlack: DEFAULT_GRID_PLANNER.goalTolerance,
  };
}

function tooLarge(box: Box, q: PlanQuery): PlanResult {
  const w = (box.maxX - box.minX).toFixed(0);
  const h = (box.maxY - box.minY).toFixed(0);
  const grid = { resolution: MAX_SHORTEST_RESOLUTION, originX: box.minX, originY: box.minY, width: 0, height: 0, state: new Uint8Array(0) };
  const costMap = { grid, clearance: new Float32Array(0), cost: new Float32Array(0), options: q.inflation };
  const reason = `the reference path was not computed: its search window grew to ${w} m × ${h} m, more than ${MAX_SHORTEST_CELLS} cells of ${MAX_SHORTEST_RESOLUTION} m`;
  return { ok: false, code: 'no-path', reason, expanded: 0, costMap };
}

/**
 * Whether the open cells reachable from p (8-connected, as A* moves) stay off the grid's
 * border: then nothing outside the window can connect p to anything.
 */
function enclosed(cm: CostMap, p: Point2): boolean {
  const { width: W, height: H, resolution: res, originX, originY } = cm.grid;
  const cx = Math.floor((p.x - originX) / res);
  const cy = Math.floor((p.y - originY) / res);
  if (cx < 0 || cy < 0 || cx >= W || cy >= H) return false;
  const open = (i: number): boolean => Number.isFinite(cm.cost[i]!);
  const start = cy * W + cx;
  // A start or goal on a blocked cell is planPath's own answer (start-/goal-blocked), not this one.
  if (!open(start)) return false;
  const seen = new Uint8Array(W * H);
  const stack = [start];
  seen[start] = 1;
  while (stack.length > 0) {
    const i = stack.pop()!;
    const x = i % W;
    const y = (i - x) / W;
    if (x === 0 || y === 0 || x === W - 1 || y === H - 1) return false;
    for (let dy = -1; dy <= 1; dy++)
      for (let dx = -1; dx <= 1; dx++) {
        const j = i + dy * W + dx;
        if (!seen[j] && open(j)) {
          seen[j] = 1;
          stack.push(j);
        }
      }
  }
  return true;
}

/** The windowed search (see the file's comment) for a disc of clearance `blocked` [m]. */
function windowed(scene: Scene, start: Point2, goal: Point2, blocked: number, resolution: number): PlanResult {
  const sceneBox = grow(boxOf([start, goal], scene.walls), SCENE_PADDING);
  // Walls just outside the window still inflate cells inside it.
  const reach = blocked + 2 * resolution;
  let box = clip(grow(boxOf([start, goal], []), 1 + 2 * blocked), sceneBox);
  for (;;) {
    const area = (box.maxX - box.minX + 2 * reach) * (box.maxY - box.minY + 2 * reach);
    const res = Math.max(resolution, Math.sqrt(area / MAX_SHORTEST_CELLS));
    const q = query(blocked, res);
    if (res > Math.max(resolution, MAX_SHORTEST_RESOLUTION)) return tooLarge(box, q);
    const r = planPath(rasterizeBox(scene.walls, grow(box, reach), res), start, goal, q);
    const whole = contains(box, sceneBox);
    if (whole || (!r.ok && r.code !== 'no-path')) return r;
    if (!r.ok && (enclosed(r.costMap, start) || enclosed(r.costMap, goal))) return r;
    const needed = r.ok ? ellipseBox(start, goal, r.lengthM * 1.02 + 2 * res) : grow(box, Math.max(box.maxX - box.minX, box.maxY - box.minY) / 2);
    if (r.ok && contains(box, needed)) return r;
    // At least 1.5× larger each round, so the rounds cost a geometric series of the last one.
    const w = box.maxX - box.minX;
    const h = box.maxY - box.minY;
    box = clip({ minX: Math.min(needed.minX, box.minX - w / 4), minY: Math.min(needed.minY, box.minY - h / 4), maxX: Math.max(needed.maxX, box.maxX + w / 4), maxY: Math.max(needed.maxY, box.maxY + h / 4) }, sceneBox);
  }
}

/** Shortest path in the scene's WORLD frame from `start` to `goal` (defaults: the scene's). */
export function shortestPath(scene: Scene, o: Partial<ShortestOptions> = {}, start: Pose2 = scene.start, goal: Point2 = scene.goal): PlanResult {
  const opts = { ...DEFAULT_SHORTEST, robot: scene.robot, ...o };
  return windowed(scene, start, goal, opts.robot.bodyRadius + opts.margin, opts.resolution);
}

/** The same, with the scene's map-frame walls (map = inverse(scene.start) ⊕ world). */
export function mapFrameOf(scene: Scene): Pose2 {
  return inverse(scene.start);
}
