/**
 * `rumbo sim --scene S [--planner bug|grid] [--slam seed|grid|oracle] [--seed N]
 *  [--max-seconds T] [--out result.json] [--log run.clf]`
 *
 * Closed loop: the Pilot drives a simulated robot from the scene's start to its goal with
 * a SLAM engine and a planner (src/pilot/mission.ts). Prints the result JSON (or writes it
 * to --out); --log writes the run as a CARMEN log with TRUEPOS. S is a preset
 * (seed-floor, office, maze), a generated scenario (rooms-doors, u-trap, maze-6x6,
 * long-corridor, enclosed-goal; see src/scene/scenarios.ts) or a rumbo-scene JSON file.
 */
import { writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { CliError } from './errors.js';
import { loadSceneArg, SceneLoadError } from '../io/scene/load-node.js';
import { isPresetName } from '../scene/presets.js';
import type { Scene } from '../scene/types.js';
import { createCarmenFileWriter } from '../io/carmen/node.js';
import type { CarmenRecord } from '../io/carmen/types.js';
import { MISSION_SLAM_NAMES, runMission, type MissionResult, type MissionSlamName } from '../pilot/mission.js';
import { PLANNER_NAMES, type PlannerName } from '../planner/index.js';
import { getScenario, isScenarioName, SCENARIO_NAMES } from '../scene/scenarios.js';


const USAGE = `usage: rumbo sim --scene <file|preset|scenario> [--planner bug|grid] [--slam seed|grid|oracle]
                 [--seed N] [--max-seconds T] [--out result.json] [--log run.clf]
  closed loop from the scene's start to its goal (default planner grid, slam grid, 600 s)
  scenarios: ${SCENARIO_NAMES.join(', ')}; oracle = true pose, map from scans (planner test double)`;

export type ClosedLoopResult = Omit<MissionResult, 'trueTrajectory'>;

/** A preset, a generated scenario, or a scene file. */
export function loadClosedLoopScene(arg: string): { scene: Scene; source: string } {
  if (!isPresetName(arg) && isScenarioName(arg)) return { scene: getScenario(arg).scene, source: arg };
  try {
    return loadSceneArg(arg);
  } catch (e) {
    if (e instanceof SceneLoadError) throw new CliError(e.message);
    throw e;
  }
}

export async function runClosedLoop(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args,
    options: {
      scene: { type: 'string' },
      planner: { type: 'string', default: 'grid' },
      slam: { type: 'string', default: 'grid' },
      seed: { type: 'string' },
      'max-seconds': { type: 'string' },
      out: { type: 'string' },
      log: { type: 'string' },
      help: { type: 'boolean', short: 'h' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(USAGE + '\n');
    return 0;
  }
  if (!values.scene) throw new CliError('--scene <file|preset|scenario> is required');
  const planner = values.planner!;
  if (!(PLANNER_NAMES as readonly string[]).includes(planner)) throw new CliError(`--planner: expected one of ${PLANNER_NAMES.join(', ')}, got '${planner}'`);
  const slam = values.slam!;
  if (!(MISSION_SLAM_NAMES as readonly string[]).includes(slam)) throw new CliError(`--slam: expected one of ${MISSION_SLAM_NAMES.join(', ')}, got '${slam}'`);
  const loaded = loadClosedLoopScene(values.scene);
  let seed = loaded.scene.seed;
  if (values.seed !== undefined) {
    const s = Number(values.seed);
    if (!Number.isInteger(s) || s < 0 || s > 0xffffffff) throw new CliError(`--seed: expected an integer in 0..4294967295, got '${values.seed}'`);
    seed = s;
  }
  let maxSeconds = 600;
  if (values['max-seconds'] !== undefined) {
    const m = Number(values['max-seconds']);
    if (!Number.isFinite(m) || m <= 0) throw new CliError(`--max-seconds: expected a positive number, got '${values['max-seconds']}'`);
    maxSeconds = m;
  }

  const writer = values.log ? createCarmenFileWriter(values.log) : null;
  // The recorder's sink is synchronous; chain the writes so they keep their order.
  let pending: Promise<void> = Promise.resolve();
  const log = writer
    ? (rec: CarmenRecord): void => {
        pending = pending.then(() => writer.write(rec));
      }
    : undefined;
  if (log) {
    log({ type: 'COMMENT', text: `rumbo sim closed loop: scene ${loaded.source} (${loaded.scene.name}), planner ${planner}, slam ${slam}, seed ${seed}` });
    log({ type: 'COMMENT', text: 'ODOM = noisy odometry (odom frame = start pose), TRUEPOS = true pose (scene world frame)' });
  }
  process.stderr.write(`rumbo sim: ${loaded.scene.name}, planner ${planner}, slam ${slam}, seed ${seed}, up to ${maxSeconds} s\n`);
  const r = await runMission(loaded.scene, {
    planner: planner as PlannerName,
    slam: slam as MissionSlamName,
    seed,
    maxSeconds,
    ...(log ? { log } : {}),
  });
  if (writer) {
    try {
      await pending;
      await writer.close();
    } catch (e) {
      const err = e as NodeJS.ErrnoException;
      throw new CliError(`${values.log}: cannot write the log (${err.code ?? err.message})`);
    }
  }
  const { trueTrajectory: _t, ...rest } = r;
  const result: ClosedLoopResult = { ...rest, scene: loaded.source };
  const text = JSON.stringify(result, null, 2) + '\n';
  if (values.out) {
    try {
      writeFileSync(values.out, text);
    } catch (e) {
      throw new CliError(`${values.out}: cannot write the result (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
    }
    process.stderr.write(`rumbo sim: ${result.outcome} (${result.reason}), ${result.simSeconds.toFixed(1)} s simulated, result in ${values.out}\n`);
  } else process.stdout.write(text);
  return 0;
}
