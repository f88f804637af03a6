import type { Planner, SlamEngine } from '../../core/contracts.js';
import type { RobotParams } from '../../core/params.js';
import { GridPlanner } from '../../planner/grid.js';
import { createSlam } from '../../slam/index.js';
import type { PlannerChoice, SlamChoice } from './protocol.js';

/**
 * Planner modules that may or may not be in this build (each issue lands on its own): found by
 * file name so the app builds either way, and says which one is missing if the user picks it.
 */
const plannerModules = import.meta.glob<Record<string, unknown>>('../../planner/bug*.ts', { eager: true });

type PlannerCtor = new (options: { robot: RobotParams } & Record<string, unknown>) => Planner;

function findBugPlanner(): PlannerCtor | null {
  for (const mod of Object.values(plannerModules)) {
    const c = mod.BugPlanner;
    if (typeof c === 'function') return c as PlannerCtor;
  }
  return null;
}

export function makePlanner(choice: PlannerChoice, robot: RobotParams): Planner {
  if (choice === 'grid') return new GridPlanner({ robot });
  const Bug = findBugPlanner();
  if (!Bug) throw new Error('the bug planner is not in this build yet; choose the grid planner');
  return new Bug({ robot });
}

export function makeSlam(choice: SlamChoice, robot: RobotParams): SlamEngine {
  void robot;
  return createSlam(choice, {});
}
