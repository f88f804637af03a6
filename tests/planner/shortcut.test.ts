import { describe, expect, it } from 'vitest';
import type { CostMap } from '../../src/planner/inflation.js';
import { cellCentre, type PlanningGrid } from '../../src/planner/planning-grid.js';
import { pathLength, segmentCost, shortcutPath } from '../../src/planner/shortcut.js';

const RES = 0.05;

/** A free cost map (cost 1, clearance 1 m) of w × h cells at a non-zero origin; `set` changes cells. */
function costMap(w: number, h: number, set: (cx: number, cy: number) => { cost?: number; clearance?: number } | void = () => {}): CostMap {
  const grid = { resolution: RES, originX: -1.3, originY: 2.1, width: w, height: h, state: new Uint8Array(w * h) } as unknown as PlanningGrid;
  const cost = new Float32Array(w * h).fill(1);
  const clearance = new Float32Array(w * h).fill(1);
  for (let cy = 0; cy < h; cy++) {
    for (let cx = 0; cx < w; cx++) {
      const c = set(cx, cy);
      if (c?.cost !== undefined) cost[cy * w + cx] = c.cost;
      if (c?.clearance !== undefined) clearance[cy * w + cx] = c.clearance;
    }
  }
  return { grid, cost, clearance, relaxed: new Uint8Array(w * h), options: {} } as unknown as CostMap;
}

/** The point at cell coordinates (fractions allowed) of the map. */
const at = (cm: CostMap, cx: number, cy: number) => ({ x: cm.grid.originX + cx * RES, y: cm.grid.originY + cy * RES });

describe('segmentCost', () => {
  it('on uniform cost is the length, in every direction', () => {
    const cm = costMap(40, 40);
    for (const [a, b] of [[[5.5, 5.5], [30.2, 5.5]], [[30.2, 20.1], [5.5, 7.7]], [[10, 35], [12, 3]], [[3.3, 3.3], [36.6, 36.6]]] as const) {
      const p = at(cm, a[0], a[1]), q = at(cm, b[0], b[1]);
      expect(segmentCost(cm, p, q, 0)).toBeCloseTo(Math.hypot(q.x - p.x, q.y - p.y), 9);
    }
  });

  it('integrates the cost along the line: a dear band adds its extra cost times the width crossed', () => {
    // Columns 15–24 (0.5 m) cost 3: a horizontal crossing adds 2 × 0.5 m, a 45° one 2 × 0.5·√2 m.
    const cm = costMap(40, 40, (cx) => (cx >= 15 && cx < 25 ? { cost: 3 } : undefined));
    const p = at(cm, 5, 10.5), q = at(cm, 35, 10.5);
    expect(segmentCost(cm, p, q, 0)).toBeCloseTo(1.5 + 2 * 0.5, 1);
    const d = segmentCost(cm, at(cm, 5, 5), at(cm, 35, 35), 0);
    expect(d).toBeCloseTo(30 * RES * Math.SQRT2 + 2 * 0.5 * Math.SQRT2, 1);
  });

  it('is blocked by a one-cell wall wherever the line starts, and by an end inside a blocked cell', () => {
    const cm = costMap(40, 10, (cx) => (cx === 20 ? { cost: Infinity } : undefined));
    for (let k = 0; k < 10; k++) {
      expect(segmentCost(cm, at(cm, 3 + k * 0.1, 5.5), at(cm, 37 - k * 0.07, 5.5), 0)).toBe(Infinity);
    }
    // Ending 0.3 of a cell into the wall (the last sample is the end itself), and starting in it.
    expect(segmentCost(cm, at(cm, 12, 5.5), at(cm, 20.3, 5.5), 0)).toBe(Infinity);
    expect(segmentCost(cm, at(cm, 20.3, 5.5), at(cm, 30, 5.5), 0)).toBe(Infinity);
    expect(segmentCost(cm, at(cm, 12, 5.5), at(cm, 19.9, 5.5), 0)).toBeCloseTo(7.9 * RES, 9);
  });

  it('is blocked off the grid, and where the clearance is below the minimum (not at it)', () => {
    const cm = costMap(20, 20, (cx, cy) => (cx === 10 && cy === 10 ? { clearance: 0.2 } : undefined));
    expect(segmentCost(cm, at(cm, 5, 5), at(cm, 25, 5), 0)).toBe(Infinity);
    expect(segmentCost(cm, at(cm, 5, 5), at(cm, 5, -1), 0)).toBe(Infinity);
    expect(segmentCost(cm, at(cm, 5, 5), at(cm, -0.5, 5), 0)).toBe(Infinity);
    expect(segmentCost(cm, at(cm, 5, 5), at(cm, 5, 20.5), 0)).toBe(Infinity);
    const through = [at(cm, 2, 10.5), at(cm, 18, 10.5)] as const;
    expect(segmentCost(cm, through[0], through[1], 0.25)).toBe(Infinity);
    expect(segmentCost(cm, through[0], through[1], 0.2)).toBeCloseTo(16 * RES, 6);
  });
});

