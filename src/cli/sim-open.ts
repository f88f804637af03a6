/**
 * `rumbo sim --scene <file|preset> --commands <file.json> [--seed N] [--max-seconds T]
 *  [--out result.json] [--log run.clf] [--motion-distortion | --no-motion-distortion]`
 *
 * Open-loop run: wheel commands [{ "t": s, "left": m/s, "right": m/s }, …], each held from
 * its t until the next one's; the run lasts until --max-seconds (default: the last
 * command's t). Prints the result JSON (or writes it to --out). --log writes the run as a
 * CARMEN log (ODOM = noisy odometry, ROBOTLASER1 = the LDS scans, TRUEPOS = true pose in the
 * scene's world frame), one of each per LDS revolution, so a simulated run is a dataset.
 */
import { MAX_SCENE_FILE_BYTES, MAX_SIM_SECONDS } from '../core/limits.js';
import { HELP } from './sim-help.js';
import { CliError } from './errors.js';
import { choiceListOption, MOTION_DISTORTION_OPTIONS, motionDistortionOption, numberOption, parseOptions, poseOption, QUIET_OPTION } from './options.js';
import { Progress } from './progress.js';
import { loadSceneOption, sceneInputs } from './scene-arg.js';
import { parseJsonText } from '../io/scene/parse.js';
import { Simulator } from '../sim/simulator.js';
import { wheelsToTwist } from '../core/drive.js';
import type { DriveCommand, Scan } from '../core/types.js';
import type { Pose2 } from '../core/pose.js';
import type { CarmenRecord } from '../io/carmen/types.js';
import { robotStepRecords } from '../io/carmen/robot-records.js';
import { createCarmenFileWriter, type CarmenFileWriter } from '../io/carmen/node.js';
import { describeFsError, FileReadError, readBoundedFile } from '../io/files/node.js';
import { checkOutputs, commitOutputs, OutputBatch, pathArgs, writeOutput } from './output.js';

export interface TimedCommand extends DriveCommand {
  /** From this time on [s]. */
  t: number;
}


/** Validates a commands file's text; errors say file, entry and field. */
export function parseCommands(text: string, file: string): TimedCommand[] {
  const j = parseJsonText(text);
  if (!j.ok) throw new CliError(`${file}: ${j.error.message}`);
  const v = j.value;
  if (!Array.isArray(v)) throw new CliError(`${file}: expected an array of {"t", "left", "right"}`);
  if (v.length === 0) throw new CliError(`${file}: expected at least one command`);
  const out: TimedCommand[] = [];
  v.forEach((c: unknown, i: number) => {
    if (typeof c !== 'object' || c === null || Array.isArray(c)) throw new CliError(`${file}: [${i}]: expected {"t": s, "left": m/s, "right": m/s}`);
    const o = c as Record<string, unknown>;
    for (const k of Object.keys(o)) if (k !== 't' && k !== 'left' && k !== 'right') throw new CliError(`${file}: [${i}].${k}: unknown field`);
    const num = (k: string): number => {
      const x = o[k];
      if (x === undefined) throw new CliError(`${file}: [${i}].${k}: missing`);
      if (typeof x !== 'number' || !Number.isFinite(x)) throw new CliError(`${file}: [${i}].${k}: expected a number`);
      return x;
    };
    const t = num('t');
    if (t < 0) throw new CliError(`${file}: [${i}].t: must not be negative`);
    if (t > MAX_SIM_SECONDS) throw new CliError(`${file}: [${i}].t: ${t} s is later than a run may last (${MAX_SIM_SECONDS} s)`);
    const prev = out[out.length - 1];
    if (prev && t < prev.t) throw new CliError(`${file}: [${i}].t: times must not decrease (${t} after ${prev.t})`);
    out.push({ t, left: num('left'), right: num('right') });
  });
  return out;
}

