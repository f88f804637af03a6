// A robot carried to a room it has not mapped yet starts a new map segment, placed by a guess
// that is metres and half a turn off; when it later drives into the first room, the two
// segments must be joined although no search near the guess could find the place.
import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { GridSlam, type GridSlamInfo } from '../../../src/slam/grid/index.js';
import { castScan, type Wall } from './synthetic.js';

/**
 * Room A (4 × 4 m, x 0–4) and room B (5 × 3 m, x 8–13), each with its own furniture, joined by a
 * corridor at y 1.5–2.5. (Two rooms of the same size and shape are another matter: put down in
 * the one it has not seen, the robot re-localises in the other; see docs/grid-slam.md.)
 */
function twoRooms(): Wall[] {
  return [
    // A, with doorway east.
    [0, 0, 4, 0], [0, 4, 4, 4], [0, 0, 0, 4], [4, 0, 4, 1.5], [4, 2.5, 4, 4],
    // B, with doorway west.
    [8, 0.5, 13, 0.5], [8, 3.5, 13, 3.5], [13, 0.5, 13, 3.5], [8, 0.5, 8, 1.5], [8, 2.5, 8, 3.5],
    [4, 1.5, 8, 1.5],
    [4, 2.5, 8, 2.5],
    // A's furniture: a table and a shelf; B's: a pillar and a sofa at an angle.
    [1, 0.6, 1.8, 0.6], [1.8, 0.6, 1.8, 1.0], [0.3, 3.2, 1.5, 3.5], [2.8, 3.0, 3.4, 3.0], [2.8, 3.0, 2.8, 3.6],
    [9.5, 0.9, 9.9, 0.9], [9.9, 0.9, 9.9, 1.3], [11.3, 3.2, 12.5, 2.6],
  ];
}

/** Drives `slam` along `truth` in `walls`, one scan every 0.2 s (a laser of `fov` rad), carried before scan `carriedAt` (or each of them): the odometry misses the carry, and 5 s of scans are lost. */
function drive(slam: GridSlam, walls: Wall[], truth: Pose2[], carriedAt: number | number[], rng: Rng, fov = 2 * Math.PI): GridSlamInfo[] {
  const carries = new Set(Array.isArray(carriedAt) ? carriedAt : [carriedAt]);
  let odom: Pose2 = { x: 0, y: 0, theta: 0 };
  const infos: GridSlamInfo[] = [];
  let stamp = 0;
  for (let k = 0; k < truth.length; k++) {
    if (k > 0 && !carries.has(k)) odom = compose(odom, between(truth[k - 1]!, truth[k]!));
    stamp += carries.has(k) ? 5 : 0.2;
    const u = slam.update(castScan(walls, truth[k]!, { sigma: 0.005, rng, stamp, rangeMax: 8, fov, beams: fov < 2 * Math.PI ? 181 : 360 }), { stamp, pose: odom });
    infos.push(u.info as GridSlamInfo);
  }
  return infos;
}

/** The end of the run sits where the truth says relative to its start: within 0.1 m and 0.03 rad. */
function expectEndAsTruth(slam: GridSlam, truth: Pose2[]): void {
  const traj = slam.trajectory();
  const est = between(traj[0]!, traj[traj.length - 1]!);
  const tru = between(truth[0]!, truth[truth.length - 1]!);
  expect(Math.hypot(est.x - tru.x, est.y - tru.y)).toBeLessThan(0.1);
  expect(Math.abs(Math.atan2(Math.sin(est.theta - tru.theta), Math.cos(est.theta - tru.theta)))).toBeLessThan(0.03);
}

/** The carry both tests below run: A northwards, then put down in B facing west and driven into A; the odometry blind to the carry. */
function carryRun(): { truth: Pose2[]; slam: GridSlam; infos: GridSlamInfo[] } {
  const walls = twoRooms();
  const truth: Pose2[] = [];
  for (let k = 0; k <= 24; k++) truth.push({ x: 2 + 0.05 * Math.sin(k / 4), y: 0.8 + 0.1 * k, theta: Math.PI / 2 });
  const carriedAt = truth.length;
  // Put down in B facing west, then driven west through the corridor into A, to x = 1. The
  // odometry, blind to the carry, goes on northwards: the new segment runs off the building.
  for (let k = 0; k <= 110; k++) truth.push({ x: 12 - 0.1 * k, y: 2 + 0.15 * Math.sin(k / 9), theta: Math.PI + 0.06 * Math.cos(k / 9) });
  const slam = new GridSlam();
  return { truth, slam, infos: drive(slam, walls, truth, carriedAt, new Rng(12)) };
}

