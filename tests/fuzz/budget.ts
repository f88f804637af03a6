/**
 * The fuzz suite's budget (tests/fuzz): a fixed seed, so a run replays exactly (CI and a
 * failure report see the same inputs), and run counts sized for a few seconds per target.
 * RUMBO_FUZZ_SEED explores other inputs; RUMBO_FUZZ_SCALE multiplies every run count (e.g. 20
 * for a long soak). fast-check prints the seed and path of a failure, which replay it.
 */
import type { Parameters } from 'fast-check';

export const FUZZ_SEED = Number(process.env.RUMBO_FUZZ_SEED ?? 15);
const SCALE = Number(process.env.RUMBO_FUZZ_SCALE ?? 1);

/** fast-check parameters for `runs` runs (times the scale), seeded. */
export function budget(runs: number): Parameters<unknown> {
  return { numRuns: Math.max(1, Math.round(runs * SCALE)), seed: FUZZ_SEED, endOnFailure: true };
}

/** One line, no stack: what a message to the user must be. */
export function isOneLine(message: string): boolean {
  return message.length > 0 && !message.includes('\n') && !/\n\s+at /.test(message);
}