export interface OpenLoopResult {
  scene: string;
  sceneName: string;
  seed: number;
  outcome: 'stopped' | 'collision';
  simSeconds: number;
  wallSeconds: number;
  realTimeFactor: number;
  collisions: number;
  pathLengthM: number;
  scans: number;
  finalTruePose: Pose2;
  finalOdometryPose: Pose2;
  wheelSteps: { left: number; right: number };
}

/** The CARMEN records of one LDS revolution: ODOM, ROBOTLASER1, TRUEPOS (same stamp). */
export function revolutionRecords(sim: Simulator, scan: Scan): CarmenRecord[] {
  const twist = wheelsToTwist(sim.wheelSpeeds, sim.robot.wheelBase);
  return robotStepRecords({
    scan,
    odometry: sim.odometryPose,
    truth: sim.truePose,
    tv: twist.v,
    rv: twist.w,
    host: 'rumbo-sim',
  });
}

/** Holds each command from its t on, for maxSeconds, logging every LDS revolution; returns the revolutions. */
async function driveOpenLoop(sim: Simulator, commands: TimedCommand[], maxSeconds: number, log: CarmenFileWriter | null, progress: Progress): Promise<number> {
  const totalTicks = Math.floor(maxSeconds / sim.dt + 1e-9);
  const ticksPerRev = 1 / (sim.lidar.rateHz * sim.dt);
  let nextCmd = 0;
  let revs = 0;
  const scanBuf = new Float32Array(sim.lidar.beams);
  for (let tick = 0; tick < totalTicks; tick++) {
    while (nextCmd < commands.length && commands[nextCmd]!.t <= sim.time + 1e-9) sim.setWheels(commands[nextCmd++]!);
    sim.step();
    // An LDS revolution ends on this tick.
    if (Math.floor(sim.tickCount / ticksPerRev + 1e-9) > revs) {
      revs++;
      const scan = sim.scan(scanBuf);
      if (log) for (const rec of revolutionRecords(sim, scan)) await log.write(rec);
      progress.update(sim.time, `${revs} scans`);
    }
  }
  return revs;
}

export async function runOpenLoop(args: string[]): Promise<number> {
  const { values } = parseOptions(args, {
    scene: { type: 'string' },
    commands: { type: 'string' },
    seed: { type: 'string' },
    'max-seconds': { type: 'string' },
    start: { type: 'string' },
    out: { type: 'string' },
    log: { type: 'string' },
    ...MOTION_DISTORTION_OPTIONS,
    allow: { type: 'string' },
    ...QUIET_OPTION,
  });
  if (values.help) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  if (!values.scene) throw new CliError('--scene <file|preset> is required');
  if (!values.commands) throw new CliError('--commands <file.json> is required');
  checkOutputs(pathArgs(values, ['out', 'log']), [...sceneInputs(values.scene), { option: '--commands', path: values.commands }]);

  const allowCollision = choiceListOption(values.allow, 'allow', ['collision'] as const).length > 0;
  const start = poseOption(values.start, 'start');
  const loaded = loadSceneOption(values.scene, start ? { start } : {});
  const quiet = values.quiet ?? false;
  if (!quiet) for (const note of loaded.notes) process.stderr.write(`rumbo sim: ${note}\n`);
  let cmdText: string;
  try {
    cmdText = readBoundedFile(values.commands, MAX_SCENE_FILE_BYTES, 'a commands file').toString('utf8');
  } catch (e) {
    if (e instanceof FileReadError) throw new CliError(e.message);
    throw e;
  }
  const commands = parseCommands(cmdText, values.commands);

  const seed = numberOption(values.seed, 'seed', loaded.scene.seed, { integer: true, min: 0, max: 0xffffffff });
  const maxSeconds = numberOption(values['max-seconds'], 'max-seconds', commands[commands.length - 1]!.t, { min: 0, max: MAX_SIM_SECONDS });

  const distortion = motionDistortionOption(values);
  const batch = new OutputBatch();
  try {
    return await openLoop(loaded, commands, { seed, maxSeconds, quiet, batch, ...(distortion !== undefined ? { motionDistortion: distortion } : {}), allowCollision, ...(values.log ? { log: values.log } : {}), ...(values.out ? { out: values.out } : {}) });
  } catch (e) {
    batch.abort();
    throw e;
  }
}

