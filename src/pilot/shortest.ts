/**
 * The reference for path efficiency: the shortest collision-free path on the TRUE map
 * (the scene's walls rasterised), with the same inflation the grid planner uses (body
 * radius + margin; the tight margin where only a narrow passage leads to the goal) and no
 * proximity or unknown costs. Any-angle (A* + shortcutting), so within a few per cent of the
 * true shortest path of a disc of that radius.
 */
import type { Point2, Pose2 } from '../core/pose.js';
import { inverse } from '../core/pose.js';
import { DEFAULT_ROBOT, type RobotParams } from '../core/params.js';
import type { Scene } from '../scene/types.js';
import { DEFAULT_GRID_PLANNER } from '../planner/grid.js';
import { planPath, type PlanResult } from '../planner/plan-path.js';
import { rasterizeWalls } from '../planner/rasterize.js';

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

/** Shortest path in the scene's WORLD frame from `start` to `goal` (defaults: the scene's). */
export function shortestPath(scene: Scene, o: Partial<ShortestOptions> = {}, start: Pose2 = scene.start, goal: Point2 = scene.goal): PlanResult {
  const opts = { ...DEFAULT_SHORTEST, robot: scene.robot, ...o };
  const grid = rasterizeWalls(scene.walls, opts.resolution, { x: 0, y: 0, theta: 0 }, 0.5);
  const search = (margin: number): PlanResult => {
    const blocked = opts.robot.bodyRadius + margin;
    return planPath(grid, start, goal, {
      inflation: { blockedRadius: blocked, costRadius: blocked, proximityWeight: 0, unknownPenalty: 0 },
      grid: { resolution: opts.resolution, occupiedThreshold: 65, freeThreshold: 20, padding: 0.5 },
      preferredClearance: blocked,
      goalSlack: DEFAULT_GRID_PLANNER.goalTolerance,
    });
  };
  const r = search(opts.margin);
  return r.ok || r.code !== 'no-path' ? r : search(opts.tightMargin);
}

/** The same, with the scene's map-frame walls (map = inverse(scene.start) ⊕ world). */
export function mapFrameOf(scene: Scene): Pose2 {
  return inverse(scene.start);
}
