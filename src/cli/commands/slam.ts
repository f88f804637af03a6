import type { SlamEngine } from '../../core/contracts.js';
import type { Pose2 } from '../../core/pose.js';
import { compose, inverse } from '../../core/pose.js';
import type { Scan } from '../../core/types.js';
import { CliError } from '../errors.js';
import { choiceOption, numberOption, parseOptions, QUIET_OPTION } from '../options.js';
import { LENIENT_HELP, LENIENT_OPTION, LogInput } from '../log-input.js';
import { checkOutputs, commitOutputs, OutputBatch, pathArgs, writeOutput } from '../output.js';
import { Progress } from '../progress.js';
import { checkMcapName, openMcapOutput, type McapOutput } from '../run-mcap.js';
import { DEFAULT_CARMEN_SCAN, laserRecordToScan } from '../../io/carmen/scan.js';
import { MAX_TRUEPOS_GAP_S } from '../../io/carmen/trajectory.js';
import { mapImagePath, writeMapServerFiles } from '../../io/map/node.js';
import { formatTum } from '../../io/tum/index.js';
import { formatPoseLine, POSES_TSV_HEADER } from '../../eval/poses-tsv.js';
import { createSlam, SLAM_NAMES, SlamParamError, type SlamName } from '../../slam/index.js';

const FORMATS = ['tsv', 'tum'] as const;

/** The help's --params examples, one per engine (tests run both). */
export const SEED_PARAMS_EXAMPLE = '{"reassociations":3,"features":{"splitThresholdM":0.08}}';
export const GRID_PARAMS_EXAMPLE = '{"resolution":0.1,"submapScans":40}';
/** Characters of --params: the engines have ~100 parameters, not megabytes of them. */
const MAX_PARAMS_CHARS = 100_000;

export const HELP = `usage: rumbo slam --log <log[.gz]> [--engine seed|grid] [--out poses] [--format tsv|tum]
                  [--map out.yaml] [--mcap out.mcap] [--max-range M] [--params JSON] [--lenient] [--quiet]

Runs SLAM over the front-laser scans (FLASER / ROBOTLASER1) of a CARMEN log, in log order.
The laser poses in the log are the odometry; TRUEPOS lines never reach the SLAM.
--engine     seed (line map, thesis ch. 6; default) or grid
--out        poses file, one line per scan (stdout if absent). These are the engine's final
             optimised trajectory when it has one pose per scan.
--format     tsv (default): 'index stamp x y theta' (m, rad), tab separated — rumbo's own format,
                  with the scan index 'rumbo eval' checks and θ readable as is; kept the default so
                  existing scripts and files keep working
             tum: 'timestamp tx ty tz qx qy qz qw', space separated — what evo reads
                  (evo_ape tum truth.tum poses.tum); 'rumbo eval' reads both
--map        also write a ROS map_server map: out.yaml + out.pgm (trinary, free 254 / occupied 0 / unknown 205)
--mcap       also write the run as MCAP for Foxglove (ROS 2 messages): /scan, /odom, /tf, /tf_static,
             /map (at most once per second of log time, less often for a big map), /slam/pose,
             and /ground_truth/pose when the log has TRUEPOS lines (in the map frame: the first
             true pose is put on its scan's estimate)
--max-range  ranges at or beyond this [m] are no return (default ${DEFAULT_CARMEN_SCAN.maxRange}; ACES logs use 50)
--params     JSON object of engine parameters (names and ranges in docs/limits.md; unknown names and
             values out of range are refused), e.g.
               --engine seed --params '${SEED_PARAMS_EXAMPLE}'
               --engine grid --params '${GRID_PARAMS_EXAMPLE}'
${LENIENT_HELP}
--quiet, -q  no progress line on stderr (errors still print)
The outputs appear only when the whole log was read: a failure leaves existing files as they were.
Progress (bytes of the log read, rate, time left) goes to stderr.`;

