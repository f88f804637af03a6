import type { Planner, SlamEngine } from '../../core/contracts.js';
import type { RobotParams } from '../../core/params.js';
import { createPlanner, type PlannerName } from '../../planner/index.js';
import { createSlam, type SlamName } from '../../slam/index.js';

/** The planner the user picked, for this robot (same factory as `rumbo sim`). */
export function makePlanner(choice: PlannerName, robot: RobotParams): Planner {
  return createPlanner(choice, robot);
}

/** The SLAM engine the user picked, with its defaults (same factory as `rumbo sim` and `rumbo slam`). */
export function makeSlam(choice: SlamName): SlamEngine {
  return createSlam(choice, {});
}
