import { describe, expect, it } from 'vitest';
import { pathSamples } from './path-samples.js';
import { aStar } from '../../src/planner/a-star.js';
import { inflate } from '../../src/planner/inflation.js';
import { planPath } from '../../src/planner/plan-path.js';
import { toPlanningGrid, cellIndex, FREE, UNKNOWN, OCCUPIED } from '../../src/planner/planning-grid.js';
import { pathLength } from '../../src/planner/shortcut.js';
import { boxGrid, gridFromAscii } from './grids.js';

const infl = { blockedRadius: 0.2, costRadius: 0.45, proximityWeight: 2, unknownPenalty: 0.3 };
const gridOpts = { resolution: 0.1, occupiedThreshold: 65, freeThreshold: 20, padding: 0 };
const query = { inflation: infl, grid: gridOpts, preferredClearance: 0.35, goalSlack: 0.15 };

describe('aStar', () => {
  it('finds the optimal octile path on an open grid and detours around a wall', () => {
    const w = 10;
    const cost = new Float32Array(w * w).fill(1);
    const r = aStar(cost, w, w, 0, w * w - 1, 1);
    expect(r.path!.length).toBe(10);
    expect(r.cost).toBeCloseTo(9 * Math.SQRT2, 6);
    // A wall across x = 5 except at the top row.
    for (let y = 0; y < w - 1; y++) cost[y * w + 5] = Infinity;
    const r2 = aStar(cost, w, w, 0, 9, 1);
    expect(r2.path).not.toBeNull();
    expect(r2.path!.every((c) => Number.isFinite(cost[c]!))).toBe(true);
    expect(r2.path!.some((c) => c === (w - 1) * w + 5)).toBe(true);
  });
  it('reports no path when the goal is walled off, having searched every reachable cell', () => {
    const w = 8;
    const cost = new Float32Array(w * w).fill(1);
    for (let y = 0; y < w; y++) cost[y * w + 4] = Infinity;
    const r = aStar(cost, w, w, 0, 7, 1);
    expect(r.path).toBeNull();
    expect(r.expanded).toBe(4 * w);
  });
  it('does not cut diagonally between two blocked cells', () => {
    const cost = new Float32Array(4).fill(1);
    cost[1] = Infinity;
    cost[2] = Infinity;
    expect(aStar(cost, 2, 2, 0, 3, 1).path).toBeNull();
  });
});

describe('planning grid and inflation', () => {
  it('max-pools occupancy when resampling, so thin walls survive', () => {
    const g = gridFromAscii(['....', '.#..', '....', '....'], 0.05);
    const pg = toPlanningGrid(g, [], { ...gridOpts, resolution: 0.1 });
    expect(pg.width).toBe(2);
    expect(pg.state[cellIndex(pg, { x: 0.07, y: 0.13 })]).toBe(OCCUPIED);
    expect(pg.state[cellIndex(pg, { x: 0.15, y: 0.05 })]).toBe(FREE);
  });
  it('pads with unknown space around the goal when it lies outside the map', () => {
    const g = boxGrid(1, 1, 0.1);
    const pg = toPlanningGrid(g, [{ x: 3, y: 0.5 }], { ...gridOpts, padding: 0.5 });
    expect(pg.state[cellIndex(pg, { x: 3, y: 0.5 })]).toBe(UNKNOWN);
    expect(pg.originX).toBeCloseTo(-0.5, 9);
  });
  it('blocks cells closer than robot radius + margin to a wall and charges the band beyond', () => {
    const g = boxGrid(3, 3, 0.1);
    const cm = inflate(toPlanningGrid(g, [], gridOpts), infl);
    const at = (x: number, y: number): number => cm.cost[cellIndex(cm.grid, { x, y })]!;
    // Clearance is measured to the occupied cell's centre (x = 0.05): the wall stands for a point there.
    expect(at(0.15, 1.5)).toBe(Infinity); // 0.1 m from the wall
    expect(at(0.25, 1.5)).toBeGreaterThan(1); // 0.2 m: just clear, in the cost band
    expect(at(0.35, 1.5)).toBeGreaterThan(1);
    expect(at(1.5, 1.5)).toBe(1);
  });
});

