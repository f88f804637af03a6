import { describe, expect, it } from 'vitest';
import type { SlamMap } from '../../src/core/contracts.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { Point2, Pose2 } from '../../src/core/pose.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import { GridPlanner } from '../../src/planner/grid.js';
import { purePursuit } from '../../src/planner/pure-pursuit.js';
import { limitAcceleration, twistToWheels } from '../../src/core/drive.js';
import { boxGrid } from './grids.js';
import { DEFAULT_PLANNING_GRID, toPlanningGrid } from '../../src/planner/planning-grid.js';

const emptyScan: Scan = { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) };
const mapOf = (g: OccupancyGrid, version = 1): SlamMap => ({ lines: () => [], grid: () => g, version });

describe('GridPlanner on hand-made maps', () => {
  it('reports an enclosed goal unreachable after the confirmation time, turning on the spot meanwhile', () => {
    // A 4 × 4 m room; the goal inside a closed 1 m box.
    const g = boxGrid(4, 4, 0.05, [
      [2.5, 2.5, 3.5, 2.55],
      [2.5, 3.45, 3.5, 3.5],
      [2.5, 2.5, 2.55, 3.5],
      [3.45, 2.5, 3.5, 3.5],
    ]);
    const p = new GridPlanner();
    const pose: Pose2 = { x: 1, y: 1, theta: 0 };
    let out = p.step({ pose, map: mapOf(g), scan: emptyScan, goal: { x: 3, y: 3 }, time: 0 });
    expect(out.kind).toBe('drive');
    if (out.kind === 'drive') {
      expect(out.cmd.left).toBeLessThan(0); // on the spot, counter-clockwise
      expect(out.cmd.right).toBeGreaterThan(0);
      expect(out.note).toMatch(/no path yet/);
    }
    let t = 0;
    while (out.kind === 'drive' && t < 10) {
      t += 0.2;
      out = p.step({ pose, map: mapOf(g, 1 + Math.round(t * 5)), scan: emptyScan, goal: { x: 3, y: 3 }, time: t });
    }
    expect(out.kind).toBe('unreachable');
    if (out.kind === 'unreachable') expect(out.why).toMatch(/no path through free or unknown space .* for 3\.\d s of map updates/);
    expect(t).toBeGreaterThanOrEqual(3 - 1e-9);
    expect(t).toBeLessThan(4);
  });
  it('plans through unknown space beyond the map and returns the path it follows', () => {
    const g = boxGrid(3, 3, 0.05, [], 0);
    // Open the east wall: the goal lies outside the known map.
    for (let y = 20; y < 40; y++) g.data[y * g.width + g.width - 1] = 0;
    const p = new GridPlanner();
    const out = p.step({ pose: { x: 1, y: 1.5, theta: 0 }, map: mapOf(g), scan: emptyScan, goal: { x: 5, y: 1.5 }, time: 0 });
    expect(out.kind).toBe('drive');
    if (out.kind !== 'drive') return;
    const end = out.path![out.path!.length - 1]!;
    expect(end).toEqual({ x: 5, y: 1.5 });
    // Through the 1 m opening at y ∈ [1, 2].
    expect(out.path!.some((q, k) => k > 0 && out.path![k - 1]!.x < 3 && q.x >= 2.9)).toBe(true);
  });
  it('says done within its tolerance', () => {
    const p = new GridPlanner();
    expect(p.step({ pose: { x: 1, y: 1, theta: 0 }, map: mapOf(boxGrid(3, 3, 0.05)), scan: emptyScan, goal: { x: 1.05, y: 1 }, time: 0 }).kind).toBe('done');
  });
});