/** A scan step waiting for the TRUEPOS that follows it in the log (MCAP output only). */
interface PendingStep {
  stamp: number;
  scan: Scan;
  odometry: Pose2;
  pose: Pose2;
  truth?: Pose2;
}

interface SlamArgs {
  log: string;
  engine: SlamName;
  format: (typeof FORMATS)[number];
  maxRange: number;
  params: Record<string, unknown>;
  quiet: boolean;
  lenient: boolean;
  out?: string;
  map?: string;
  mcap?: string;
}

/** The options, checked: null for --help. */
function parseSlamArgs(args: string[]): SlamArgs | null {
  const { values } = parseOptions(args, {
    log: { type: 'string' },
    engine: { type: 'string', default: 'seed' },
    out: { type: 'string' },
    format: { type: 'string' },
    map: { type: 'string' },
    mcap: { type: 'string' },
    'max-range': { type: 'string' },
    params: { type: 'string' },
    ...LENIENT_OPTION,
    ...QUIET_OPTION,
  });
  if (values.help) return null;
  if (!values.log) throw new CliError('--log <file> is required');
  const engine = choiceOption(values.engine, 'engine', SLAM_NAMES, 'seed') as SlamName;
  const format = choiceOption(values.format, 'format', FORMATS, 'tsv');
  const maxRange = numberOption(values['max-range'], 'max-range', DEFAULT_CARMEN_SCAN.maxRange, { above: 0 });
  let params: Record<string, unknown> = {};
  if (values.params !== undefined) {
    if (values.params.length > MAX_PARAMS_CHARS) throw new CliError(`--params: ${values.params.length} characters, more than ${MAX_PARAMS_CHARS}`);
    try {
      const p: unknown = JSON.parse(values.params);
      if (typeof p !== 'object' || p === null || Array.isArray(p)) throw new Error('not an object');
      params = p as Record<string, unknown>;
    } catch (e) {
      throw new CliError(`--params: expected a JSON object: ${(e as Error).message}`);
    }
  }
  if (values.map !== undefined && !/\.ya?ml$/i.test(values.map)) throw new CliError(`--map: expected a .yaml file name, got '${values.map}'`);
  checkMcapName(values.mcap);
  const outputs = pathArgs(values, ['out', 'map', 'mcap']);
  if (values.map !== undefined) outputs.push({ option: '--map (its image)', path: mapImagePath(values.map) });
  checkOutputs(outputs, [{ option: '--log', path: values.log }]);
  return {
    log: values.log,
    engine,
    format,
    maxRange,
    params,
    quiet: values.quiet ?? false,
    lenient: values.lenient ?? false,
    ...(values.out !== undefined ? { out: values.out } : {}),
    ...(values.map !== undefined ? { map: values.map } : {}),
    ...(values.mcap !== undefined ? { mcap: values.mcap } : {}),
  };
}

const finitePose = (p: Pose2): boolean => Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isFinite(p.theta);

