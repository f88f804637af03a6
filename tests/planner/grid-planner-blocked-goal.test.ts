import { describe, expect, it } from 'vitest';
import type { SlamMap } from '../../src/core/contracts.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import { DEFAULT_GRID_PLANNER, GridPlanner } from '../../src/planner/grid.js';
import type { PlannerOutput } from '../../src/core/contracts.js';
import { boxGrid } from './grids.js';

const emptyScan: Scan = { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) };
const mapOf = (g: OccupancyGrid, version: number): SlamMap => ({ lines: () => [], grid: () => g, version });

/**
 * Steps a planner at 5 Hz, the map's version bumped every scan; returns the first non-drive
 * output and its time. The robot holds still, or with `follow` it jumps to the end of each
 * path it is given (a follower that arrives at once).
 */
function runUntilVerdict(
  p: GridPlanner,
  g: OccupancyGrid,
  start: { x: number; y: number },
  goal: { x: number; y: number },
  seconds: number,
  follow = false,
): { t: number; out: PlannerOutput; notes: string[] } {
  let pose = { ...start, theta: 0 };
  const notes: string[] = [];
  let out: PlannerOutput = { kind: 'done' };
  let t = 0;
  for (let k = 0; t < seconds; k++) {
    t = k * 0.2;
    out = p.step({ pose, map: mapOf(g, 1 + k), scan: emptyScan, goal, time: t });
    if (out.kind !== 'drive') break;
    notes.push(out.note ?? '');
    if (follow && out.path) pose = { ...out.path[out.path.length - 1]!, theta: 0 };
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
  it('with the goal deep inside an obstacle, goes as near as the map lets it, then waits there the same 8 s', () => {
    // A 0.8 m block: no cell within the plan's goal slack is open, so the planner approaches
    // to within goalApproachRadius and, once there, looks around until the wait ends.
    const big = boxGrid(4, 4, 0.05, [[2.1, 1.6, 2.9, 2.4]]);
    for (const start of [{ x: 1.3, y: 2 }, { x: 1, y: 0.6 }]) {
      const r = runUntilVerdict(new GridPlanner(), big, start, goal, 20, true);
      expect(r.notes[0]).toMatch(/approaching: the goal \(2\.50, 2\.00\) lies on an obstacle/);
      // Arrived at the end of the approach after the first step: from then on it looks around.
      expect(r.notes.slice(1).every((n) => n === 'no path yet (the goal (2.50, 2.00) lies on an obstacle); looking around')).toBe(true);
      expect(r.out.kind).toBe('unreachable');
      if (r.out.kind === 'unreachable') expect(r.out.why).toMatch(/^the goal \(2\.50, 2\.00\) lies on an obstacle for \d\.\d s of map updates$/);
      expect(r.t).toBeGreaterThanOrEqual(0.2 + 8);
      expect(r.t).toBeLessThan(9.5);
    }
  });
});