describe('path following within the wheel limits', () => {
  it('pure pursuit drives an L-shaped path to its end without exceeding wheel speed or acceleration', () => {
    const robot = DEFAULT_ROBOT;
    const path = [
      { x: 0, y: 0 },
      { x: 2, y: 0 },
      { x: 2, y: 2 },
    ];
    let pose: Pose2 = { x: 0, y: 0, theta: Math.PI / 2 };
    let prev = { left: 0, right: 0 };
    let seg = 0;
    let maxDev = 0;
    const dt = 0.2;
    for (let k = 0; k < 400; k++) {
      const pp = purePursuit(pose, path, seg, robot);
      seg = pp.segment;
      const cmd = limitAcceleration(twistToWheels(pp.v, pp.w, robot), prev, dt, robot);
      expect(Math.max(Math.abs(cmd.left), Math.abs(cmd.right))).toBeLessThanOrEqual(robot.maxWheelSpeed + 1e-9);
      expect(Math.max(Math.abs(cmd.left - prev.left), Math.abs(cmd.right - prev.right))).toBeLessThanOrEqual(robot.maxWheelAccel * dt + 1e-9);
      prev = cmd;
      // Integrate the twist over dt in 10 substeps.
      const v = (cmd.left + cmd.right) / 2;
      const w = (cmd.right - cmd.left) / robot.wheelBase;
      for (let s = 0; s < 10; s++) {
        const th = pose.theta + (w * dt) / 10;
        pose = { x: pose.x + (v * Math.cos(th) * dt) / 10, y: pose.y + (v * Math.sin(th) * dt) / 10, theta: th };
      }
      maxDev = Math.max(maxDev, pp.crossTrack);
      if (Math.hypot(pose.x - 2, pose.y - 2) < 0.05) break;
    }
    expect(Math.hypot(pose.x - 2, pose.y - 2)).toBeLessThan(0.05);
    // Corner cutting stays well inside the 0.25 m proximity band of the planner.
    expect(maxDev).toBeLessThan(0.2);
  });
});

describe('a goal far beyond the map (a kilometre across an unexplored scene)', () => {
  const far = { x: 990, y: 990 };
  it('plans on a grid within the cell budget, toward the goal, and keeps extending the plan while nothing changes', () => {
    // A 10 m room open to the east and nothing else known.
    const g = boxGrid(10, 10, 0.05, [], 0);
    for (let y = 60; y < 140; y++) g.data[y * g.width + g.width - 1] = 0;
    const pg = toPlanningGrid(g, [{ x: 5, y: 5 }, far], DEFAULT_PLANNING_GRID);
    expect(pg.width * pg.height).toBeLessThanOrEqual(DEFAULT_PLANNING_GRID.maxCells! + pg.width + pg.height + 1);
    const p = new GridPlanner();
    let pose: Pose2 = { x: 5, y: 5, theta: 0 };
    let out = p.step({ pose, map: mapOf(g), scan: emptyScan, goal: far, time: 0 });
    expect(out.kind).toBe('drive');
    if (out.kind !== 'drive') return;
    const first = out.path!;
    const end = first[first.length - 1]!;
    // A waypoint past the room toward the goal, leaving through the opening.
    expect(Math.hypot(far.x - end.x, far.y - end.y)).toBeLessThan(Math.hypot(far.x - 5, far.y - 5) - 5);
    expect(first.some((q, k) => k > 0 && first[k - 1]!.x < 10 && q.x >= 9.9 && q.y > 3 && q.y < 7)).toBe(true);
    // The map never changes (nothing in range): walking the plan must still bring new plans
    // that lead on, not stop at the first waypoint.
    let path: Point2[] = [];
    let next = 1;
    for (let t = 0; t < 200; t += 0.2) {
      out = p.step({ pose, map: mapOf(g), scan: emptyScan, goal: far, time: t });
      if (out.kind !== 'drive' || !out.path) break;
      if (out.path !== path) [path, next] = [out.path, 1];
      // 0.2 s at 1 m/s along the path, vertex by vertex: a stand-in for driving.
      let left = 0.2;
      while (left > 1e-9 && next < path.length) {
        const q = path[next]!;
        const d = Math.hypot(q.x - pose.x, q.y - pose.y);
        const u = Math.min(1, left / Math.max(d, 1e-9));
        pose = { x: pose.x + (q.x - pose.x) * u, y: pose.y + (q.y - pose.y) * u, theta: Math.atan2(q.y - pose.y, q.x - pose.x) };
        left -= d * u;
        if (u === 1) next++;
      }
    }
    expect(out.kind).toBe('drive');
    // 200 s at 1 m/s, nearly all of it toward the goal.
    expect(Math.hypot(far.x - 5, far.y - 5) - Math.hypot(far.x - pose.x, far.y - pose.y)).toBeGreaterThan(150);
  });
});

