import { beforeAll, describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { datasetPath, REPO_ROOT, requireShared } from '../../../bench/lib/shared-data.js';
import { main } from '../../../src/cli/main.js';

/**
 * A stall over a turn on a key-framed log, with a base that turns badly (`rumbo log corrupt
 * --faults real --seed 1` on ACES): at scans 230–233 the odometry froze through a turn on the
 * spot and a drive on, and scan 234 brought it back. With the odometry prior's travel held where
 * the misjudged turns sent it, the run ended with a part of the map 85–90° turned at a corridor
 * crossing: 38.5 m of revisit error. Turned about the anchor with the heading the scan finds
 * (within 3σ of that motion's rotation error), the catch-up matches the odometry's motion since
 * the anchor at 0.80, where the robot is.
 */
interface Score {
  revisit: { trans: { mean: number }; rot: { mean: number }; count: number };
  ate: { rmse: number };
}
let score: Score;
let odometry: Score;

function rumbo(...args: string[]): string {
  const r = spawnSync(process.execPath, [join(REPO_ROOT, 'bin', 'rumbo.js'), ...args], { cwd: REPO_ROOT, encoding: 'utf8', timeout: 120_000 });
  if (r.status !== 0) throw new Error(`rumbo ${args.join(' ')}: exit ${r.status}\n${r.stderr}`);
  return r.stdout;
}

beforeAll(async () => {
  const dir = mkdtempSync(join(tmpdir(), 'rumbo-catch-up-'));
  const log = join(dir, 'real.log');
  rumbo('log', 'corrupt', '--in', requireShared(datasetPath('aces-corrected.log.gz')), '--out', log, '--faults', 'real', '--seed', '1', '--quiet');
  // In this process, so a mutation test sees the engine it runs.
  expect(await main(['slam', '--engine', 'grid', '--log', log, '--out', join(dir, 'poses.tsv'), '--quiet'])).toBe(0);
  score = JSON.parse(rumbo('eval', '--log', log, '--est', join(dir, 'poses.tsv'))) as Score;
  odometry = JSON.parse(rumbo('eval', '--log', log, '--est', 'odometry')) as Score;
}, 180_000);

describe('rumbo slam --engine grid on ACES with the real fault mix (seed 1)', () => {
  it('comes out of a stall over a turn where the robot is: revisits within 0.1 m and 1°, where the odometry is off by tens of metres', () => {
    expect(score.revisit.count).toBeGreaterThan(500);
    expect(odometry.revisit.trans.mean).toBeGreaterThan(10);
    expect(score.revisit.trans.mean).toBeLessThan(0.1);
    expect(score.revisit.rot.mean).toBeLessThan(1);
    expect(score.ate.rmse).toBeLessThan(0.4);
  });
});
