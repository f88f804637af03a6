import { CliError } from './errors.js';

/**
 * The `rumbo` command line. Each command lives in src/cli/commands/<name>.ts and exports
 * `run(args: string[]): Promise<number>`. Progress goes to stderr, results to stdout or --out.
 */
const COMMANDS: Record<string, { summary: string; load: () => Promise<{ run(args: string[]): Promise<number> }> }> = {
  sim: { summary: 'run a scene headless (open loop with --commands, else closed loop)', load: () => import('./commands/sim.js') },
  slam: { summary: 'run SLAM over a CARMEN log', load: () => import('./commands/slam.js') },
  eval: { summary: 'score a trajectory against a log with TRUEPOS', load: () => import('./commands/eval.js') },
  lds: { summary: 'lds decode <capture>: decode a raw LDS byte capture', load: () => import('./commands/lds.js') },
  log: { summary: 'log corrupt: add drifting odometry to a log', load: () => import('./commands/log.js') },
  bench: { summary: 'bench <sim|slam|grid|planners|…>: benchmarks that print figures', load: () => import('./commands/bench.js') },
};

export function usage(): string {
  const lines = ['usage: rumbo <command> [options]', '', 'commands:'];
  for (const [name, c] of Object.entries(COMMANDS)) lines.push(`  ${name.padEnd(7)} ${c.summary}`);
  lines.push('', "Run 'rumbo <command> --help' for a command's options.");
  return lines.join('\n');
}

export async function main(argv: string[]): Promise<number> {
  const [name, ...rest] = argv;
  if (!name || name === '--help' || name === '-h' || name === 'help') {
    process.stdout.write(usage() + '\n');
    return name ? 0 : 2;
  }
  const cmd = COMMANDS[name];
  if (!cmd) {
    process.stderr.write(`rumbo: unknown command '${name}'\n${usage()}\n`);
    return 2;
  }
  try {
    const mod = await cmd.load();
    return await mod.run(rest);
  } catch (e) {
    if (e instanceof CliError) {
      process.stderr.write(`rumbo ${name}: ${e.message}\n`);
      return e.exitCode;
    }
    if (e instanceof TypeError && (e as NodeJS.ErrnoException).code === 'ERR_PARSE_ARGS_UNKNOWN_OPTION') {
      process.stderr.write(`rumbo ${name}: ${e.message}\n`);
      return 2;
    }
    const err = e as NodeJS.ErrnoException;
    if (typeof err.code === 'string' && err.code.startsWith('ERR_PARSE_ARGS')) {
      process.stderr.write(`rumbo ${name}: ${err.message}\n`);
      return 2;
    }
    if (err.code === 'ENOENT' && err.path) {
      process.stderr.write(`rumbo ${name}: ${err.path}: no such file\n`);
      return 2;
    }
    process.stderr.write(`rumbo ${name}: internal error: ${err.stack ?? String(e)}\n`);
    return 1;
  }
}
