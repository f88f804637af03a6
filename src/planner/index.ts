/** Planners (DESIGN.md src/planner): the thesis's bug planner and the grid planner. */
import type { Planner } from '../core/contracts.js';
import type { RobotParams } from '../core/params.js';
import { BugPlanner } from './bug.js';
import { GridPlanner } from './grid.js';

export type PlannerName = 'bug' | 'grid';
export const PLANNER_NAMES: readonly PlannerName[] = ['bug', 'grid'];

export function createPlanner(name: PlannerName, robot: RobotParams, options: Record<string, unknown> = {}): Planner {
  switch (name) {
    case 'bug':
      return new BugPlanner({ ...options, robot });
    case 'grid':
      return new GridPlanner({ ...options, robot });
  }
}

export { BugPlanner, DEFAULT_BUG } from './bug.js';
export { GridPlanner, DEFAULT_GRID_PLANNER } from './grid.js';
