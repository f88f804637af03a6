import { describe, expect, it } from 'vitest';
import { ClearanceProfile, narrowSpeed } from '../../src/planner/clearance-profile.js';
import type { CostMap } from '../../src/planner/inflation.js';
import type { PlanningGrid } from '../../src/planner/planning-grid.js';

const RES = 0.05;
const W = 60, H = 40;
const ORIGIN = { x: -0.7, y: 1.2 };

/** A cost map whose clearance at cell (cx, cy) is `f(cx, cy)`. */
function costMap(f: (cx: number, cy: number) => number): CostMap {
  const grid = { resolution: RES, originX: ORIGIN.x, originY: ORIGIN.y, width: W, height: H, state: new Uint8Array(W * H) } as unknown as PlanningGrid;
  const clearance = new Float32Array(W * H);
  for (let cy = 0; cy < H; cy++) for (let cx = 0; cx < W; cx++) clearance[cy * W + cx] = f(cx, cy);
  return { grid, clearance, cost: new Float32Array(W * H).fill(1), relaxed: new Uint8Array(W * H), options: {} } as unknown as CostMap;
}
const cellX = (x: number) => Math.floor((x - ORIGIN.x) / RES);
const pt = (cx: number, cy: number) => ({ x: ORIGIN.x + cx * RES, y: ORIGIN.y + cy * RES });

