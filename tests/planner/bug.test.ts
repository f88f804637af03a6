import { describe, expect, it } from 'vitest';
import { BugPlanner, DEFAULT_BUG, shortestBearing } from '../../src/planner/bug.js';
import type { SlamMap } from '../../src/core/contracts.js';
import type { Scan } from '../../src/core/types.js';
import { runMission } from '../../src/pilot/mission.js';
import { getPreset } from '../../src/scene/presets.js';
import type { Scene } from '../../src/scene/types.js';
import type { Point2 } from '../../src/core/pose.js';

/** A 360-beam scan of a wall x = d in front of the robot (robot frame), nothing else. */
function wallAhead(d: number, tiltDeg = 0): Scan {
  const ranges = new Float32Array(360).fill(NaN);
  const n = { x: Math.cos((tiltDeg * Math.PI) / 180), y: Math.sin((tiltDeg * Math.PI) / 180) };
  for (let i = 0; i < 360; i++) {
    const a = (i * Math.PI) / 180;
    const c = Math.cos(a) * n.x + Math.sin(a) * n.y;
    if (c > 1e-3) ranges[i] = Math.min(6, d / c);
  }
  return { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges };
}

const noMap: SlamMap = { lines: () => [], grid: () => ({ resolution: 0.05, originX: 0, originY: 0, width: 0, height: 0, data: new Int8Array(0) }), version: 0 };

describe('BugPlanner state machine (thesis ch. 7)', () => {
  it('drives at the goal while the way is clear', () => {
    const p = new BugPlanner();
    const out = p.step({ pose: { x: 0, y: 0, theta: 0 }, map: noMap, scan: wallAhead(5), goal: { x: 3, y: 0 }, time: 0 });
    expect(out.kind).toBe('drive');
    if (out.kind === 'drive') {
      expect(out.cmd.left).toBeGreaterThan(0);
      expect(out.cmd.left).toBeCloseTo(out.cmd.right, 6);
    }
  });
  it('an obstacle ahead closer than the minimum makes it turn until the wall is at ±90°', () => {
    const p = new BugPlanner();
    // Wall 0.4 m ahead, tilted 30°: its nearest point is at bearing 30°, so the turn is 30° − 90° = −60° (right)
    // or 30° + 90° = 120°: the smaller one, −60°, leaves the wall on the left.
    const scan = wallAhead(0.4, 30);
    expect(shortestBearing(scan)).toBeCloseTo((30 * Math.PI) / 180, 1);
    p.step({ pose: { x: 0, y: 0, theta: 0 }, map: noMap, scan, goal: { x: 5, y: 0 }, time: 0 });
    expect(p.log).toContain('turn');
    const out = p.step({ pose: { x: 0, y: 0, theta: 0 }, map: noMap, scan, goal: { x: 5, y: 0 }, time: 0.2 });
    expect(out.kind === 'drive' && out.cmd.right < 0 && out.cmd.left > 0).toBe(true); // clockwise on the spot
    // Once turned by −60° (the scan turns with the robot), it follows: the wall is now at +90°.
    const turned = wallAhead(0.4, 90);
    p.step({ pose: { x: 0, y: 0, theta: (-60 * Math.PI) / 180 }, map: noMap, scan: turned, goal: { x: 5, y: 0 }, time: 0.4 });
    expect(p.log[p.log.length - 1]).toBe('follow');
  });
  it('is reached within its tolerance', () => {
    const p = new BugPlanner();
    const out = p.step({ pose: { x: 1, y: 1, theta: 0 }, map: noMap, scan: wallAhead(5), goal: { x: 1 + DEFAULT_BUG.goalTolerance / 2, y: 1 }, time: 0 });
    expect(out.kind).toBe('done');
  });
});

/** seed-floor with the start in room `from` and the goal in room `to`. */
function thesisScene(from: string, to: string): Scene {
  const base = getPreset('seed-floor')!;
  const a = base.rooms!.find((r) => r.name === from)!;
  const b = base.rooms!.find((r) => r.name === to)!;
  return { ...base, start: { x: a.x, y: a.y, theta: 0 }, goal: { x: b.x, y: b.y } };
}

/** Length of trajectory [m] inside room 2 (x 3.5–6.5, y 1.5–6) within `d` of its west wall x = 3.5. */
function hugWest(traj: Point2[], d: number): number {
  let L = 0;
  for (let k = 1; k < traj.length; k++) {
    const p = traj[k]!;
    if (p.x > 3.5 && p.x < 3.5 + d && p.y > 1.9 && p.y < 6) L += Math.hypot(p.x - traj[k - 1]!.x, p.y - traj[k - 1]!.y);
  }
  return L;
}

describe("the thesis's failures of the bug planner, reproduced (seed-floor, fig. 37–38)", () => {
  it('room 3 → room 1: it enters room 2, which lies on the straight line, and hugs the wall nearest the goal', async () => {
    const scene = thesisScene('3', '1');
    const bug = await runMission(scene, { planner: 'bug', slam: 'oracle', seed: 1, maxSeconds: 400 });
    const grid = await runMission(scene, { planner: 'grid', slam: 'oracle', seed: 1, maxSeconds: 400 });
    // Into room 2 and all the way across it to its west wall (x = 3.5), the one nearest the goal.
    expect(Math.min(...bug.trueTrajectory.filter((p) => p.y > 2).map((p) => p.x))).toBeLessThan(3.5 + 0.45);
    expect(hugWest(bug.trueTrajectory, 0.45)).toBeGreaterThan(1.0);
    // The grid planner crosses room 2 diagonally to its door and never goes near that wall.
    expect(grid.outcome).toBe('reached');
    expect(hugWest(grid.trueTrajectory, 0.6)).toBe(0);
    expect(bug.pathLengthM).toBeGreaterThan(1.4 * grid.pathLengthM);
    expect(bug.collisions + grid.collisions).toBe(0);
  });
  it('room 2 → room 1: before leaving its room it follows the wall nearest the goal, up and down', async () => {
    const scene = thesisScene('2', '1');
    const bug = await runMission(scene, { planner: 'bug', slam: 'oracle', seed: 1, maxSeconds: 600 });
    const grid = await runMission(scene, { planner: 'grid', slam: 'oracle', seed: 1, maxSeconds: 600 });
    expect(hugWest(bug.trueTrajectory, 0.45)).toBeGreaterThan(4);
    expect(grid.outcome).toBe('reached');
    expect(grid.pathLengthM).toBeLessThan(1.2 * grid.shortestPathM!);
    expect(bug.pathLengthM).toBeGreaterThan(2 * grid.pathLengthM);
  });
});
