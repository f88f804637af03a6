/**
 * clearanceField / inflate: the clearance of every planning cell and the traversal cost derived
 * from it. Clearance is checked against a brute-force reference (the nearest occupied cell's
 * centre, or the nearest measured point where a cell holds points, exact below 0.25 m); the cost
 * rules at their exact bounds with clearances given directly (values exact in float32).
 */
import { describe, expect, it } from 'vitest';
import { clearanceField, inflate, type InflationOptions } from '../../src/planner/inflation.js';
import { addObstaclePoint, FREE, OCCUPIED, UNKNOWN, type PlanningGrid } from '../../src/planner/planning-grid.js';
import { Rng } from '../../src/core/rng.js';

function grid(width: number, height: number, resolution: number, fill = FREE, originX = 0, originY = 0): PlanningGrid {
  return { resolution, originX, originY, width, height, state: new Uint8Array(width * height).fill(fill), points: new Map() };
}

const centre = (g: PlanningGrid, i: number): [number, number] => [g.originX + ((i % g.width) + 0.5) * g.resolution, g.originY + (Math.floor(i / g.width) + 0.5) * g.resolution];

/** Brute force: distances of cell i's centre to every occupied cell's centre, to those without points, and to every measured point. */
function reference(g: PlanningGrid, i: number, occupied = occupiedCells(g)): { centres: number; exact: number } {
  const [x, y] = centre(g, i);
  let centres = Infinity;
  let exact = Infinity;
  for (const j of occupied) {
    const [cx, cy] = centre(g, j);
    const d = Math.hypot(cx - x, cy - y);
    centres = Math.min(centres, d);
    const pts = g.points.get(j);
    if (!pts) exact = Math.min(exact, d);
    else for (let k = 0; k < pts.length; k += 2) exact = Math.min(exact, Math.hypot(pts[k]! - x, pts[k + 1]! - y));
  }
  return { centres, exact };
}

function occupiedCells(g: PlanningGrid): number[] {
  const out: number[] = [];
  for (let j = 0; j < g.state.length; j++) if (g.state[j] === OCCUPIED) out.push(j);
  return out;
}

function expectLikeReference(g: PlanningGrid): void {
  const c = clearanceField(g);
  const occupied = occupiedCells(g);
  let exactCells = 0;
  const wrong: string[] = [];
  for (let i = 0; i < g.state.length; i++) {
    if (g.state[i] === OCCUPIED) {
      if (c[i] !== 0) wrong.push(`occupied cell ${i}: ${c[i]}`);
      continue;
    }
    const r = reference(g, i, occupied);
    // Below 0.25 m: exact to the measured points; above, the distance to the nearest occupied centre.
    if (r.exact < 0.25 - 1e-6) {
      exactCells++;
      if (Math.abs(c[i]! - r.exact) > 1e-6) wrong.push(`cell ${i}: ${c[i]} for ${r.exact} (exact)`);
    } else if (r.exact > 0.25 + 1e-6 && Math.abs(c[i]! - r.centres) > 1e-5) wrong.push(`cell ${i}: ${c[i]} for ${r.centres} (centres)`);
  }
  expect(wrong).toEqual([]);
  expect(exactCells).toBeGreaterThan(20);
}

