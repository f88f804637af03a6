/**
 * `rumbo sim`: with --commands, an open-loop run of wheel commands (src/cli/sim-open.ts);
 * without, a closed-loop mission with SLAM and a planner (src/cli/sim-closed.ts).
 */
import { HELP } from '../sim-help.js';

export { HELP };

export async function run(args: string[]): Promise<number> {
  if (args.includes('--help') || args.includes('-h')) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  if (args.includes('--commands') || args.some((a) => a.startsWith('--commands='))) {
    const { runOpenLoop } = await import('../sim-open.js');
    return runOpenLoop(args);
  }
  const { runClosedLoop } = await import('../sim-closed.js');
  return runClosedLoop(args);
}