interface OpenLoopRun {
  seed: number;
  maxSeconds: number;
  quiet: boolean;
  batch: OutputBatch;
  /** Swept LDS scans on or off; absent: the scene's noise model decides (realistic: on). */
  motionDistortion?: boolean;
  allowCollision: boolean;
  log?: string;
  out?: string;
}

async function openLoop(loaded: ReturnType<typeof loadSceneOption>, commands: TimedCommand[], o: OpenLoopRun): Promise<number> {
  const { seed, maxSeconds, quiet } = o;
  const log: CarmenFileWriter | null = o.log ? createCarmenFileWriter(o.log, o.batch) : null;
  const sim = new Simulator(loaded.scene, { seed, ...(o.motionDistortion !== undefined ? { motionDistortion: o.motionDistortion } : {}) });
  const t0 = performance.now();
  const progress = new Progress({ label: 'rumbo sim', unit: 's simulated', total: maxSeconds, quiet, rate: (x) => `${x.toFixed(1)}× real time` });
  let revs: number;
  try {
    if (log) {
      await log.write({ type: 'COMMENT', text: `rumbo sim open loop: scene ${loaded.source} (${loaded.scene.name}), seed ${seed}` });
      await log.write({ type: 'COMMENT', text: 'ODOM = noisy odometry (odom frame = start pose), TRUEPOS = true pose (scene world frame)' });
      await log.write({ type: 'PARAM', name: 'robot_wheel_base', value: String(sim.robot.wheelBase) });
      await log.write({ type: 'PARAM', name: 'robot_radius', value: String(sim.robot.bodyRadius) });
    }
    revs = await driveOpenLoop(sim, commands, maxSeconds, log, progress);
    if (log) await log.close();
  } catch (e) {
    const err = e as NodeJS.ErrnoException;
    if (err.code && o.log) throw new CliError(`${o.log}: cannot write the log (${describeFsError(e)})`);
    throw e;
  }
  progress.finish();
  const wallSeconds = (performance.now() - t0) / 1000;
  const result: OpenLoopResult = {
    scene: loaded.source,
    sceneName: loaded.scene.name,
    seed,
    outcome: sim.collisions > 0 ? 'collision' : 'stopped',
    simSeconds: sim.time,
    wallSeconds,
    realTimeFactor: wallSeconds > 0 ? sim.time / wallSeconds : Infinity,
    collisions: sim.collisions,
    pathLengthM: sim.pathLength,
    scans: revs,
    finalTruePose: sim.truePose,
    finalOdometryPose: sim.odometryPose,
    wheelSteps: sim.wheelSteps,
  };
  return report(result, o.out, o.allowCollision, quiet, o.batch);
}

/** The result JSON (to `out`, else stdout), every output put in place, its line on stderr, and the exit code. */
function report(result: OpenLoopResult, out: string | undefined, allowCollision: boolean, quiet: boolean, batch: OutputBatch): number {
  const text = JSON.stringify(result, null, 2) + '\n';
  if (out) writeOutput(out, text, 'the result', batch);
  commitOutputs(batch);
  if (!out) process.stdout.write(text);
  const code = result.outcome === 'collision' && !allowCollision ? 5 : 0;
  // With the result on stdout, stderr stays empty unless something went wrong.
  if ((!quiet && out) || code !== 0) {
    process.stderr.write(
      `rumbo sim: ${result.outcome}, ${result.simSeconds.toFixed(1)} s simulated${out ? `, result in ${out}` : ''}${code !== 0 ? `; exit ${code} (--allow collision to accept it)` : ''}\n`,
    );
  }
  return code;
}
