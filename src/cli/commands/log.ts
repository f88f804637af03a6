import { CliError } from '../errors.js';

// Placeholder until its issue lands; replaced by the real command.
export async function run(_args: string[]): Promise<number> {
  throw new CliError('not built yet');
}