describe('GridSlam joining a segment that started where the robot was put down', () => {
  it('after the join every scan sits where the truth says: the new segment moved whole, with the scans it could not match before it began', () => {
    const { truth, slam, infos } = carryRun();
    const first = infos.findIndex((i) => /first scan of map segment 1/.test(i.note ?? ''));
    const carried = truth.findIndex((p) => p.x > 5);
    expect(first).toBeGreaterThan(carried); // some scans after the carry were refused before the segment began
    const traj = slam.trajectory();
    let worst = 0;
    let worstAngle = 0;
    for (let k = 0; k < truth.length; k++) {
      // Each scan's pose seen from scan 0, against the truth's.
      const est = between(traj[0]!, traj[k]!), tru = between(truth[0]!, truth[k]!);
      worst = Math.max(worst, Math.hypot(est.x - tru.x, est.y - tru.y));
      worstAngle = Math.max(worstAngle, Math.abs(Math.atan2(Math.sin(est.theta - tru.theta), Math.cos(est.theta - tru.theta))));
    }
    expect(worst).toBeLessThan(0.15);
    expect(worstAngle).toBeLessThan(0.05);
  });

  it('finds the first room again from the second, metres and a quarter turn from where the new segment was placed', () => {
    const { truth, slam, infos } = carryRun();
    // The carry was noticed and B could not be found in A's map: a new segment.
    expect(infos.some((i) => /started map segment 1/.test(i.warning ?? ''))).toBe(true);
    // Back in A, the end of the run sits where the truth says relative to its start.
    expectEndAsTruth(slam, truth);
  });
});

/**
 * From B west through the corridor into A and back to B, then carried back into A (before scan
 * `carriedAt`) and driven `after` scans round a circle there: small submaps (8 scans) make A's
 * lie among many.
 */
function longBefore(after: number): { walls: Wall[]; truth: Pose2[]; carriedAt: number } {
  const truth: Pose2[] = [];
  for (let k = 0; k <= 105; k++) truth.push({ x: 12 - 0.1 * k, y: 2 + 0.1 * Math.sin(k / 8), theta: Math.PI });
  for (let k = 1; k <= 30; k++) truth.push({ x: 1.5, y: 2, theta: Math.PI - (Math.PI * k) / 30 });
  for (let k = 1; k <= 105; k++) truth.push({ x: 1.5 + 0.1 * k, y: 2 - 0.1 * Math.sin(k / 8), theta: 0 });
  const carriedAt = truth.length;
  for (let k = 0; k < after; k++) {
    const a = -Math.PI / 2 + (2 * Math.PI * k) / 80;
    truth.push({ x: 2.2 + 0.9 * Math.cos(a), y: 2 + 0.9 * Math.sin(a), theta: a + Math.PI / 2 });
  }
  return { walls: twoRooms(), truth, carriedAt };
}

describe('GridSlam put down in a room it mapped long before', () => {
  it('finds that room among many finished submaps, by what the scans look like, and joins the new segment to it', () => {
    // Driven twice round the circle after the carry.
    const { walls, truth, carriedAt } = longBefore(161);
    const slam = new GridSlam({ submapScans: 8 });
    const infos = drive(slam, walls, truth, carriedAt, new Rng(7));
    // Not found in the active submaps (B's): a new segment, placed by a guess in B.
    expect(infos.some((i) => /started map segment 1/.test(i.warning ?? ''))).toBe(true);
    expectEndAsTruth(slam, truth);
  });

  it('at the end of the run, joins a part the live searches left apart, and only when asked to', () => {
    // No closure search runs live (a budget spent elsewhere, or a log that ends soon after the
    // carry): reading the trajectory gives the new segment the searches left out.
    const noLive = { submapScans: 8, closureEveryNodes: 1_000_000, closureEveryMetres: 10_000 };
    const endError = (finalJoinSearches?: number) => {
      const { walls, truth, carriedAt } = longBefore(45);
      const slam = new GridSlam({ ...noLive, ...(finalJoinSearches === undefined ? {} : { finalJoinSearches }) });
      const infos = drive(slam, walls, truth, carriedAt, new Rng(7));
      expect(infos.some((i) => /started map segment 1/.test(i.warning ?? ''))).toBe(true);
      const end = () => {
        const traj = slam.trajectory();
        const est = between(traj[0]!, traj[traj.length - 1]!), tru = between(truth[0]!, truth[truth.length - 1]!);
        return Math.hypot(est.x - tru.x, est.y - tru.y);
      };
      const first = end();
      // Read again, the trajectory is the same: each node is searched once.
      expect(end()).toBe(first);
      return first;
    };
    expect(endError(0)).toBeGreaterThan(1);
    expect(endError()).toBeLessThan(0.1);
  });
});

