/**
 * The reference for path efficiency: the shortest collision-free path on the TRUE map
 * (the scene's walls rasterised), with the same inflation the grid planner uses (body
 * radius + margin; the tight margin where only a narrow passage leads to the goal) and no
 * proximity or unknown costs. Any-angle (A* + shortcutting), so within a few per cent of the
 * true shortest path of a disc of that radius.
 *
 * The work follows the path, not the scene's bounding box: the walls are rasterised only in a
 * window around start and goal (their box, 1 m + twice the clearance a side, the walls' raster
 * reaching the clearance + two cells past it), which grows until it holds the ellipse of every point p with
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
import type { Scene } from '../scene/types.js';
import { DEFAULT_GRID_PLANNER } from '../planner/grid.js';
import type { CostMap } from '../planner/inflation.js';
import { planPath, type PlanQuery, type PlanResult } from '../planner/plan-path.js';
import { boxOf, clip, contains, ellipseBox, enclosed, grow, rasterizeBox, type Box } from './shortest-window.js';

export interface ShortestOptions {
  robot: RobotParams;
  margin: number;
  /** Tried when no path keeps `margin`: the planner's tight margin (a passage narrower than comfortable). */
  tightMargin: number;
  /** Cell edge of the true-map raster and of the search [m]. */
  resolution: number;
}

export const DEFAULT_SHORTEST: Readonly<ShortestOptions> = Object.freeze({
  robot: DEFAULT_ROBOT,
  margin: DEFAULT_GRID_PLANNER.margin,
  tightMargin: DEFAULT_GRID_PLANNER.tightMargin,
  // The planner's own cell: the reference is neither helped nor penalised by the raster.
  resolution: 0.05,
});

/** Cells of the largest window searched (~50 bytes each through raster, inflation and A*: 100 MB). */
export const MAX_SHORTEST_CELLS = 2_000_000;
/** Coarsest cell the reference is computed at [m]: a 0.6 m door still has free cells at 20 cm. */
export const MAX_SHORTEST_RESOLUTION = 0.2;
/** Room around the walls' box (as the planner's map padding) [m]. */
const SCENE_PADDING = 0.5;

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
  const grid = { resolution: MAX_SHORTEST_RESOLUTION, originX: box.minX, originY: box.minY, width: 0, height: 0, state: new Uint8Array(0), points: new Map() };
  const costMap: CostMap = { grid, clearance: new Float32Array(0), cost: new Float32Array(0), relaxed: new Uint8Array(0), options: q.inflation };
  const reason = `the reference path was not computed: its search window grew to ${w} m × ${h} m, more than ${MAX_SHORTEST_CELLS} cells of ${MAX_SHORTEST_RESOLUTION} m`;
  return { ok: false, code: 'no-path', reason, expanded: 0, costMap };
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
  const r = windowed(scene, start, goal, opts.robot.bodyRadius + opts.margin, opts.resolution);
  return r.ok || r.code !== 'no-path' ? r : windowed(scene, start, goal, opts.robot.bodyRadius + opts.tightMargin, opts.resolution);
}

/** The same, with the scene's map-frame walls (map = inverse(scene.start) ⊕ world). */
export function mapFrameOf(scene: Scene): Pose2 {
  return inverse(scene.start);
}
