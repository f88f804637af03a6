import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect } from 'vitest';
import { datasetPath, REPO_ROOT, requireShared } from '../../../bench/lib/shared-data.js';
import { main } from '../../../src/cli/main.js';

/** What `rumbo eval` prints (the parts these tests read). */
export interface EvalScore {
  local: { trans: { mean: number }; rot: { mean: number }; count: number };
  revisit: { trans: { mean: number }; rot: { mean: number }; count: number };
  ate: { rmse: number };
}

/** Runs the `rumbo` command line as a user would; its stdout, or throws with its stderr. */
export function rumbo(...args: string[]): string {
  const r = spawnSync(process.execPath, [join(REPO_ROOT, 'bin', 'rumbo.js'), ...args], { cwd: REPO_ROOT, encoding: 'utf8', timeout: 120_000 });
  if (r.status !== 0) throw new Error(`rumbo ${args.join(' ')}: exit ${r.status}\n${r.stderr}`);
  return r.stdout;
}

/**
 * As a user would: `rumbo log corrupt --faults <profile> --seed <seed>` on a shared log
 * (`aces`, `intel`), `rumbo slam --engine grid` (in this process, so a mutation test sees the
 * engine it runs), and `rumbo eval` of its poses and of the log's odometry.
 */
export async function gridSlamOnCorrupted(dataset: 'aces' | 'intel', faults: string, seed: number): Promise<{ score: EvalScore; odometry: EvalScore }> {
  const dir = mkdtempSync(join(tmpdir(), `rumbo-${dataset}-${faults}-`));
  const log = join(dir, `${faults}.log`);
  rumbo('log', 'corrupt', '--in', requireShared(datasetPath(`${dataset}-corrected.log.gz`)), '--out', log, '--faults', faults, '--seed', String(seed), '--quiet');
  expect(await main(['slam', '--engine', 'grid', '--log', log, '--out', join(dir, 'poses.tsv'), '--quiet'])).toBe(0);
  return {
    score: JSON.parse(rumbo('eval', '--log', log, '--est', join(dir, 'poses.tsv'))) as EvalScore,
    odometry: JSON.parse(rumbo('eval', '--log', log, '--est', 'odometry')) as EvalScore,
  };
}