describe('planPath on hand-made grids', () => {
  it('goes through the door of a two-room grid, never within 0.2 m of a wall', () => {
    // Two 3×3 m rooms side by side, wall at x = 3 with a 0.8 m door at y ∈ [2, 2.8].
    const g = boxGrid(6, 3, 0.05, [
      [3, 0, 3.05, 2],
      [3, 2.8, 3.05, 3],
    ]);
    const r = planPath(g, { x: 1, y: 0.6 }, { x: 5, y: 0.6 }, query);
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    const door = r.path.find((p, k) => k > 0 && r.path[k - 1]!.x < 3 && p.x >= 3);
    expect(door).toBeDefined();
    // Sample the polyline: everywhere clear of walls by the blocked radius.
    for (const { x, y } of pathSamples(r.path)) {
      expect(Math.min(x - 0.05, 5.95 - x, y - 0.05, 2.95 - y)).toBeGreaterThan(0.19);
      if (Math.abs(x - 3.025) < 0.2) expect(y > 2.0 && y < 2.8).toBe(true);
    }
    // The straight-line detour through the door: about 2.1 + 2.1 m; the shortcut path is near it.
    const ideal = Math.hypot(2, 1.8) * 2;
    expect(r.lengthM).toBeLessThan(ideal * 1.1);
    expect(pathLength(r.path)).toBeCloseTo(r.lengthM, 9);
  });
  it('plans through unknown space, preferring known free space by the unknown premium', () => {
    // Free cells: two columns at the ends joined over the top; the straight line between the
    // ends crosses unknown cells (1.9 m), the free detour over the top is about 2.5 m.
    const rows = [
      '......................',
      '......................',
      '..??????????????????..',
      '..??????????????????..',
      '..??????????????????..',
      '..??????????????????..',
      '..??????????????????..',
    ];
    const g = gridFromAscii(rows, 0.1);
    const tight = { ...infl, blockedRadius: 0.02, costRadius: 0.02, proximityWeight: 0 };
    const from = { x: 0.15, y: 0.25 };
    const to = { x: 2.05, y: 0.25 };
    const cheap = planPath(g, from, to, { ...query, grid: { ...gridOpts, padding: 0 }, inflation: { ...tight, unknownPenalty: 0.1 } });
    const dear = planPath(g, from, to, { ...query, grid: { ...gridOpts, padding: 0 }, inflation: { ...tight, unknownPenalty: 1.0 } });
    expect(cheap.ok && dear.ok).toBe(true);
    if (!cheap.ok || !dear.ok) return;
    expect(Math.max(...cheap.path.map((p) => p.y))).toBeLessThan(0.3);
    expect(Math.max(...dear.path.map((p) => p.y))).toBeGreaterThan(0.5);
    expect(dear.lengthM).toBeGreaterThan(cheap.lengthM + 0.4);
  });
  it('says why when the goal is enclosed, and when it lies on an obstacle', () => {
    const g = boxGrid(4, 4, 0.05, [
      [2, 2, 3, 2.05],
      [2, 3, 3, 3.05],
      [2, 2, 2.05, 3.05],
      [3, 2, 3.05, 3.05],
    ]);
    const r = planPath(g, { x: 0.8, y: 0.8 }, { x: 2.5, y: 2.5 }, query);
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.reason).toMatch(/no path through free or unknown space/);
    const r2 = planPath(g, { x: 0.8, y: 0.8 }, { x: 2.02, y: 2.5 }, { ...query, grid: { ...gridOpts, resolution: 0.05 } });
    expect(r2.ok).toBe(false);
    if (!r2.ok) expect(r2.reason).toMatch(/goal .* (lies on an obstacle|is closer than)/);
  });
});
