import { describe, expect, it } from 'vitest';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { runClosedLoop } from '../../src/cli/sim-closed.js';
import { parseCarmenText } from '../../src/io/carmen/reader.js';
import { absoluteTrajectoryError } from '../../src/eval/ate.js';
import { getPreset } from '../../src/scene/presets.js';
import type { Pose2 } from '../../src/core/pose.js';

describe('rumbo sim (closed loop): the result JSON agrees with the log it wrote', () => {
  it('seed-floor, GridSlam: outcome, distances, time and both ATEs match what the CARMEN log shows', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-sim-values-'));
    const out = join(dir, 'r.json');
    const log = join(dir, 'r.clf');
    expect(await runClosedLoop(['--scene', 'seed-floor', '--slam', 'grid', '--seed', '3', '--max-seconds', '240', '--out', out, '--log', log, '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(out, 'utf8')) as Record<string, unknown>;
    expect(r).toMatchObject({ scene: 'seed-floor', seed: 3, planner: 'grid', slam: 'grid', outcome: 'reached', collisions: 0 });
    const recs = await parseCarmenText(readFileSync(log, 'utf8'));
    const truePos = recs.flatMap((x) => (x.type === 'TRUEPOS' ? [x] : []));
    expect(r.steps).toBe(truePos.length);
    const truth: Pose2[] = truePos.map((x) => x.truePose);
    const odo: Pose2[] = truePos.map((x) => x.odomPose);
    // Odometry's ATE from the log's own poses (written to 6 decimals): the same figure.
    expect(r.odometryAteRmseM as number).toBeCloseTo(absoluteTrajectoryError(odo, truth).rmse, 4);
    // The SLAM estimate is not in the log; it must at least beat the odometry clearly.
    expect(r.ateRmseM as number).toBeLessThan(0.5 * (r.odometryAteRmseM as number));
    // Path length: the true trajectory's length, within the log's rounding.
    let len = 0;
    for (let k = 1; k < truth.length; k++) len += Math.hypot(truth[k]!.x - truth[k - 1]!.x, truth[k]!.y - truth[k - 1]!.y);
    expect(r.pathLengthM as number).toBeCloseTo(len, 2);
    // Simulated time: the span of the log's stamps, plus the first scan's period at most.
    const span = truePos[truePos.length - 1]!.stamp - truePos[0]!.stamp;
    expect(r.simSeconds as number).toBeGreaterThanOrEqual(span - 1e-6);
    expect(r.simSeconds as number).toBeLessThanOrEqual(span + 0.25);
    // Final goal distance: from the last true pose to the scene's goal, inside the tolerance.
    const goal = getPreset('seed-floor')!.goal;
    const last = truth[truth.length - 1]!;
    expect(r.finalGoalDistanceM as number).toBeCloseTo(Math.hypot(goal.x - last.x, goal.y - last.y), 2);
    expect(r.finalGoalDistanceM as number).toBeLessThan(0.25);
    // The shortest path is a real reference: shorter than the path driven, not absurdly so.
    expect(r.shortestPathM as number).toBeLessThanOrEqual(r.pathLengthM as number);
    expect(r.pathLengthM as number).toBeLessThan(1.3 * (r.shortestPathM as number));
    expect(r.wallSeconds as number).toBeGreaterThan(0);
  });
});
