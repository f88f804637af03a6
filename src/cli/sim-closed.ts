/**
 * `rumbo sim --scene S [--planner bug|grid] [--slam seed|grid|oracle] [--seed N] …`
 *
 * Closed loop: the Pilot drives a simulated robot from the scene's start to its goal with
 * a SLAM engine and a planner (src/pilot/mission.ts). Prints the result JSON (or writes it
 * to --out); --log writes the run as a CARMEN log with TRUEPOS, --mcap as MCAP for Foxglove.
 * The exit code says the outcome (SIM_EXIT_CODES), so scripts can test for `reached`.
 */
import type { SlamMap } from '../core/contracts.js';
import { MAX_SIM_SECONDS } from '../core/limits.js';
import { HELP } from './sim-help.js';
import { CliError } from './errors.js';
import { choiceListOption, choiceOption, MOTION_DISTORTION_OPTIONS, motionDistortionOption, numberOption, parseOptions, pointOption, poseOption, QUIET_OPTION } from './options.js';
import { Progress } from './progress.js';
import { checkMcapName, openMcapOutput } from './run-mcap.js';
import { checkOutputs, commitOutputs, OutputBatch, pathArgs, writeOutput } from './output.js';
import { describeFsError } from '../io/files/node.js';
import { stepOfFrame } from '../io/mcap/run-writer.js';
import { loadSceneOption, sceneInputs } from './scene-arg.js';
import { FAULT_ARG_OPTIONS, parseFaultOptions } from './fault-options.js';
import { driftNoise, hasFaults, turnSignFor, type OdometryFaultParams } from '../sim/odometry-faults.js';
import { createCarmenFileWriter } from '../io/carmen/node.js';
import type { CarmenRecord } from '../io/carmen/types.js';
import type { OutcomeKind } from '../pilot/frame.js';
import { MISSION_SLAM_NAMES, runMission, type MissionResult } from '../pilot/mission.js';
import { PLANNER_NAMES, type PlannerName } from '../planner/index.js';


/** Exit code of each outcome: 0 only for `reached` (2 is taken by usage errors, 1 by internal ones). */
export const SIM_EXIT_CODES: Record<OutcomeKind, number> = {
  reached: 0,
  unreachable: 3,
  timeout: 4,
  collision: 5,
  stopped: 6,
  disconnected: 7,
};
const OUTCOMES = Object.keys(SIM_EXIT_CODES) as OutcomeKind[];

export type ClosedLoopResult = Omit<MissionResult, 'trueTrajectory'>;

export async function runClosedLoop(args: string[]): Promise<number> {
  const { values } = parseOptions(args, {
    scene: { type: 'string' },
    planner: { type: 'string' },
    slam: { type: 'string' },
    seed: { type: 'string' },
    'max-seconds': { type: 'string' },
    start: { type: 'string' },
    goal: { type: 'string' },
    out: { type: 'string' },
    log: { type: 'string' },
    mcap: { type: 'string' },
    allow: { type: 'string' },
    ...MOTION_DISTORTION_OPTIONS,
    ...FAULT_ARG_OPTIONS,
    ...QUIET_OPTION,
  });
  if (values.help) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  if (!values.scene) throw new CliError('--scene <file|preset|scenario|map.yaml> is required');
  checkMcapName(values.mcap);
  checkOutputs(pathArgs(values, ['out', 'log', 'mcap']), sceneInputs(values.scene));
  const planner = choiceOption(values.planner, 'planner', PLANNER_NAMES, 'grid');
  const slam = choiceOption(values.slam, 'slam', MISSION_SLAM_NAMES, 'grid');
  const allowed = new Set<OutcomeKind>(['reached', ...choiceListOption(values.allow, 'allow', OUTCOMES)]);
  const start = poseOption(values.start, 'start');
  const goal = pointOption(values.goal, 'goal');
  const loaded = loadSceneOption(values.scene, { scenarios: true, ...(start ? { start } : {}), ...(goal ? { goal } : {}) });
  const seed = numberOption(values.seed, 'seed', loaded.scene.seed, { integer: true, min: 0, max: 0xffffffff });
  const maxSeconds = numberOption(values['max-seconds'], 'max-seconds', 600, { above: 0, max: MAX_SIM_SECONDS });
  const quiet = values.quiet ?? false;
  const distortion = motionDistortionOption(values);
  const faults = parseFaultOptions(values);
  if (faults.summary) {
    // Drift faults change the odometry noise model; the seeded sign of the turn error comes from the run's seed.
    const turnSign = turnSignFor(seed);
    const d = driftNoise(loaded.scene.noise.odometry, faults.drift, turnSign);
    if (d.switched) loaded.notes.push(`odometry noise model '${loaded.scene.noise.odometry.model}' replaced by 'motion' (the drift faults act on it)`);
    loaded.scene = { ...loaded.scene, noise: { ...loaded.scene.noise, odometry: d.noise } };
  }
  const batch = new OutputBatch();
  try {
    const r = await closedLoop({ loaded, planner, slam, seed, maxSeconds, quiet, batch, ...(hasFaults(faults.faults) ? { faults: faults.faults } : {}), ...(distortion !== undefined ? { motionDistortion: distortion } : {}), ...(values.log ? { log: values.log } : {}), ...(values.mcap ? { mcap: values.mcap } : {}) });
    return report({ ...r, scene: loaded.source }, values.out, allowed, quiet, batch);
  } catch (e) {
    batch.abort();
    throw e;
  }
}

