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

function available(): string[] {
  return readdirSync(benchDir)
    .filter((f) => f.endsWith('.ts') && !f.startsWith('_'))
    .map((f) => f.slice(0, -3))
    .sort();
}

export async function run(args: string[]): Promise<number> {
  const [name, ...rest] = args;
  const names = available();
  if (!name || name === '--help') {
    process.stdout.write(`usage: rumbo bench <${names.join('|')}|all> [options]\n`);
    return name ? 0 : 2;
  }
  const todo = name === 'all' ? names : [name];
  for (const n of todo) {
    if (!names.includes(n)) throw new CliError(`unknown benchmark '${n}' (have: ${names.join(', ')})`);
    const mod = (await import(join(benchDir, `${n}.ts`))) as { run(args: string[]): Promise<void> };
    await mod.run(rest);
  }
  return 0;
}