/** Every laser record of the log through the engine (and into the MCAP, with its true pose when the log has one). */
async function slamOverLog(a: SlamArgs, slam: SlamEngine, mcap: McapOutput | null): Promise<{ stamps: number[]; poses: Pose2[]; corrected: number }> {
  const stamps: number[] = [];
  const poses: Pose2[] = [];
  let corrected = 0;
  let bytes = 0;
  const input = new LogInput(a.log, { lenient: a.lenient, onBytes: (n) => (bytes += n) });
  const progress = new Progress({ label: `slam ${a.engine}`, unit: 'bytes', total: input.size, quiet: a.quiet });
  // MCAP truth: TRUEPOS follows its scan, so a step waits for the next record.
  let pending: PendingStep | null = null;
  let truthAnchor: Pose2 | null = null;
  const flush = (): void => {
    if (pending && mcap) mcap.step(pending, slam.map);
    pending = null;
  };
  for await (const { line, record } of input.entries()) {
      if (record.type === 'TRUEPOS') {
        if (mcap && pending && Math.abs(record.stamp - pending.stamp) <= MAX_TRUEPOS_GAP_S) {
          // Anchored so the first true pose is the first estimate (as the Pilot does with worldFromMap).
          truthAnchor ??= compose(pending.pose, inverse(record.truePose));
          pending.truth = compose(truthAnchor, record.truePose);
        }
        continue;
      }
      if (record.type !== 'FLASER' && record.type !== 'ROBOTLASER1') continue;
      flush();
      const { scan, odometry } = laserRecordToScan(record, { maxRange: a.maxRange });
      let u;
      try {
        u = slam.update(scan, odometry);
      } catch (e) {
        throw new CliError(`${a.log}: line ${line}: ${a.engine} SLAM failed on this scan: ${(e as Error).message}`, 1);
      }
      if (!finitePose(u.pose)) throw new CliError(`${a.log}: line ${line}: ${a.engine} SLAM produced a non-finite pose on this scan (an internal error: please report it)`, 1);
      stamps.push(scan.stamp);
      poses.push({ ...u.pose });
      if (u.info.corrected) corrected++;
      if (mcap) pending = { stamp: scan.stamp, scan, odometry: { ...odometry.pose }, pose: { ...u.pose } };
      progress.update(bytes, `${poses.length} scans`);
  }
  flush();
  progress.finish();
  for (const w of input.finish()) process.stderr.write(`rumbo slam: ${w}\n`);
  return { stamps, poses, corrected };
}

/** The engine, its parameters checked (an out-of-range or unknown one is one line naming it). */
function makeEngine(a: SlamArgs): SlamEngine {
  try {
    return createSlam(a.engine, a.params);
  } catch (e) {
    if (e instanceof SlamParamError) throw new CliError(`--params: ${e.message} (see 'rumbo help slam')`);
    throw new CliError(`--engine ${a.engine}: ${(e as Error).message}`);
  }
}

function posesText(a: SlamArgs, stamps: number[], final: Pose2[]): string {
  if (a.format === 'tum') return formatTum(final.map((p, i) => ({ stamp: stamps[i]!, pose: p })), [`rumbo slam --engine ${a.engine} over ${a.log}`]);
  return [POSES_TSV_HEADER, ...final.map((p, i) => formatPoseLine(i, stamps[i]!, p))].join('\n') + '\n';
}

export async function run(args: string[]): Promise<number> {
  const a = parseSlamArgs(args);
  if (!a) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  const { engine: engineName, quiet } = a;
  const slam = makeEngine(a);
  const batch = new OutputBatch();
  try {
    const mcap: McapOutput | null = a.mcap ? await openMcapOutput(a.mcap, batch, { metadata: { source: a.log, engine: engineName } }) : null;
    const t0 = performance.now();
    const { stamps, poses, corrected } = await slamOverLog(a, slam, mcap);
    const traj = slam.trajectory();
    const final = traj.length === poses.length ? traj : poses;
    const text = posesText(a, stamps, final);
    if (a.out) writeOutput(a.out, text, 'the poses', batch);
    const pgm = a.map ? writeMapServerFiles(a.map, slam.map.grid(), batch) : '';
    const counts = mcap ? await mcap.close(slam.map) : null;
    commitOutputs(batch);
    if (!a.out) process.stdout.write(text);
    if (!quiet) {
      if (a.map) process.stderr.write(`slam ${engineName}: map → ${a.map}, ${pgm}\n`);
      if (counts) process.stderr.write(`slam ${engineName}: MCAP → ${a.mcap} (${counts.scan} scans, ${counts.map} maps${counts.truth ? `, ${counts.truth} true poses` : ''})\n`);
      const ms = performance.now() - t0;
      process.stderr.write(
        `slam ${engineName}: ${poses.length} scans in ${(ms / 1000).toFixed(1)} s (${(ms / Math.max(1, poses.length)).toFixed(2)} ms/scan), corrected ${corrected}/${poses.length}${a.out ? ` → ${a.out}` : ''}\n`,
      );
    }
    return 0;
  } catch (e) {
    batch.abort();
    throw e;
  }
}
