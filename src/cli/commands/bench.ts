import { readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CliError } from '../errors.js';

/**
 * `rumbo bench <name> [options]` runs bench/<name>.ts, which exports
 * `run(args: string[]): Promise<void>` and prints its figures. `rumbo bench` alone lists them.
 * Benchmarks print numbers; they never pass or fail on time.
 */
const benchDir = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..', 'bench');

/**
 * Runs `fn` with stderr writes dropped: the benchmarks write their own progress lines, and
 * --quiet should silence them without each benchmark parsing it. Errors still reach the
 * user: they propagate to main(), which prints them after stderr is restored.
 */
async function withoutStderr(fn: () => Promise<void>): Promise<void> {
  const write = process.stderr.write;
  process.stderr.write = (() => true) as typeof process.stderr.write;
  try {
    await fn();
  } finally {
    process.stderr.write = write;
  }
}

function available(): string[] {
  return readdirSync(benchDir)
    .filter((f) => f.endsWith('.ts') && !f.startsWith('_'))
    .map((f) => f.slice(0, -3))
    .sort();
}

export const HELP = `usage: rumbo bench <name|all> [--quiet] [options of that benchmark]

Runs bench/<name>.ts, which prints figures (speed and memory targets live here, never in tests).
'rumbo bench' alone lists the benchmarks on stderr. --quiet, -q drops the benchmark's progress
lines on stderr; its figures still go to stdout.`;

export async function run(args: string[]): Promise<number> {
  const quiet = args.includes('--quiet') || args.includes('-q');
  const [name, ...rest] = args.filter((a) => a !== '--quiet' && a !== '-q');
  const names = available();
  if (name === '--help' || name === '-h') {
    process.stdout.write(`${HELP}\nbenchmarks: ${names.join(', ')}\n`);
    return 0;
  }
  if (!name) throw new CliError(`missing benchmark name (have: ${names.join(', ')}, all)`);
  const todo = name === 'all' ? names : [name];
  for (const n of todo) {
    if (!names.includes(n)) throw new CliError(`unknown benchmark '${n}' (have: ${names.join(', ')})`);
    const mod = (await import(join(benchDir, `${n}.ts`))) as { run(args: string[]): Promise<void> };
    await (quiet ? withoutStderr(() => mod.run(rest)) : mod.run(rest));
  }
  return 0;
}
