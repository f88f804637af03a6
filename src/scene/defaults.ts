/**
 * The scene defaults, in one place: scenes written in code (presets, scenarios, generated
 * floors) and scene files (src/io/scene/parse.ts) are both completed by `makeScene`.
 * Robot, LDS and noise defaults are the physical models' own (src/core/params.ts).
 */
import {
  DEFAULT_LIDAR,
  DEFAULT_LIDAR_NOISE,
  DEFAULT_ODOMETRY_NOISE,
  DEFAULT_ROBOT,
  type LidarNoise,
  type LidarParams,
  type OdometryNoise,
  type RobotParams,
} from '../core/params.js';
import type { Point2, Pose2 } from '../core/pose.js';
import type { Scene, SceneRoom, Wall } from './types.js';

export const SCENE_FORMAT = 'rumbo-scene';
export const SCENE_VERSION = 1;
/** Seed when a scene gives none (the DESIGN.md example's). */
export const DEFAULT_SCENE_SEED = 1;
export const DEFAULT_SCENE_NAME = 'Untitled scene';

/** What a scene must say (walls, start, goal) and what it may (the rest has defaults). */
export interface SceneSpec {
  name?: string;
  walls: readonly (readonly [number, number, number, number])[];
  start: Pose2;
  goal: Point2;
  robot?: Partial<RobotParams>;
  lidar?: Partial<LidarParams>;
  noise?: { lidar?: Partial<LidarNoise>; odometry?: Partial<OdometryNoise> };
  seed?: number;
  rooms?: readonly SceneRoom[];
}

/**
 * A complete Scene from a spec: defaults filled in, everything copied (the result shares
 * no object with the spec or the defaults, so a caller may edit it freely).
 */
export function makeScene(spec: SceneSpec): Scene {
  const scene: Scene = {
    format: SCENE_FORMAT,
    version: SCENE_VERSION,
    name: spec.name ?? DEFAULT_SCENE_NAME,
    walls: spec.walls.map((w): Wall => [w[0], w[1], w[2], w[3]]),
    start: { x: spec.start.x, y: spec.start.y, theta: spec.start.theta },
    goal: { x: spec.goal.x, y: spec.goal.y },
    robot: { ...DEFAULT_ROBOT, ...spec.robot },
    lidar: { ...DEFAULT_LIDAR, ...spec.lidar },
    noise: {
      lidar: { ...DEFAULT_LIDAR_NOISE, ...spec.noise?.lidar },
      odometry: { ...DEFAULT_ODOMETRY_NOISE, ...spec.noise?.odometry },
    },
    seed: spec.seed ?? DEFAULT_SCENE_SEED,
  };
  if (spec.rooms) scene.rooms = spec.rooms.map((r) => ({ name: r.name, x: r.x, y: r.y }));
  return scene;
}
