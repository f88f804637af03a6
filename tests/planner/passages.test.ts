import { describe, expect, it } from 'vitest';
import type { CostMap } from '../../src/planner/inflation.js';
import { approachCells, firstPinch, SettledPassages } from '../../src/planner/passages.js';
import type { PlanningGrid } from '../../src/planner/planning-grid.js';

const RES = 0.05;

/** A w × h cost map at `origin` whose relaxed cells are those `relaxed(cx, cy)` says. */
function costMap(w: number, h: number, origin: { x: number; y: number }, relaxed: (cx: number, cy: number) => boolean = () => false): CostMap {
  const grid = { resolution: RES, originX: origin.x, originY: origin.y, width: w, height: h, state: new Uint8Array(w * h) } as unknown as PlanningGrid;
  const r = new Uint8Array(w * h);
  for (let cy = 0; cy < h; cy++) for (let cx = 0; cx < w; cx++) r[cy * w + cx] = relaxed(cx, cy) ? 1 : 0;
  return { grid, relaxed: r, cost: new Float32Array(w * h).fill(1), clearance: new Float32Array(w * h).fill(1), options: {} } as unknown as CostMap;
}

describe('SettledPassages', () => {
  // A relaxed column (a narrow doorway) at cx = 10, rows 5–14, on a map whose origin is a whole number of cells.
  const cm = costMap(30, 20, { x: -0.5, y: 1.0 }, (cx, cy) => cx === 10 && cy >= 5 && cy <= 14);
  const at = (cx: number, cy: number) => ({ x: -0.5 + (cx + 0.5) * RES, y: 1.0 + (cy + 0.5) * RES });

  it('settles the relaxed cells within the radius of where the robot looked, and no others', () => {
    const s = new SettledPassages();
    expect(s.size).toBe(0);
    expect(s.settle(cm, at(10, 9), 0.11)).toBe(5);
    expect(s.size).toBe(1);
    expect(s.places).toEqual([at(10, 9)]);
    for (let cy = 0; cy < 20; cy++) {
      for (let cx = 0; cx < 30; cx++) expect(s.has(cm, cy * 30 + cx), `${cx},${cy}`).toBe(cx === 10 && cy >= 7 && cy <= 11);
    }
  });

  it('a settled cell is the same place on another grid laid out differently', () => {
    const s = new SettledPassages();
    expect(s.predicate(cm.grid)(0)).toBe(false);
    s.settle(cm, at(10, 9), 0.11);
    // Another grid, shifted by 3 × 2 cells: the cell (10, 9) of the first is (13, 11) there.
    const other = costMap(40, 30, { x: -0.65, y: 0.9 });
    const p = s.predicate(other.grid);
    expect(p(11 * 40 + 13)).toBe(true);
    expect(p(11 * 40 + 12)).toBe(false);
    expect(p(12 * 40 + 13)).toBe(true);
    expect(p(14 * 40 + 13)).toBe(false);
    expect(s.has(other, 11 * 40 + 13)).toBe(true);
  });

  it('a cell exactly at the radius is within it', () => {
    // Binary-exact: 1/16 m cells, the look at a cell centre, the radius two cells.
    const grid = { resolution: 0.0625, originX: 0, originY: 0, width: 9, height: 3, state: new Uint8Array(27) } as unknown as PlanningGrid;
    const exact = { grid, relaxed: new Uint8Array(27).fill(1), cost: new Float32Array(27), clearance: new Float32Array(27), options: {} } as unknown as CostMap;
    const s = new SettledPassages();
    expect(s.settle(exact, { x: 4.5 * 0.0625, y: 1.5 * 0.0625 }, 0.125)).toBe(5 + 3 + 3);
    expect(s.has(exact, 9 + 2)).toBe(true);
    expect(s.has(exact, 9 + 6)).toBe(true);
    expect(s.has(exact, 9 + 1)).toBe(false);
  });

  it('settles at the map edges without reading beyond them', () => {
    const edge = costMap(12, 8, { x: 0, y: 0 }, (cx, cy) => cx === 0 || cy === 7 || cx === 11);
    const s = new SettledPassages();
    // At the lower-left corner: the relaxed cells of column 0 within 0.12 m.
    expect(s.settle(edge, { x: 0.025, y: 0.025 }, 0.12)).toBe(3);
    // At the upper-right corner: column 11 and row 7 meet.
    const n = s.settle(edge, { x: 0.575, y: 0.375 }, 0.06);
    expect(n).toBe(3);
    expect(s.has(edge, 7 * 12 + 11)).toBe(true);
    expect(s.has(edge, 6 * 12 + 11)).toBe(true);
    expect(s.has(edge, 7 * 12 + 10)).toBe(true);
    expect(s.has(edge, 5 * 12 + 11)).toBe(false);
  });
});

describe('firstPinch and approachCells', () => {
  const cm = costMap(30, 5, { x: 0, y: 0 }, (cx) => cx === 20 || cx === 25);
  const row = Array.from({ length: 30 }, (_, cx) => 2 * 30 + cx);

  it('the first relaxed cell along the cells, with its centre', () => {
    expect(firstPinch(cm, row)).toEqual({ at: { x: 20.5 * RES, y: 2.5 * RES }, cell: 20 });
    expect(firstPinch(cm, row.slice(21))).toEqual({ at: { x: 25.5 * RES, y: 2.5 * RES }, cell: 4 });
    expect(firstPinch(cm, row.slice(0, 20))).toBeNull();
  });

  it('stops `backoff` metres short of the pinch, counted along the cells, and never before the first', () => {
    // 0.2 m = 4 cells back from cell 20: the cells 0..16.
    expect(approachCells(cm, row, 20, 0.2)).toEqual(row.slice(0, 17));
    // Not a whole number of cells: 0.12 m takes 3 steps (the last one passes it).
    expect(approachCells(cm, row, 20, 0.12)).toEqual(row.slice(0, 18));
    expect(approachCells(cm, row, 20, 0)).toEqual(row.slice(0, 21));
    expect(approachCells(cm, row, 3, 5)).toEqual(row.slice(0, 1));
    // Diagonal steps count √2 cells.
    const diag = Array.from({ length: 5 }, (_, k) => k * 30 + k);
    expect(approachCells(cm, diag, 4, 0.1)).toEqual(diag.slice(0, 3));
  });
});
