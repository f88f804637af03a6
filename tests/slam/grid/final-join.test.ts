// A robot carried into a room it mapped long before, with the log ending soon after: live, the
// new segment gets too few global searches to be joined. Reading the trajectory at the end gives
// it the searches the live budget left out.
import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { GridSlam, type GridSlamInfo } from '../../../src/slam/grid/index.js';
import { castScan, type Wall } from './synthetic.js';

/** Room A (4 × 4 m) and room B (5 × 3 m), joined by a corridor, each furnished differently. */
function twoRooms(): Wall[] {
  return [
    [0, 0, 4, 0], [0, 4, 4, 4], [0, 0, 0, 4], [4, 0, 4, 1.5], [4, 2.5, 4, 4],
    [8, 0.5, 13, 0.5], [8, 3.5, 13, 3.5], [13, 0.5, 13, 3.5], [8, 0.5, 8, 1.5], [8, 2.5, 8, 3.5],
    [4, 1.5, 8, 1.5], [4, 2.5, 8, 2.5],
    [1, 0.6, 1.8, 0.6], [1.8, 0.6, 1.8, 1.0], [0.3, 3.2, 1.5, 3.5], [2.8, 3.0, 3.4, 3.0], [2.8, 3.0, 2.8, 3.6],
    [9.5, 0.9, 9.9, 0.9], [9.9, 0.9, 9.9, 1.3], [11.3, 3.2, 12.5, 2.6],
  ];
}

/** From B into A and back, then carried into A (the odometry blind to it, 5 s of scans lost) and driven `after` scans round a circle there. */
function run(after: number, options: ConstructorParameters<typeof GridSlam>[0]): { slam: GridSlam; truth: Pose2[]; infos: GridSlamInfo[] } {
  const walls = twoRooms();
  const truth: Pose2[] = [];
  for (let k = 0; k <= 105; k++) truth.push({ x: 12 - 0.1 * k, y: 2 + 0.1 * Math.sin(k / 8), theta: Math.PI });
  for (let k = 1; k <= 30; k++) truth.push({ x: 1.5, y: 2, theta: Math.PI - (Math.PI * k) / 30 });
  for (let k = 1; k <= 105; k++) truth.push({ x: 1.5 + 0.1 * k, y: 2 - 0.1 * Math.sin(k / 8), theta: 0 });
  const carriedAt = truth.length;
  for (let k = 0; k < after; k++) {
    const a = -Math.PI / 2 + (2 * Math.PI * k) / 80;
    truth.push({ x: 2.2 + 0.9 * Math.cos(a), y: 2 + 0.9 * Math.sin(a), theta: a + Math.PI / 2 });
  }
  const slam = new GridSlam({ submapScans: 8, ...options });
  const rng = new Rng(7);
  let odom: Pose2 = { x: 0, y: 0, theta: 0 };
  let stamp = 0;
  const infos: GridSlamInfo[] = [];
  for (let k = 0; k < truth.length; k++) {
    if (k > 0 && k !== carriedAt) odom = compose(odom, between(truth[k - 1]!, truth[k]!));
    stamp += k === carriedAt ? 5 : 0.2;
    const u = slam.update(castScan(walls, truth[k]!, { sigma: 0.005, rng, stamp, rangeMax: 8 }), { stamp, pose: odom });
    infos.push(u.info as GridSlamInfo);
  }
  return { slam, truth, infos };
}

/** How far the last scan is from where the truth puts it relative to scan 0 [m]. */
function endError(slam: GridSlam, truth: Pose2[]): number {
  const traj = slam.trajectory();
  const est = between(traj[0]!, traj[traj.length - 1]!);
  const tru = between(truth[0]!, truth[truth.length - 1]!);
  return Math.hypot(est.x - tru.x, est.y - tru.y);
}

describe('GridSlam at the end of a run that lost itself', () => {
  it('joins a part the live searches left apart, and only when asked to search', () => {
    // No closure search runs live (a budget spent elsewhere, or a log that ends soon after).
    const noLive = { closureEveryNodes: 1_000_000, closureEveryMetres: 10_000 };
    const live = run(45, { ...noLive, finalJoinSearches: 0 });
    expect(live.infos.some((i) => /started map segment 1/.test(i.warning ?? ''))).toBe(true);
    const liveErr = endError(live.slam, live.truth);
    const ended = run(45, noLive);
    const endedErr = endError(ended.slam, ended.truth);
    expect(liveErr).toBeGreaterThan(1);
    expect(endedErr).toBeLessThan(0.1);
    // Read again, the trajectory is the same: the searches ran once.
    const again = ended.slam.trajectory();
    expect(endError(ended.slam, ended.truth)).toBe(endedErr);
    expect(again.length).toBe(ended.truth.length);
  });
});