describe('clearanceField', () => {
  it('with no measured points: the distance to the nearest occupied cell centre, 0 in occupied cells', () => {
    const g = grid(12, 9, 0.1);
    for (const i of [14, 15, 60, 107]) g.state[i] = OCCUPIED;
    g.state[40] = UNKNOWN;
    const c = clearanceField(g);
    for (let i = 0; i < g.state.length; i++) expect(c[i]!, `cell ${i}`).toBeCloseTo(g.state[i] === OCCUPIED ? 0 : reference(g, i).centres, 6);
  });

  it('random grids with measured points: exact to the points below 0.25 m, to the centres above', () => {
    const rng = new Rng(5);
    for (let trial = 0; trial < 3; trial++) {
      // 0.05 m cells over 1.6 × 1.2 m, the origin off the lattice of the metre.
      const g = grid(32, 24, 0.05, trial % 2 === 0 ? FREE : UNKNOWN, -0.37, 0.21);
      for (let n = 0; n < 25; n++) {
        const cx = Math.floor(rng.uniform(0, 32));
        const cy = Math.floor(rng.uniform(0, 24));
        if (rng.uniform(0, 1) < 0.5) g.state[cy * 32 + cx] = OCCUPIED;
        else for (let m = 0; m < 3; m++) addObstaclePoint(g, g.originX + (cx + rng.uniform(0, 1)) * 0.05, g.originY + (cy + rng.uniform(0, 1)) * 0.05);
      }
      expectLikeReference(g);
    }
  });

  it('measured points in the corners and along the edges of the grid', () => {
    const g = grid(20, 14, 0.05);
    addObstaclePoint(g, 0.001, 0.002);
    addObstaclePoint(g, 0.999, 0.699);
    addObstaclePoint(g, 0.998, 0.001);
    addObstaclePoint(g, 0.5, 0.698);
    g.state[7 * 20 + 3] = OCCUPIED;
    expectLikeReference(g);
  });

  it('keeps a gap between two measured wall ends its width: the cell between is half the gap from each', () => {
    // Wall ends at x = 0.41 and 0.84 (a 0.43 m gap) on the row y = 0.525; the cell centred at 0.625, 0.525 between.
    const g = grid(28, 20, 0.05);
    addObstaclePoint(g, 0.41, 0.525);
    addObstaclePoint(g, 0.84, 0.525);
    const c = clearanceField(g);
    const mid = 10 * 28 + 12;
    expect(centre(g, mid)[0]).toBeCloseTo(0.625, 12);
    // 0.625 − 0.41 = 0.215 m, not the 0.2 m to the wall end's cell centre (0.425).
    expect(c[mid]!).toBeCloseTo(0.215, 6);
    // The points' cells are the obstacles: 0 there.
    expect(c[10 * 28 + 8]).toBe(0);
    // A second return in the right end's cell, on the same row, nearer the gap: it counts too.
    addObstaclePoint(g, 0.81, 0.525);
    expect(clearanceField(g)[mid]!).toBeCloseTo(0.185, 6);
  });

  it('a plain grid wider than the points window: the distances to centres, throughout', () => {
    const g = grid(60, 8, 0.05);
    g.state[3 * 60 + 50] = OCCUPIED;
    const c = clearanceField(g);
    for (let i = 0; i < g.state.length; i++) expect(c[i]!, `cell ${i}`).toBeCloseTo(reference(g, i).centres, 5);
  });

  it('points near the right edge of a wide grid: obstacles at the left end of the rows do not leak across the edge', () => {
    const g = grid(60, 20, 0.05);
    for (let cy = 0; cy < 20; cy++) g.state[cy * 60] = OCCUPIED;
    for (let cy = 6; cy < 14; cy++) g.state[cy * 60 + 1] = OCCUPIED;
    addObstaclePoint(g, 55.3 * 0.05, 10.6 * 0.05);
    addObstaclePoint(g, 52.1 * 0.05, 3.2 * 0.05);
    expectLikeReference(g);
  });

  it('points away from the grid\'s lower-left corner: the window around them is placed right, with the plain obstacles near them', () => {
    // Up and to the right (the window starts at x, y > 0), a plain obstacle among the points.
    const g = grid(60, 40, 0.05);
    for (let cy = 0; cy < 40; cy++) g.state[cy * 60] = OCCUPIED;
    g.state[30 * 60 + 50] = OCCUPIED;
    g.state[26 * 60 + 54] = OCCUPIED;
    addObstaclePoint(g, 55.3 * 0.05, 30.6 * 0.05);
    addObstaclePoint(g, 52.1 * 0.05, 23.2 * 0.05);
    expectLikeReference(g);
    // Near the left edge, high up (the window ends well short of the right edge).
    const h = grid(60, 40, 0.05);
    h.state[28 * 60 + 5] = OCCUPIED;
    addObstaclePoint(h, 2.4 * 0.05, 27.7 * 0.05);
    addObstaclePoint(h, 1.2 * 0.05, 22.1 * 0.05);
    expectLikeReference(h);
  });

  it("a clearance exactly 0.25 m to a measured point is not 'below 0.25': the centres' value stands there", () => {
    // 0.125 m cells. The cell centred at (0.5625, 0.5625); a point exactly 0.25 m to its left, on a
    // cell centre; another in the diagonal neighbour's far corner, 0.251 m away, its cell centre only 0.177 m.
    const g = grid(10, 10, 0.125);
    addObstaclePoint(g, 0.3125, 0.5625);
    addObstaclePoint(g, 0.74, 0.74);
    const c = clearanceField(g);
    expect(c[4 * 10 + 4]!).toBeCloseTo(0.125 * Math.SQRT2, 5);
    // The cell above, centred at (0.5625, 0.6875): the corner point 0.185 m away (its cell's centre 0.125 m): exact there.
    expect(c[5 * 10 + 4]!).toBeCloseTo(Math.hypot(0.74 - 0.5625, 0.74 - 0.6875), 6);
  });

  it('a measured point in an occupied cell next to a plain occupied cell: the plain cell still counts by its centre', () => {
    const g = grid(10, 10, 0.1);
    addObstaclePoint(g, 0.39, 0.41);
    g.state[4 * 10 + 6] = OCCUPIED;
    const c = clearanceField(g);
    // Cell (5, 4), centre (0.55, 0.45): 0.1 from the plain cell's centre (0.65, 0.45), 0.1643 from the point.
    expect(c[4 * 10 + 5]!).toBeCloseTo(0.1, 6);
    // Cell (4, 4), centre (0.45, 0.45): the point 0.072 away, nearer than its cell's centre (0.1).
    expect(c[4 * 10 + 4]!).toBeCloseTo(Math.hypot(0.06, 0.04), 6);
  });
});

