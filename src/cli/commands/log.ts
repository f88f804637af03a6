import { Rng } from '../../core/rng.js';
import { CliError } from '../errors.js';
import { DEFAULT_CORRUPT, OdometryCorrupter, type CorruptOptions } from '../../io/carmen/corrupt.js';
import { createCarmenFileWriter } from '../../io/carmen/node.js';
import { collectLogTrajectories } from '../../io/carmen/trajectory.js';
import { formatTum } from '../../io/tum/index.js';
import { formatPosesTsv } from '../../eval/poses-tsv.js';
import { choiceOption, numberOption, parseOptions, QUIET_OPTION } from '../options.js';
import { Progress } from '../progress.js';
import { LENIENT_HELP, LENIENT_OPTION, LogInput } from '../log-input.js';
import { checkOutputs, writeOutput } from '../output.js';
import { hasFaults, OdometryFaultInjector } from '../../sim/odometry-faults.js';
import { FAULT_ARG_OPTIONS, FAULT_HELP, parseFaultOptions, type ParsedFaults } from '../fault-options.js';

const CORRUPT_HELP = `usage: rumbo log corrupt --in <log[.gz]> --out <log[.gz]> [--seed N] [noise options] [--lenient] [--quiet]

Turns a corrected CARMEN log (laser poses = reference trajectory) into one whose laser poses
drift like a real robot's odometry. The reference poses are kept as TRUEPOS lines (one after
each scan, same stamp); ODOM/RLASER poses get the same drift, interpolated in time.
Each motion between scans (distance d [m], turn Δθ [rad]) gets Gaussian noise, then a bias:
  --trans T        distance noise σ = T·(d + 0.1·|Δθ|) [m]: T metres per metre   (default ${DEFAULT_CORRUPT.trans})
  --rot R          turn noise σ = R·(|Δθ| + d) [rad]: R rad per rad and per metre (default ${DEFAULT_CORRUPT.rot})
  --bias-radius B  every translation scaled by 1+B (wheel radius error)           (default ${DEFAULT_CORRUPT.biasRadius})
  --bias-base B    every rotation scaled by 1+B (wheel base error)                (default ${DEFAULT_CORRUPT.biasBase})
  --seed N         random seed; the same log and seed give the same output       (default 1)
  --quiet, -q      no progress line on stderr
A profile that makes rotation lie (turn, real) sets --rot to a multiple of --trans and
--bias-base to ±the profile's turn scale error (sign from the seed); explicit --rot and
--bias-base win.
${FAULT_HELP}
Lost scans (dropped, kidnap) are not written, nor their TRUEPOS; 'rumbo eval' scores the rest.
  ${LENIENT_HELP.replace(/\n/g, '\n  ')}
The output is gzipped when its name ends in .gz; it appears only when the whole input was read
and a scan is left (a failure leaves an existing --out as it was), and never over --in.`;

const POSES_HELP = `usage: rumbo log poses --in <log[.gz]> [--which truth|odometry] [--format tum|tsv] [--out file] [--lenient]

Writes one of the log's trajectories, one pose per front-laser scan in log order:
  --which truth     the TRUEPOS lines ('rumbo log corrupt' and 'rumbo sim --log' write them; default)
  --which odometry  the scans' own laser poses (what SLAM starts from)
  --format tum      'timestamp tx ty tz qx qy qz qw', the reference file evo wants (default)
  --format tsv      rumbo's 'index stamp x y theta'
stdout when --out is absent.`;

export const HELP = `usage: rumbo log <corrupt|poses> [options]

${CORRUPT_HELP}

${POSES_HELP}`;

/** Noise σ's are shares of the motion (1 = 100 %); biases relative errors like the scene's odometry noise. */
const NOISE = { min: 0, max: 1 };
const BIAS = { min: -0.49, max: 0.49 };
function num(v: string | undefined, name: string, fallback: number, rule = NOISE): number {
  return numberOption(v, name, fallback, rule);
}

type CorruptValues = Partial<Record<'trans' | 'rot' | 'bias-radius' | 'bias-base', string>>;

/** The drift options: defaults, then what a fault profile sets for rotation, then explicit flags. */
function driftOptions(values: CorruptValues, faults: ParsedFaults, turnSign: number): CorruptOptions {
  const trans = num(values.trans, 'trans', DEFAULT_CORRUPT.trans);
  const ratio = faults.drift.rotationNoiseRatio;
  const turnError = faults.drift.turnScaleError;
  return {
    trans,
    rot: num(values.rot, 'rot', ratio !== undefined ? ratio * trans : DEFAULT_CORRUPT.rot),
    biasRadius: num(values['bias-radius'], 'bias-radius', DEFAULT_CORRUPT.biasRadius, BIAS),
    biasBase: num(values['bias-base'], 'bias-base', turnError !== undefined ? turnSign * turnError : DEFAULT_CORRUPT.biasBase, BIAS),
  };
}

/** "3 stall, 2 drop" for the final line. */
function faultSummary(injector: OdometryFaultInjector | undefined): string {
  if (!injector) return '';
  return Object.entries(injector.counts)
    .filter(([, n]) => n > 0)
    .map(([k, n]) => `${n} ${k}`)
    .join(', ');
}

