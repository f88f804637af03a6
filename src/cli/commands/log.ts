import { existsSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { Rng } from '../../core/rng.js';
import { CliError } from '../errors.js';
import { CarmenParseError } from '../../io/carmen/parse.js';
import { DEFAULT_CORRUPT, OdometryCorrupter } from '../../io/carmen/corrupt.js';
import { createCarmenFileWriter, readCarmenFileEntries } from '../../io/carmen/node.js';

const HELP = `usage: rumbo log corrupt --in <log[.gz]> --out <log[.gz]> [--seed N] [noise options]

Turns a corrected CARMEN log (laser poses = reference trajectory) into one whose laser poses
drift like a real robot's odometry. The reference poses are kept as TRUEPOS lines (one after
each scan, same stamp); ODOM/RLASER poses get the same drift, interpolated in time.
Each motion between scans (distance d [m], turn Δθ [rad]) gets Gaussian noise, then a bias:
  --trans T        distance noise σ = T·(d + 0.1·|Δθ|) [m]: T metres per metre   (default ${DEFAULT_CORRUPT.trans})
  --rot R          turn noise σ = R·(|Δθ| + d) [rad]: R rad per rad and per metre (default ${DEFAULT_CORRUPT.rot})
  --bias-radius B  every translation scaled by 1+B (wheel radius error)           (default ${DEFAULT_CORRUPT.biasRadius})
  --bias-base B    every rotation scaled by 1+B (wheel base error)                (default ${DEFAULT_CORRUPT.biasBase})
  --seed N         random seed; the same log and seed give the same output       (default 1)
The output is gzipped when its name ends in .gz.`;

function num(v: string | undefined, name: string, fallback: number): number {
  if (v === undefined) return fallback;
  const x = Number(v);
  if (!Number.isFinite(x)) throw new CliError(`--${name}: expected a number, got '${v}'`);
  return x;
}

async function corrupt(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args,
    options: {
      in: { type: 'string' },
      out: { type: 'string' },
      seed: { type: 'string' },
      trans: { type: 'string' },
      rot: { type: 'string' },
      'bias-radius': { type: 'string' },
      'bias-base': { type: 'string' },
      help: { type: 'boolean', short: 'h' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  if (!values.in) throw new CliError('--in <log> is required');
  if (!values.out) throw new CliError('--out <log> is required');
  if (!existsSync(values.in)) throw new CliError(`${values.in}: no such file`);
  const seed = num(values.seed, 'seed', 1);
  if (!Number.isInteger(seed)) throw new CliError(`--seed: expected an integer, got '${values.seed}'`);
  const options = {
    trans: num(values.trans, 'trans', DEFAULT_CORRUPT.trans),
    rot: num(values.rot, 'rot', DEFAULT_CORRUPT.rot),
    biasRadius: num(values['bias-radius'], 'bias-radius', DEFAULT_CORRUPT.biasRadius),
    biasBase: num(values['bias-base'], 'bias-base', DEFAULT_CORRUPT.biasBase),
  };
  const corrupter = new OdometryCorrupter(new Rng(seed), options);
  const writer = createCarmenFileWriter(values.out);
  let wroteHeader = false;
  try {
    for await (const { line, record } of readCarmenFileEntries(values.in)) {
      if (!wroteHeader && record.type !== 'COMMENT') {
        await writer.write({
          type: 'COMMENT',
          text: `rumbo log corrupt --seed ${seed} --trans ${options.trans} --rot ${options.rot} --bias-radius ${options.biasRadius} --bias-base ${options.biasBase}; TRUEPOS = original laser poses`,
        });
        wroteHeader = true;
      }
      let out;
      try {
        out = corrupter.push(record);
      } catch (e) {
        throw new CliError(`${values.in}: line ${line}: ${(e as Error).message}`);
      }
      for (const r of out) await writer.write(r);
    }
    for (const r of corrupter.finish()) await writer.write(r);
  } catch (e) {
    await writer.close().catch(() => undefined);
    if (e instanceof CarmenParseError) throw new CliError(`${values.in}: ${e.message}`);
    throw e;
  }
  await writer.close();
  process.stderr.write(`log corrupt: ${corrupter.scans} scans, seed ${seed} → ${values.out}\n`);
  return 0;
}

export async function run(args: string[]): Promise<number> {
  const [sub, ...rest] = args;
  if (sub === 'corrupt') return corrupt(rest);
  if (!sub || sub === '--help' || sub === '-h') {
    process.stdout.write(HELP + '\n');
    return sub ? 0 : 2;
  }
  throw new CliError(`unknown subcommand '${sub}' (have: corrupt)`);
}