describe('inflate', () => {
  // Clearances exact in float32 and the options' bounds exactly on them.
  const o: InflationOptions = { blockedRadius: 0.125, costRadius: 0.375, proximityWeight: 4, unknownPenalty: 0.5 };
  const row = (states: number[]): PlanningGrid => {
    const g = grid(states.length, 1, 0.05);
    g.state.set(states);
    return g;
  };

  it('blocks below blockedRadius, not at it; the proximity cost falls quadratically to nothing at costRadius', () => {
    const c = Float32Array.of(0.0625, 0.125, 0.25, 0.3125, 0.375, 0.5);
    const cm = inflate(row([FREE, FREE, FREE, FREE, FREE, FREE]), o, c);
    // At 0.125 the whole weight: 1 + 4; at 0.25, half the band left: 1 + 4 · 0.5²; at 0.3125: 1 + 4 · 0.25².
    expect(Array.from(cm.cost)).toEqual([Infinity, 5, 2, 1.25, 1, 1]);
    expect(Array.from(cm.relaxed)).toEqual([0, 0, 0, 0, 0, 0]);
    expect(cm.clearance).toBe(c);
    expect(cm.options).toBe(o);
  });

  it('occupied cells are blocked whatever their clearance; unknown ones cost the unknown penalty more', () => {
    const cm = inflate(row([OCCUPIED, UNKNOWN, UNKNOWN, UNKNOWN]), o, Float32Array.of(1, 1, 0.25, 0.0625));
    expect(Array.from(cm.cost)).toEqual([Infinity, 1.5, 2.5, Infinity]);
  });

  it('with a relaxation: passable from its radius up (inclusive) at its penalty plus the proximity cost, unless settled', () => {
    const settled = new Set([3]);
    const ro: InflationOptions = { ...o, relaxed: { radius: 0.0625, penalty: 3, settled: (i) => settled.has(i) } };
    const c = Float32Array.of(0.03125, 0.0625, 0.09375, 0.09375, 0.125, 0.0625);
    const cm = inflate(row([FREE, FREE, FREE, FREE, FREE, UNKNOWN]), ro, c);
    // Below the blocked radius the proximity term is at its full weight (t capped at 1): 1 + 3 + 4.
    expect(Array.from(cm.cost)).toEqual([Infinity, 8, 8, Infinity, 5, 8.5]);
    expect(Array.from(cm.relaxed)).toEqual([0, 1, 1, 0, 0, 1]);
  });

  it('a cost radius not beyond the blocked radius: no division by zero or a negative band, the full weight in a relaxed cell', () => {
    const ro: InflationOptions = { blockedRadius: 0.125, costRadius: 0.1, proximityWeight: 4, unknownPenalty: 0, relaxed: { radius: 0.0625, penalty: 3, settled: () => false } };
    const cm = inflate(row([FREE, FREE, FREE]), ro, Float32Array.of(0.0625, 0.09375, 0.25));
    // Both relaxed cells lie below the cost radius: + 4 (t = 1), however near its edge.
    expect(Array.from(cm.cost)).toEqual([8, 8, 1]);
    // The cost radius equal to the blocked radius: a relaxed cell gets the full weight, the first unblocked cell none.
    const eq: InflationOptions = { ...ro, costRadius: 0.125 };
    expect(Array.from(inflate(row([FREE, FREE]), eq, Float32Array.of(0.09375, 0.125)).cost)).toEqual([8, 1]);
  });

  it('by default from the grid\'s own clearance field', () => {
    const g = grid(9, 1, 0.125);
    g.state[0] = OCCUPIED;
    const cm = inflate(g, o);
    // Cells 1 … 4 lie 0.125, 0.25, 0.375, 0.5 m from the obstacle's centre.
    expect(Array.from(cm.cost.slice(0, 5))).toEqual([Infinity, 5, 2, 1, 1]);
    expect(cm.grid).toBe(g);
    expect(cm.clearance[2]).toBeCloseTo(0.25, 6);
  });
});
