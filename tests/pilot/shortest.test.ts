import { describe, expect, it } from 'vitest';
import { makeScene } from '../../src/scene/defaults.js';
import { getPreset } from '../../src/scene/presets.js';
import type { Wall } from '../../src/scene/types.js';
import { MAX_SHORTEST_CELLS, shortestPath } from '../../src/pilot/shortest.js';
import { OracleSlam } from '../../src/pilot/oracle-slam.js';
import { DEFAULT_GRID_PLANNER } from '../../src/planner/grid.js';
import { planPath } from '../../src/planner/plan-path.js';
import { rasterizeWalls } from '../../src/planner/rasterize.js';

const box = (h: number): Wall[] => [[-h, -h, h, -h], [h, -h, h, h], [h, h, -h, h], [-h, h, -h, -h]];
const cells = (r: ReturnType<typeof shortestPath>): number => r.costMap.grid.width * r.costMap.grid.height;

/** The reference as it was: the whole scene rasterised at 5 cm. */
function wholeRaster(name: string): number {
  const s = getPreset(name)!;
  const blocked = s.robot.bodyRadius + DEFAULT_GRID_PLANNER.margin;
  const r = planPath(rasterizeWalls(s.walls, 0.05, { x: 0, y: 0, theta: 0 }, 0.5), s.start, s.goal, {
    inflation: { blockedRadius: blocked, costRadius: blocked, proximityWeight: 0, unknownPenalty: 0 },
    grid: { resolution: 0.05, occupiedThreshold: 65, freeThreshold: 20, padding: 0.5 },
    preferredClearance: blocked,
    goalSlack: DEFAULT_GRID_PLANNER.goalTolerance,
  });
  if (!r.ok) throw new Error(r.reason);
  return r.lengthM;
}

describe('the reference shortest path works in proportion to the path, not the scene box', () => {
  it('four walls a kilometre apart with the goal a metre away: a few thousand cells, the straight line', () => {
    const r = shortestPath(makeScene({ walls: box(500), start: { x: 0, y: 0, theta: 0 }, goal: { x: 1, y: 1 } }));
    expect(r.ok && r.lengthM).toBeCloseTo(Math.SQRT2, 3);
    expect(cells(r)).toBeLessThan(20_000);
  });

  it('an enclosed goal in a huge box is known unreachable from a small window', () => {
    const walls = [...box(450), [9, 9, 11, 9], [11, 9, 11, 11], [11, 11, 9, 11], [9, 11, 9, 9]] as Wall[];
    const r = shortestPath(makeScene({ walls, start: { x: 0, y: 0, theta: 0 }, goal: { x: 10, y: 10 } }));
    expect(r.ok).toBe(false);
    expect(cells(r)).toBeLessThan(200_000);
  });

  it('a detour longer than any window allows is reported as not computed, within the cell budget', () => {
    const walls = [...box(490), [5, -490, 5, 488]] as Wall[];
    const r = shortestPath(makeScene({ walls, start: { x: 0, y: 0, theta: 0 }, goal: { x: 10, y: 0 } }));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.reason).toMatch(/^the reference path was not computed: its search window grew to \d+ m × \d+ m, more than 2000000 cells of 0\.2 m$/);
    expect(cells(r)).toBeLessThanOrEqual(MAX_SHORTEST_CELLS);
  });

  it.each(['seed-floor', 'office', 'maze'])('%s: within 2 %% of the whole-scene raster', (name) => {
    const r = shortestPath(getPreset(name)!);
    expect(r.ok).toBe(true);
    if (r.ok) expect(Math.abs(r.lengthM / wholeRaster(name) - 1)).toBeLessThan(0.02);
  });
});

describe('OracleSlam', () => {
  it('holds only the cells its scans reached, within bounds a kilometre wide', () => {
    const slam = new OracleSlam(() => ({ x: 0, y: 0, theta: 0 }), { minX: -500, minY: -500, maxX: 500, maxY: 500, resolution: 0.05 });
    const ranges = Float32Array.from({ length: 360 }, () => 3);
    slam.update({ stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.1, rangeMax: 6, ranges }, { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
    const g = slam.map.grid();
    expect(g.width * g.height).toBeLessThan(200_000);
    // The ring of hits at 3 m is in it, on the bounds' 5 cm lattice.
    const at = (x: number, y: number): number => g.data[Math.floor((y - g.originY) / 0.05) * g.width + Math.floor((x - g.originX) / 0.05)]!;
    expect(at(3.01, 0.01)).toBeGreaterThan(50);
    expect(at(1, 0.01)).toBeLessThan(50);
    expect(((g.originX + 500) / 0.05) % 1).toBeCloseTo(0, 6);
  });
});
