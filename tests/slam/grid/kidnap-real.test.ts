/**
 * Short carries on a real robot's log (issue 10, `rumbo log corrupt --faults kidnap` on ACES, 1 m
 * between scans): the robot is lifted and put down 2 m on along a corridor, one scan is lost and
 * the odometry sees none of it. The put-down scan must be placed where the robot was put down.
 *  - seed 1, scan 37: the scan came 2.0 periods after the last (one lost); constant velocity
 *    taken per scan, not per second, predicted 1 m, and "it stood still" matched best.
 *  - seed 2, scan 53: constant velocity found the truth (0.76), but the submap, seen more often
 *    where the robot was picked up, scored "it stood still" higher (0.84); the previous scan,
 *    joined to this one by standing still, is looked through at 6 % of its points, by the
 *    truth at 1 %.
 * Both left the rest of the run 1.9–2.2 m behind the truth from there on.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { loadLog, type LoadedLog } from '../../../bench/_grid-common.js';
import { datasetPath, requireShared } from '../../../bench/lib/shared-data.js';
import { run as logCommand } from '../../../src/cli/commands/log.js';
import { between, type Pose2 } from '../../../src/core/pose.js';
import { createSlam } from '../../../src/slam/index.js';

const logs = new Map<number, LoadedLog>();

beforeAll(async () => {
  const dir = mkdtempSync(join(tmpdir(), 'rumbo-kidnap-'));
  for (const seed of [1, 2]) {
    const out = join(dir, `aces-kidnap-${seed}.log`);
    const code = await logCommand(['corrupt', '--in', requireShared(datasetPath('aces-corrected.log.gz')), '--out', out, '--seed', String(seed), '--faults', 'kidnap', '--quiet']);
    if (code !== 0) throw new Error(`rumbo log corrupt --seed ${seed} failed`);
    logs.set(seed, await loadLog(out));
  }
}, 120_000);

/** GridSlam over the first `n` scans; the estimate's error [m] of the motion from scan `a` to each later scan up to `b`. */
function errorsFrom(log: LoadedLog, n: number, a: number, b: number): number[] {
  const slam = createSlam('grid', {});
  for (let i = 0; i < n; i++) slam.update(log.scans[i]!, log.odometry[i]!);
  const est: Pose2[] = slam.trajectory();
  const out: number[] = [];
  for (let j = a + 1; j <= b; j++) {
    const e = between(est[a]!, est[j]!);
    const t = between(log.truth[a]!, log.truth[j]!);
    out.push(Math.hypot(e.x - t.x, e.y - t.y));
  }
  return out;
}

describe('ACES with short carries along its corridors', () => {
  it.each([
    [1, 34, 42, 37],
    [2, 50, 58, 53],
  ])('seed %i: every scan after the put-down stays where it was taken, relative to scan %i', (seed, a, b, putDown) => {
    const log = logs.get(seed)!;
    // The carry is there: the odometry did not move across it while the truth moved 2 m.
    const odo = between(log.odometry[putDown - 1]!.pose, log.odometry[putDown]!.pose);
    const truth = between(log.truth[putDown - 1]!, log.truth[putDown]!);
    expect(Math.hypot(odo.x, odo.y)).toBeLessThan(0.01);
    expect(Math.hypot(truth.x, truth.y)).toBeGreaterThan(1.8);
    for (const e of errorsFrom(log, b + 10, a, b)) expect(e).toBeLessThan(0.2);
  }, 60_000);
});