describe('shortcutPath', () => {
  const cells = (cm: CostMap, xy: [number, number][]) => xy.map(([x, y]) => y * cm.grid.width + x);

  it('pulls a staircase of cells on open floor into one straight segment', () => {
    const cm = costMap(30, 30);
    const stair: [number, number][] = [];
    for (let k = 0; k < 10; k++) stair.push([2 + k, 2 + k], [3 + k, 2 + k]);
    const path = shortcutPath(cm, cells(cm, stair), 0.3);
    expect(path).toEqual([cellCentre(cm.grid, cells(cm, [stair[0]!])[0]!), cellCentre(cm.grid, cells(cm, [stair[stair.length - 1]!])[0]!)]);
    // Three cells in a row: the middle one goes.
    expect(shortcutPath(cm, cells(cm, [[1, 1], [2, 1], [3, 1]]), 0.3)).toHaveLength(2);
    expect(shortcutPath(cm, [], 0.3)).toEqual([]);
  });

  it('keeps the corner of an L whose inside is dearer, and cuts it once a later cell is cheaply in sight', () => {
    // Path: east 10 cells then north 10. A dear patch (cost 20) inside the corner, near the east leg.
    const cm = costMap(30, 30, (cx, cy) => (cx >= 8 && cx <= 11 && cy >= 3 && cy <= 6 ? { cost: 20 } : undefined));
    const L: [number, number][] = [];
    for (let x = 2; x <= 12; x++) L.push([x, 2]);
    for (let y = 3; y <= 12; y++) L.push([12, y]);
    const path = shortcutPath(cm, cells(cm, L), 0.3);
    // Lines from the start to the east leg's lower cells cross the patch; to the top they pass above it.
    expect(path[path.length - 1]).toEqual(cellCentre(cm.grid, cells(cm, [[12, 12]])[0]!));
    expect(path).toHaveLength(2);
    expect(pathLength(path)).toBeCloseTo(10 * Math.SQRT2 * RES, 9);
  });

  it('never cuts through a blocked cell: round a pillar between start and end it keeps a corner', () => {
    const cm = costMap(30, 30, (cx, cy) => (cx >= 6 && cx <= 8 && cy >= 5 && cy <= 9 ? { cost: Infinity, clearance: 0 } : undefined));
    // From (2, 7) down, east under the pillar, and up to (12, 7).
    const U: [number, number][] = [];
    for (let y = 7; y >= 3; y--) U.push([2, y]);
    for (let x = 3; x <= 12; x++) U.push([x, 3]);
    for (let y = 4; y <= 7; y++) U.push([12, y]);
    const path = shortcutPath(cm, cells(cm, U), 0);
    expect(path.length).toBeGreaterThan(2);
    expect(path[0]).toEqual(cellCentre(cm.grid, cells(cm, [[2, 7]])[0]!));
    expect(path[path.length - 1]).toEqual(cellCentre(cm.grid, cells(cm, [[12, 7]])[0]!));
    for (let k = 1; k < path.length; k++) expect(segmentCost(cm, path[k - 1]!, path[k]!, 0)).toBeLessThan(Infinity);
    // Shorter than the cells' way round (2 + 10 + 4 cells), as string pulling should be.
    expect(pathLength(path)).toBeLessThan(18 * RES);
  });
});

describe('shortcutPath from a start inside the inflation', () => {
  it('never cuts through a wall: the blocked start steps out along the grid path, then shortcuts resume', () => {
    // A wall (cost Infinity) along column 20 from row 0 to 30; the start cell (18, 10) is blocked
    // too (inside the wall's inflation), the grid path goes up, round the wall's end at row 31, down.
    const cm = costMap(40, 40, (cx, cy) => (cx === 20 && cy <= 30) || (cx === 18 && cy === 10) ? { cost: Infinity } : undefined);
    const w = cm.grid.width;
    const cells: number[] = [];
    for (let cy = 10; cy <= 32; cy++) cells.push(cy * w + 18);
    for (let cx = 19; cx <= 22; cx++) cells.push(32 * w + cx);
    for (let cy = 31; cy >= 10; cy--) cells.push(cy * w + 22);
    const path = shortcutPath(cm, cells, 0);
    const start = cellCentre(cm.grid, cells[0]!), goal = cellCentre(cm.grid, cells[cells.length - 1]!);
    expect(path[0]).toEqual(start);
    expect(path[path.length - 1]).toEqual(goal);
    // Every leg after the first (which leaves the blocked start cell) is clear of the wall.
    for (let k = 1; k + 1 < path.length; k++) expect(segmentCost(cm, path[k]!, path[k + 1]!, 0)).toBeLessThan(Infinity);
    // Round the wall's end, not through it: longer than the straight line, shorter than the grid path.
    expect(pathLength(path)).toBeGreaterThan(2 * (31 - 10) * RES);
    expect(pathLength(path)).toBeLessThan((cells.length - 1) * RES + 1e-9);
  });
});