interface ClosedLoopRun {
  loaded: ReturnType<typeof loadSceneOption>;
  planner: PlannerName;
  slam: (typeof MISSION_SLAM_NAMES)[number];
  seed: number;
  maxSeconds: number;
  quiet: boolean;
  batch: OutputBatch;
  faults?: Partial<OdometryFaultParams>;
  /** Swept LDS scans on or off; absent: the scene's noise model decides (realistic: on). */
  motionDistortion?: boolean;
  log?: string;
  mcap?: string;
}

/** The mission, with its log and MCAP written into the batch (put in place by report()). */
async function closedLoop(o: ClosedLoopRun): Promise<Omit<MissionResult, 'trueTrajectory'>> {
  const { loaded, planner, slam, seed, maxSeconds, quiet } = o;
  const sink = carmenSink(o.log, o.batch);
  const log = sink?.log;
  if (log) {
    log({ type: 'COMMENT', text: `rumbo sim closed loop: scene ${loaded.source} (${loaded.scene.name}), planner ${planner}, slam ${slam}, seed ${seed}` });
    log({ type: 'COMMENT', text: 'ODOM = noisy odometry (odom frame = start pose), TRUEPOS = true pose (scene world frame)' });
  }
  const mcap = o.mcap
    ? await openMcapOutput(o.mcap, o.batch, { metadata: { scene: loaded.source, sceneName: loaded.scene.name, planner, slam, seed: String(seed) } })
    : null;
  if (!quiet) {
    for (const note of loaded.notes) process.stderr.write(`rumbo sim: ${note}\n`);
    process.stderr.write(`rumbo sim: ${loaded.scene.name}, planner ${planner}, slam ${slam}, seed ${seed}, up to ${maxSeconds} s\n`);
  }
  const progress = new Progress({ label: 'rumbo sim', unit: 's simulated', total: maxSeconds, quiet, rate: (x) => `${x.toFixed(1)}× real time` });
  let lastMap: SlamMap | null = null;
  const r = await runMission(loaded.scene, {
    planner,
    slam,
    seed,
    maxSeconds,
    ...(o.motionDistortion !== undefined ? { motionDistortion: o.motionDistortion } : {}),
    ...(o.faults ? { faults: o.faults } : {}),
    ...(log ? { log } : {}),
    onStep: (f, map) => {
      progress.update(f.time, `goal ${f.metrics.goalDistanceM.toFixed(1)} m away`);
      if (!mcap) return;
      lastMap = map;
      mcap.step(stepOfFrame(f), map);
    },
  });
  progress.finish();
  await sink?.close();
  if (mcap) {
    const counts = await mcap.close(lastMap ?? undefined);
    if (!quiet) process.stderr.write(`rumbo sim: MCAP → ${o.mcap} (${counts.scan} scans, ${counts.map} maps, ${counts.plan} paths)\n`);
  }
  const { trueTrajectory: _t, ...rest } = r;
  return rest;
}

/** A CARMEN log file for the run: the recorder's sink is synchronous, so the writes are chained to keep their order. */
function carmenSink(path: string | undefined, batch: OutputBatch): { log: (rec: CarmenRecord) => void; close(): Promise<void> } | null {
  if (!path) return null;
  const writer = createCarmenFileWriter(path, batch);
  let pending: Promise<void> = Promise.resolve();
  return {
    log: (rec) => {
      pending = pending.then(() => writer.write(rec));
    },
    close: async () => {
      try {
        await pending;
        await writer.close();
      } catch (e) {
        throw new CliError(`${path}: cannot write the log (${describeFsError(e)})`);
      }
    },
  };
}

/** The result JSON (to `out`, else stdout), every output put in place, the outcome's line, and its exit code. */
function report(result: ClosedLoopResult, out: string | undefined, allowed: Set<OutcomeKind>, quiet: boolean, batch: OutputBatch): number {
  const text = JSON.stringify(result, null, 2) + '\n';
  if (out) writeOutput(out, text, 'the result', batch);
  commitOutputs(batch);
  if (!out) process.stdout.write(text);
  const code = allowed.has(result.outcome) ? 0 : SIM_EXIT_CODES[result.outcome];
  if (!quiet || code !== 0) {
    process.stderr.write(
      `rumbo sim: ${result.outcome} (${result.reason}), ${result.simSeconds.toFixed(1)} s simulated${out ? `, result in ${out}` : ''}${code !== 0 ? `; exit ${code} (--allow ${result.outcome} to accept it)` : ''}\n`,
    );
  }
  return code;
}
