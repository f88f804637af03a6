import { describe, expect, it } from 'vitest';
import type { SlamMap } from '../../src/core/contracts.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import { DEFAULT_GRID_PLANNER, GridPlanner } from '../../src/planner/grid.js';
import type { PlannerOutput } from '../../src/core/contracts.js';
import { boxGrid } from './grids.js';

const emptyScan: Scan = { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) };
const mapOf = (g: OccupancyGrid, version: number): SlamMap => ({ lines: () => [], grid: () => g, version });

/** Steps a planner at 5 Hz with the robot held still, the map's version bumped every scan; returns the first non-drive output and its time. */
function runUntilVerdict(p: GridPlanner, g: OccupancyGrid, start: { x: number; y: number }, goal: { x: number; y: number }, seconds: number): { t: number; out: PlannerOutput; notes: string[] } {
  const pose = { ...start, theta: 0 };
  const notes: string[] = [];
  let out: PlannerOutput = { kind: 'done' };
  let t = 0;
  for (let k = 0; t < seconds; k++) {
    t = k * 0.2;
    out = p.step({ pose, map: mapOf(g, 1 + k), scan: emptyScan, goal, time: t });
    if (out.kind !== 'drive') break;
    notes.push(out.note ?? '');
  }
  return { t, out, notes };
}

describe('GridPlanner at a goal the map shows blocked', () => {
  // A 4 × 4 m room with a 0.2 m column on the goal.
  const g = boxGrid(4, 4, 0.05, [[2.4, 1.9, 2.6, 2.1]]);
  const goal = { x: 2.5, y: 2 };

  it('next to the goal, approaches and waits goalBlockedConfirm (8 s) for the map to clear before reporting unreachable', () => {
    expect(DEFAULT_GRID_PLANNER.goalBlockedConfirm).toBe(8);
    const r = runUntilVerdict(new GridPlanner(), g, { x: 2, y: 2 }, goal, 20);
    // Driving toward the nearest open cell all through the wait, saying why.
    expect(r.notes.length).toBeGreaterThan(30);
    expect(r.notes.every((n) => /approaching: the goal \(2\.50, 2\.00\) is closer than 0\.20 m to an obstacle/.test(n))).toBe(true);
    expect(r.out.kind).toBe('unreachable');
    expect(r.t).toBeGreaterThanOrEqual(8);
    expect(r.t).toBeLessThan(9);
    if (r.out.kind === 'unreachable') expect(r.out.why).toMatch(/closer than 0\.20 m to an obstacle on the map for 8\.\d s of map updates/);
  });
  it('the wait follows the option, and from afar it does not start', () => {
    const short = runUntilVerdict(new GridPlanner({ goalBlockedConfirm: 2 }), g, { x: 2, y: 2 }, goal, 20);
    expect(short.out.kind).toBe('unreachable');
    expect(short.t).toBeGreaterThanOrEqual(2);
    expect(short.t).toBeLessThan(3);
    // 1.6 m away (beyond goalApproachRadius + slack) and not moving: still approaching after 14 s.
    const far = runUntilVerdict(new GridPlanner(), g, { x: 1, y: 1 }, goal, 14);
    expect(far.out.kind).toBe('drive');
  });
});
