import type { Point2, Pose2 } from '../core/pose.js';
import type { LidarParams, NoiseParams, RobotParams } from '../core/params.js';

/** A wall [x1, y1, x2, y2] in the world frame [m]. */
export type Wall = [number, number, number, number];

/** A labelled area (e.g. the seed floor's rooms 1–3), for presets, tours and the UI. */
export interface SceneRoom {
  name: string;
  x: number;
  y: number;
}

/**
 * A rumbo-scene v1, complete (every default filled in; DESIGN.md "File formats").
 * Coordinates are in the world frame [m]. The SLAM map frame is the start pose's frame:
 * world → map is inverse(start) (thesis 4.2: the start pose is the origin).
 */
export interface Scene {
  format: 'rumbo-scene';
  version: 1;
  name: string;
  walls: Wall[];
  start: Pose2;
  goal: Point2;
  robot: RobotParams;
  lidar: LidarParams;
  noise: NoiseParams;
  seed: number;
  rooms?: SceneRoom[];
}
