import { existsSync, writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import type { SlamEngine } from '../../core/contracts.js';
import type { Pose2 } from '../../core/pose.js';
import { CliError } from '../errors.js';
import { CarmenParseError } from '../../io/carmen/parse.js';
import { readCarmenFileEntries } from '../../io/carmen/node.js';
import { DEFAULT_CARMEN_SCAN, laserRecordToScan } from '../../io/carmen/scan.js';
import { writeMapServerFiles } from '../../io/map/node.js';
import { formatPoseLine, POSES_TSV_HEADER } from '../../eval/poses-tsv.js';
import { createSlam, SLAM_NAMES, type SlamName } from '../../slam/index.js';

const HELP = `usage: rumbo slam --log <log[.gz]> [--engine seed|grid] [--out poses.tsv] [--map out.yaml] [--max-range M]

Runs SLAM over the front-laser scans (FLASER / ROBOTLASER1) of a CARMEN log, in log order.
The laser poses in the log are the odometry; TRUEPOS lines are never read.
--engine     seed (line map, thesis ch. 6; default) or grid
--out        poses file: one line per scan 'index stamp x y theta' (m, rad); stdout if absent.
             These are the engine's final optimised trajectory when it has one pose per scan.
--map        also write a ROS map_server map: out.yaml + out.pgm (trinary, free 254 / occupied 0 / unknown 205)
--max-range  ranges at or beyond this [m] are no return (default ${DEFAULT_CARMEN_SCAN.maxRange}; ACES logs use 50)
--params     JSON object of engine parameters, e.g. '{"maxIterations":10}'
Progress goes to stderr.`;

interface SlamArgs {
  log: string;
  engine: SlamName;
  maxRange: number;
  params: Record<string, unknown>;
  out?: string;
  map?: string;
  quiet: boolean;
}

/** The options, checked: null for --help. */
function parseSlamArgs(args: string[]): SlamArgs | null {
  const { values } = parseArgs({
    args,
    options: {
      log: { type: 'string' },
      engine: { type: 'string', default: 'seed' },
      out: { type: 'string' },
      map: { type: 'string' },
      'max-range': { type: 'string' },
      params: { type: 'string' },
      quiet: { type: 'boolean', short: 'q' },
      help: { type: 'boolean', short: 'h' },
    },
    strict: true,
  });
  if (values.help) return null;
  if (!values.log) throw new CliError('--log <file> is required');
  if (!existsSync(values.log)) throw new CliError(`${values.log}: no such file`);
  const engine = values.engine as SlamName;
  if (!SLAM_NAMES.includes(engine)) throw new CliError(`--engine: expected one of ${SLAM_NAMES.join(', ')}, got '${values.engine}'`);
  const maxRange = values['max-range'] === undefined ? DEFAULT_CARMEN_SCAN.maxRange : Number(values['max-range']);
  if (!(maxRange > 0)) throw new CliError(`--max-range: expected a positive number, got '${values['max-range']}'`);
  let params: Record<string, unknown> = {};
  if (values.params !== undefined) {
    try {
      const p: unknown = JSON.parse(values.params);
      if (typeof p !== 'object' || p === null || Array.isArray(p)) throw new Error('not an object');
      params = p as Record<string, unknown>;
    } catch (e) {
      throw new CliError(`--params: expected a JSON object: ${(e as Error).message}`);
    }
  }
  if (values.map !== undefined && !/\.ya?ml$/i.test(values.map)) throw new CliError(`--map: expected a .yaml file name, got '${values.map}'`);
  return { log: values.log, engine, maxRange, params, quiet: values.quiet ?? false, ...(values.out ? { out: values.out } : {}), ...(values.map ? { map: values.map } : {}) };
}

/** Every laser record of the log through the engine: one pose per scan, with its stamp. */
async function slamOverLog(a: SlamArgs, slam: SlamEngine): Promise<{ stamps: number[]; poses: Pose2[]; corrected: number }> {
  const stamps: number[] = [];
  const poses: Pose2[] = [];
  let corrected = 0;
  const t0 = performance.now();
  let lastReport = t0;
  try {
    for await (const { line, record } of readCarmenFileEntries(a.log)) {
      if (record.type !== 'FLASER' && record.type !== 'ROBOTLASER1') continue;
      const { scan, odometry } = laserRecordToScan(record, { maxRange: a.maxRange });
      let u;
      try {
        u = slam.update(scan, odometry);
      } catch (e) {
        throw new CliError(`${a.log}: line ${line}: ${a.engine} SLAM failed on this scan: ${(e as Error).message}`);
      }
      stamps.push(scan.stamp);
      poses.push({ ...u.pose });
      if (u.info.corrected) corrected++;
      const now = performance.now();
      if (!a.quiet && now - lastReport > 1000) {
        lastReport = now;
        process.stderr.write(`slam ${a.engine}: ${poses.length} scans, ${((now - t0) / poses.length).toFixed(2)} ms/scan\n`);
      }
    }
  } catch (e) {
    if (e instanceof CarmenParseError) throw new CliError(`${a.log}: ${e.message}`);
    throw e;
  }
  return { stamps, poses, corrected };
}

export async function run(args: string[]): Promise<number> {
  const a = parseSlamArgs(args);
  if (!a) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  let slam;
  try {
    slam = createSlam(a.engine, a.params);
  } catch (e) {
    throw new CliError(`--engine ${a.engine}: ${(e as Error).message}`);
  }
  const t0 = performance.now();
  const { stamps, poses, corrected } = await slamOverLog(a, slam);
  const traj = slam.trajectory();
  const final = traj.length === poses.length ? traj : poses;
  const text = [POSES_TSV_HEADER, ...final.map((p, i) => formatPoseLine(i, stamps[i]!, p))].join('\n') + '\n';
  if (a.out) writeFileSync(a.out, text);
  else process.stdout.write(text);
  if (a.map) {
    const pgm = writeMapServerFiles(a.map, slam.map.grid());
    if (!a.quiet) process.stderr.write(`slam ${a.engine}: map → ${a.map}, ${pgm}\n`);
  }
  const ms = performance.now() - t0;
  if (!a.quiet) {
    process.stderr.write(
      `slam ${a.engine}: ${poses.length} scans in ${(ms / 1000).toFixed(1)} s (${(ms / Math.max(1, poses.length)).toFixed(2)} ms/scan), corrected ${corrected}/${poses.length}${a.out ? ` → ${a.out}` : ''}\n`,
    );
  }
  return 0;
}
