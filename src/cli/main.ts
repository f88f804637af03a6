import { readFileSync } from 'node:fs';
import { describeFsError } from '../io/files/node.js';
import { CliError } from './errors.js';

/**
 * The `rumbo` command line. Each command lives in src/cli/commands/<name>.ts and exports
 * `HELP` (its usage text) and `run(args: string[]): Promise<number>`. Progress goes to
 * stderr, results to stdout or --out. Exit codes: 0 success, 1 internal error, 2 usage error
 * or bad input; `rumbo sim` adds one code per mission outcome (see its HELP).
 */
interface CommandModule {
  HELP: string;
  run(args: string[]): Promise<number>;
}

const COMMANDS: Record<string, { summary: string; load: () => Promise<CommandModule> }> = {
  sim: { summary: 'run a scene headless (open loop with --commands, else closed loop)', load: () => import('./commands/sim.js') },
  slam: { summary: 'run SLAM over a CARMEN log', load: () => import('./commands/slam.js') },
  eval: { summary: 'score a trajectory against a log with TRUEPOS', load: () => import('./commands/eval.js') },
  lds: { summary: 'lds decode <capture>: decode a raw LDS byte capture', load: () => import('./commands/lds.js') },
  log: { summary: 'log corrupt | log poses: add drifting odometry to a log, or write its trajectories', load: () => import('./commands/log.js') },
  bench: { summary: 'bench <sim|slam|grid|planners|…>: benchmarks that print figures', load: () => import('./commands/bench.js') },
  help: { summary: 'help <command>: that command\'s options', load: async () => ({ HELP: 'usage: rumbo help <command>', run: async () => 0 }) },
};

export function version(): string {
  const pkg = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')) as { version: string };
  return pkg.version;
}

export function usage(): string {
  const lines = ['usage: rumbo <command> [options]', '       rumbo --version', '', 'commands:'];
  for (const [name, c] of Object.entries(COMMANDS)) lines.push(`  ${name.padEnd(7)} ${c.summary}`);
  lines.push('', "Run 'rumbo help <command>' or 'rumbo <command> --help' for a command's options.");
  return lines.join('\n');
}

export async function main(argv: string[]): Promise<number> {
  // `rumbo log poses … | head`: the reader has what it wanted; stop quietly, not with a trace.
  process.stdout.on('error', (e: NodeJS.ErrnoException) => {
    if (e.code === 'EPIPE') process.exit(0);
    throw e;
  });
  const [name, ...rest] = argv;
  if (name === '--version' || name === '-V') {
    process.stdout.write(`rumbo ${version()}\n`);
    return 0;
  }
  if (name === '--help' || name === '-h') {
    process.stdout.write(usage() + '\n');
    return 0;
  }
  if (!name) {
    process.stderr.write(usage() + '\n');
    return 2;
  }
  if (name === 'help') {
    const topic = rest[0];
    if (!topic) {
      process.stdout.write(usage() + '\n');
      return 0;
    }
    const c = COMMANDS[topic];
    if (!c || topic === 'help') {
      process.stderr.write(`rumbo help: unknown command '${topic}'\n${usage()}\n`);
      return 2;
    }
    process.stdout.write((await c.load()).HELP + '\n');
    return 0;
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
    const err = e as NodeJS.ErrnoException;
    if (typeof err.code === 'string' && err.code.startsWith('ERR_PARSE_ARGS')) {
      process.stderr.write(`rumbo ${name}: ${err.message.replace(/\s*\n\s*/g, ' ')} (see 'rumbo help ${name}')\n`);
      return 2;
    }
    // A file the command could not open, read or write, whichever: one line naming it.
    if (typeof err.code === 'string' && err.path) {
      process.stderr.write(`rumbo ${name}: ${err.path}: ${describeFsError(err)}\n`);
      return 2;
    }
    process.stderr.write(`rumbo ${name}: internal error: ${err.stack ?? String(e)}\n`);
    return 1;
  }
}
