import type { Planner, SlamEngine } from '../../core/contracts.js';
import type { RobotParams } from '../../core/params.js';
import { createPlanner } from '../../planner/index.js';
import { createSlam } from '../../slam/index.js';
import type { PlannerChoice, SlamChoice } from './protocol.js';

/** The planner the user picked, for this robot (same factory as `rumbo sim`). */
export function makePlanner(choice: PlannerChoice, robot: RobotParams): Planner {
  return createPlanner(choice, robot);
}

/** The SLAM engine the user picked, with its defaults (same factory as `rumbo sim` and `rumbo slam`). */
export function makeSlam(choice: SlamChoice): SlamEngine {
  return createSlam(choice, {});
}