describe('ClearanceProfile', () => {
  // Clearance grows with the column (and a little with the row): the minimum over a stretch
  // along +x is at its first sample, along −x at its last.
  const rising = costMap((cx, cy) => 0.01 * cx + 0.0001 * cy);
  const y = 20.5;

  it('measures the path length over all its segments', () => {
    const path = [pt(3, 3), pt(33, 3), pt(33, 23), pt(13, 38)];
    const p = new ClearanceProfile(rising, path);
    expect(p.length).toBeCloseTo((30 + 20 + 25) * RES, 9);
    expect(new ClearanceProfile(rising, [pt(5, 5)]).length).toBe(0);
  });

  it('gives the smallest clearance between two arc lengths, sampled every half cell (both ends included)', () => {
    const x0 = pt(2.25, y).x;
    const p = new ClearanceProfile(rising, [pt(2.25, y), pt(52.25, y)]);
    const step = RES / 2;
    for (let j = 0; j < 80; j += 7) {
      const from = (j + 0.5) * step;
      // Along +x the first sample at or after `from` is the smallest.
      const first = x0 + (j + 1) * step;
      expect(p.min(from, from + 0.3), `from ${from}`).toBeCloseTo(0.01 * cellX(first) + 0.0001 * Math.floor(y), 6);
    }
    // At exactly a sample's arc length: that sample counts, at either end.
    expect(p.min(0, 0)).toBeCloseTo(0.01 * cellX(x0) + 0.002, 6);
    expect(p.min(0.5, 0.5)).toBeCloseTo(0.01 * cellX(x0 + 0.5) + 0.002, 6);
    // An empty stretch (between two samples) has no clearance limit.
    expect(p.min(0.51, 0.52)).toBe(Infinity);
  });

  it('on the way back the smallest is the last sample before `to`', () => {
    const x0 = pt(52.25, y).x;
    const p = new ClearanceProfile(rising, [pt(52.25, y), pt(2.25, y)]);
    const step = RES / 2;
    for (let j = 3; j < 80; j += 9) {
      const to = (j + 0.5) * step;
      const last = x0 - j * step;
      expect(p.min(0, to), `to ${to}`).toBeCloseTo(0.01 * cellX(last) + 0.002, 6);
    }
  });

  it('counts each vertex once and reads the right row: a dip at a corner, in a row of its own', () => {
    const cm = costMap((cx, cy) => (cx === 30 && cy === 10 ? 0.05 : cy === 10 ? 0.7 : 0.9));
    // East along row 10 to the dip's cell, then north: the dip lies at arc length 25 cells (±half a cell).
    const p = new ClearanceProfile(cm, [pt(5.5, 10.5), pt(30.5, 10.5), pt(30.5, 35.5)]);
    expect(p.min(25 * RES - 0.03, 25 * RES + 0.03)).toBeCloseTo(0.05, 6);
    expect(p.min(0, 25 * RES - 0.06)).toBeCloseTo(0.7, 6);
    expect(p.min(25 * RES + 0.06, p.length)).toBeCloseTo(0.9, 6);
  });

  it('off the map there is no limit', () => {
    const cm = costMap(() => 0.4);
    const p = new ClearanceProfile(cm, [pt(50.5, 5.5), pt(70.5, 5.5), pt(70.5, -5.5), pt(50.5, -5.5)]);
    expect(p.min(0, 0.4)).toBeCloseTo(0.4, 6);
    expect(p.min(0.55, 1.4)).toBe(Infinity);
    expect(p.min(0, p.length)).toBeCloseTo(0.4, 6);
    const below = new ClearanceProfile(cm, [pt(10.5, 5.5), pt(10.5, -5.5)]);
    expect(below.min(0.3, 0.5)).toBe(Infinity);
    const left = new ClearanceProfile(cm, [pt(5.5, 5.5), pt(-5.5, 5.5)]);
    expect(left.min(0.3, 0.5)).toBe(Infinity);
    const above = new ClearanceProfile(cm, [pt(10.5, 35.5), pt(10.5, 45.5)]);
    expect(above.min(0.3, 0.5)).toBe(Infinity);
  });

  it('the first and last rows and columns are on the map, the ones just beyond are not', () => {
    const cm = costMap((cx, cy) => 0.3 + 0.001 * cx + 0.0001 * cy);
    const along = (a: [number, number], b: [number, number]) => new ClearanceProfile(cm, [pt(...a), pt(...b)]);
    expect(along([0.5, 5.25], [0.5, 30.25]).min(0, 1)).toBeCloseTo(0.3 + 0.0005, 6);
    expect(along([5.25, 0.5], [30.25, 0.5]).min(0, 1)).toBeCloseTo(0.3 + 0.005, 6);
    expect(along([W - 0.5, 5.25], [W - 0.5, 30.25]).min(0, 1)).toBeCloseTo(0.3 + 0.001 * (W - 1) + 0.0005, 6);
    expect(along([5.25, H - 0.5], [30.25, H - 0.5]).min(0, 1)).toBeCloseTo(0.3 + 0.005 + 0.0001 * (H - 1), 6);
    expect(along([W + 0.5, 5.25], [W + 0.5, 30.25]).min(0, 1)).toBe(Infinity);
    expect(along([5.25, H + 0.5], [30.25, H + 0.5]).min(0, 1)).toBe(Infinity);
  });

  it('samples the last point of the path', () => {
    const cm = costMap((cx) => (cx === 40 ? 0.02 : 0.8));
    const p = new ClearanceProfile(cm, [pt(10.5, 10.5), pt(25.5, 10.5), pt(40.3, 10.5)]);
    expect(p.min(p.length, p.length)).toBeCloseTo(0.02, 6);
    expect(p.min(0, p.length - 0.03)).toBeCloseTo(0.8, 6);
  });
});

describe('narrowSpeed', () => {
  const o = { needed: 0.25, vTop: 0.5, vLow: 0.1, slackHigh: 0.2, slackLow: 0.05 };
  it('is full speed with room, the low speed when tight, and linear in the room left between', () => {
    expect(narrowSpeed(0.25 + 0.2, o)).toBe(0.5);
    expect(narrowSpeed(1, o)).toBe(0.5);
    expect(narrowSpeed(0.25 + 0.05, o)).toBe(0.1);
    expect(narrowSpeed(0.2, o)).toBe(0.1);
    expect(narrowSpeed(0.25 + 0.125, o)).toBeCloseTo(0.1 + 0.4 * (0.075 / 0.15), 12);
    expect(narrowSpeed(0.25 + 0.08, o)).toBeCloseTo(0.1 + 0.4 * (0.03 / 0.15), 12);
    expect(narrowSpeed(Infinity, o)).toBe(0.5);
  });
});