async function corrupt(args: string[]): Promise<number> {
  const { values } = parseOptions(args, {
    in: { type: 'string' },
    out: { type: 'string' },
    seed: { type: 'string' },
    trans: { type: 'string' },
    rot: { type: 'string' },
    'bias-radius': { type: 'string' },
    'bias-base': { type: 'string' },
    ...LENIENT_OPTION,
    ...FAULT_ARG_OPTIONS,
    ...QUIET_OPTION,
  });
  if (values.help) {
    process.stdout.write(CORRUPT_HELP + '\n');
    return 0;
  }
  if (!values.in) throw new CliError('--in <log> is required');
  if (!values.out) throw new CliError('--out <log> is required');
  checkOutputs([{ option: '--out', path: values.out }], [{ option: '--in', path: values.in }]);
  const seed = numberOption(values.seed, 'seed', 1, { integer: true });
  const faults = parseFaultOptions(values);
  // Fault draws come from their own stream, so the drift of a given seed is the same with or without faults.
  const faultRng = new Rng(seed).fork();
  const options = driftOptions(values, faults, faultRng.chance(0.5) ? 1 : -1);
  const injector = hasFaults(faults.faults) ? new OdometryFaultInjector(faults.faults, faultRng) : undefined;
  const corrupter = new OdometryCorrupter(new Rng(seed), options, injector);
  const header = `rumbo log corrupt --seed ${seed} --trans ${options.trans} --rot ${options.rot} --bias-radius ${options.biasRadius} --bias-base ${options.biasBase}${faults.summary ? ' ' + faults.summary : ''}; TRUEPOS = original laser poses`;
  await corruptFile(values.in, values.lenient ?? false, values.out, corrupter, header, values.quiet ?? false);
  const events = faultSummary(injector);
  const lost = corrupter.dropped ? ` (${corrupter.dropped} lost)` : '';
  if (!values.quiet) process.stderr.write(`log corrupt: ${corrupter.scans} scans${lost}, seed ${seed}${events ? `; faults: ${events}` : ''} → ${values.out}\n`);
  return 0;
}

/**
 * Streams the log through the corrupter into the output, with progress. The output is a
 * temporary beside --out until the whole input has been read (AtomicFile): a failure leaves
 * an existing --out as it was.
 */
async function corruptFile(inPath: string, lenient: boolean, outPath: string, corrupter: OdometryCorrupter, header: string, quiet: boolean): Promise<void> {
  let bytes = 0;
  const input = new LogInput(inPath, { lenient, onBytes: (n) => (bytes += n) });
  const writer = createCarmenFileWriter(outPath);
  let wroteHeader = false;
  const progress = new Progress({ label: 'log corrupt', unit: 'bytes', total: input.size, quiet });
  try {
    for await (const { line, record } of input.entries()) {
      progress.update(bytes, `${corrupter.scans} scans`);
      if (!wroteHeader && record.type !== 'COMMENT') {
        await writer.write({ type: 'COMMENT', text: header });
        wroteHeader = true;
      }
      let out;
      try {
        out = corrupter.push(record);
      } catch (e) {
        throw new CliError(`${inPath}: line ${line}: ${(e as Error).message}`);
      }
      for (const r of out) await writer.write(r);
    }
    for (const r of corrupter.finish()) await writer.write(r);
    for (const w of input.finish()) process.stderr.write(`rumbo log: ${w}\n`);
    // A log with no scan is refused by every reader: do not write one.
    if (corrupter.scans === 0) throw new CliError(`${inPath}: the faults lost every scan (${corrupter.dropped} of ${corrupter.dropped}); lower --drop-rate or --kidnap-rate`);
  } catch (e) {
    await writer.abort();
    throw e;
  }
  await writer.close();
  progress.finish('');
}

async function poses(args: string[]): Promise<number> {
  const { values } = parseOptions(args, {
    in: { type: 'string' },
    out: { type: 'string' },
    which: { type: 'string' },
    format: { type: 'string' },
    ...LENIENT_OPTION,
  });
  if (values.help) {
    process.stdout.write(POSES_HELP + '\n');
    return 0;
  }
  if (!values.in) throw new CliError('--in <log> is required');
  if (values.out !== undefined) checkOutputs([{ option: '--out', path: values.out }], [{ option: '--in', path: values.in }]);
  const which = choiceOption(values.which, 'which', ['truth', 'odometry'] as const, 'truth');
  const format = choiceOption(values.format, 'format', ['tum', 'tsv'] as const, 'tum');
  const input = new LogInput(values.in, { lenient: values.lenient ?? false });
  let log;
  try {
    log = await collectLogTrajectories(input.entries());
  } catch (e) {
    if (e instanceof CliError) throw e;
    throw new CliError(`${values.in}: ${(e as Error).message}`);
  }
  for (const w of input.finish()) process.stderr.write(`rumbo log: ${w}\n`);
  const traj = which === 'truth' ? log.truth : log.odometry;
  if (!traj) throw new CliError(`${values.in}: no TRUEPOS lines (logs from 'rumbo log corrupt' and 'rumbo sim --log' have them)`);
  const text =
    format === 'tum'
      ? formatTum(
          traj.map((pose, i) => ({ stamp: log.stamps[i]!, pose })),
          [`rumbo log poses --which ${which} from ${values.in}`],
        )
      : formatPosesTsv(traj.map((pose, i) => ({ index: i, stamp: log.stamps[i]!, pose })));
  if (values.out) writeOutput(values.out, text, 'the poses');
  else process.stdout.write(text);
  return 0;
}

export async function run(args: string[]): Promise<number> {
  const [sub, ...rest] = args;
  if (sub === 'corrupt') return corrupt(rest);
  if (sub === 'poses') return poses(rest);
  if (sub === '--help' || sub === '-h') {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  if (!sub) throw new CliError(`missing subcommand (corrupt or poses)\n${HELP}`);
  throw new CliError(`unknown subcommand '${sub}' (have: corrupt, poses)`);
}
