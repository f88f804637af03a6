import type { Point2, Pose2 } from '../../core/pose.js';
import type { LidarParams, NoiseParams, RobotParams } from '../../core/params.js';

/**
 * A rumbo-scene v1 file, after validation and defaults (DESIGN.md "File formats").
 * Coordinates are in the world frame [m]. The SLAM map frame is the start pose's frame:
 * world → map is inverse(start) (thesis 4.2: the start pose is the origin).
 */
export interface Scene {
  format: 'rumbo-scene';
  version: 1;
  name: string;
  /** Walls as [x1, y1, x2, y2] in the world frame [m]. */
  walls: [number, number, number, number][];
  start: Pose2;
  goal: Point2;
  robot: RobotParams;
  lidar: LidarParams;
  noise: NoiseParams;
  seed: number;
  /** Optional labelled areas (e.g. the seed floor's rooms 1–3), for presets and the UI. */
  rooms?: { name: string; x: number; y: number }[];
}

/** One validation problem: where (a JSON path like `walls[3][2]`) and what. */
export interface SceneError {
  path: string;
  message: string;
}

export type SceneResult = { ok: true; scene: Scene } | { ok: false; errors: SceneError[] };

export function formatSceneError(e: SceneError): string {
  return e.path ? `${e.path}: ${e.message}` : e.message;
}