describe('GridSlam carried twice before a new segment began', () => {
  it('places the scans between the two carries, which no match placed, where they were', () => {
    const { walls, truth } = longBefore(0);
    const first = truth.length;
    // Carried into A: six scans there, none of which the wide search around B finds.
    for (let k = 0; k < 6; k++) truth.push({ x: 1.2 + 0.1 * k, y: 2.6 - 0.05 * k, theta: -0.3 });
    const second = truth.length;
    // Carried again, back into B: the new segment's first scan, then a drive west there.
    for (let k = 0; k < 40; k++) truth.push({ x: 12 - 0.08 * k, y: 2.1, theta: Math.PI });
    const slam = new GridSlam({ submapScans: 8 });
    const infos = drive(slam, walls, truth, [first, second], new Rng(9));
    expect(infos[second]!.note ?? '').toMatch(/first scan of map segment 1/);
    const traj = slam.trajectory();
    for (let k = first; k < second; k++) {
      const est = between(traj[0]!, traj[k]!), tru = between(truth[0]!, truth[k]!);
      expect(Math.hypot(est.x - tru.x, est.y - tru.y), `scan ${k}`).toBeLessThan(0.1);
      expect(Math.abs(Math.atan2(Math.sin(est.theta - tru.theta), Math.cos(est.theta - tru.theta))), `scan ${k}`).toBeLessThan(0.05);
    }
  });
});

describe('GridSlam with a 180° laser, put down in a room it drove round the other way', () => {
  it('finds the room by the map it made there, not by the scans it took, and joins the new segment to it', () => {
    const walls = twoRooms();
    const truth: Pose2[] = [];
    const turn = (from: Pose2, to: number, steps: number) => {
      for (let k = 1; k <= steps; k++) truth.push({ ...from, theta: from.theta + ((to - from.theta) * k) / steps });
    };
    // From B west into A, once round a circle there counter-clockwise, and back east to B.
    for (let k = 0; k <= 89; k++) truth.push({ x: 12 - 0.1 * k, y: 2, theta: Math.PI });
    turn(truth[truth.length - 1]!, Math.PI / 2, 8);
    for (let k = 1; k <= 80; k++) {
      const a = (2 * Math.PI * k) / 80;
      truth.push({ x: 2.2 + 0.9 * Math.cos(a), y: 2 + 0.9 * Math.sin(a), theta: a + Math.PI / 2 });
    }
    turn(truth[truth.length - 1]!, 0, 8);
    for (let k = 1; k <= 89; k++) truth.push({ x: 3.1 + 0.1 * k, y: 2, theta: 0 });
    const carriedAt = truth.length;
    // Carried back into A, then driven twice round the circle clockwise: facing the other way.
    for (let k = 0; k <= 160; k++) {
      const a = Math.PI / 2 - (2 * Math.PI * k) / 80;
      truth.push({ x: 2.2 + 0.9 * Math.cos(a), y: 2 + 0.9 * Math.sin(a), theta: a - Math.PI / 2 });
    }
    const slam = new GridSlam();
    const infos = drive(slam, walls, truth, carriedAt, new Rng(5), Math.PI);
    expect(infos.some((i) => /started map segment 1/.test(i.warning ?? ''))).toBe(true);
    expectEndAsTruth(slam, truth);
  });
});
