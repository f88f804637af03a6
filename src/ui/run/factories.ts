import type { Planner, SlamEngine } from '../../core/contracts.js';
import type { LidarNoise, RobotParams } from '../../core/params.js';
import { createPlanner, type PlannerName } from '../../planner/index.js';
import { createSlam, sensorNoiseOptions, type SlamName } from '../../slam/index.js';

/** The planner the user picked, for this robot (same factory as `rumbo sim`). */
export function makePlanner(choice: PlannerName, robot: RobotParams): Planner {
  return createPlanner(choice, robot);
}

/**
 * The SLAM engine the user picked, with its defaults (same factory as `rumbo sim` and `rumbo slam`),
 * told the scene's laser noise when there is a scene (not for a log: it says nothing of its laser).
 */
export function makeSlam(choice: SlamName, lidarNoise?: LidarNoise): SlamEngine {
  return createSlam(choice, lidarNoise ? sensorNoiseOptions(choice, lidarNoise) : {});
}
