/**
 * rasterizeWalls: the "true map" the metrics plan on and tests use as a perfect SLAM map. Each
 * grid is checked cell by cell against an independent reference: a cell is a wall exactly when
 * the segment passes through its square (up to the sampling's quarter cell at the square's
 * edges, where the test accepts either).
 */
import { describe, expect, it } from 'vitest';
import { rasterizeWalls } from '../../src/planner/rasterize.js';
import type { OccupancyGrid } from '../../src/core/types.js';

type Wall = readonly [number, number, number, number];

/** Whether the segment comes within `margin` of the cell's square (Chebyshev: inside the square grown by margin). */
function touches(g: OccupancyGrid, ix: number, iy: number, w: readonly number[], margin: number): boolean {
  const x0 = g.originX + ix * g.resolution - margin, x1 = x0 + g.resolution + 2 * margin;
  const y0 = g.originY + iy * g.resolution - margin, y1 = y0 + g.resolution + 2 * margin;
  // Clip the segment to the square (Liang–Barsky).
  let t0 = 0, t1 = 1;
  const dx = w[2]! - w[0]!, dy = w[3]! - w[1]!;
  for (const [p, q] of [[-dx, w[0]! - x0], [dx, x1 - w[0]!], [-dy, w[1]! - y0], [dy, y1 - w[1]!]] as const) {
    if (p === 0) {
      if (q < 0) return false;
      continue;
    }
    const r = q / p;
    if (p < 0) t0 = Math.max(t0, r);
    else t1 = Math.min(t1, r);
    if (t0 > t1) return false;
  }
  return true;
}

function expectRaster(g: OccupancyGrid, walls: readonly (readonly number[])[]): void {
  const slack = g.resolution * 0.26;
  let occupied = 0;
  for (let iy = 0; iy < g.height; iy++)
    for (let ix = 0; ix < g.width; ix++) {
      const v = g.data[iy * g.width + ix]!;
      expect([0, 100], `cell ${ix},${iy}`).toContain(v);
      const near = walls.some((w) => touches(g, ix, iy, w, slack));
      // Cells the wall crosses well inside are walls; cells it does not come near are free.
      const deep = walls.some((w) => touches(g, ix, iy, w, -slack));
      if (deep) expect(v, `cell ${ix},${iy} is crossed by a wall`).toBe(100);
      if (!near) expect(v, `cell ${ix},${iy} is far from every wall`).toBe(0);
      if (v === 100) occupied++;
    }
  expect(occupied).toBeGreaterThan(0);
}

describe('rasterizeWalls', () => {
  it('marks the cells a wall passes through and no others, on straight, diagonal and steep walls', () => {
    const walls: Wall[] = [
      [0, 0, 3, 0],
      [0, 0, 0, 2],
      [0.3, 0.2, 2.7, 1.9],
      [2.9, 0.1, 3.1, 1.95],
      [-0.4, 1.5, -0.4, 1.5001],
      // Through the origin, ends opposite: the sampling must follow the wall's length, not where its ends lie.
      [-1.5, 0.02, 1.5, -0.02],
      [-0.02, -1.5, 0.02, 1.5],
    ];
    for (const res of [0.05, 0.1, 0.25]) expectRaster(rasterizeWalls(walls, res), walls);
  });

  it('bounds the walls with the padding, its origin on a whole number of cells', () => {
    const g = rasterizeWalls([[1.02, -2.03, 4.01, 0.52]], 0.1, undefined, 0.5);
    expect(g.resolution).toBe(0.1);
    expect(g.originX).toBeCloseTo(0.5, 9);
    expect(g.originY).toBeCloseTo(-2.6, 9);
    expect(Math.round(g.originX / 0.1) * 0.1).toBeCloseTo(g.originX, 9);
    // x from 0.5 to ≥ 4.51, y from −2.6 to ≥ 1.02.
    expect(g.width).toBe(41);
    expect(g.height).toBe(37);
    expect(g.data.length).toBe(g.width * g.height);
    const none = rasterizeWalls([[0, 0, 1, 0]], 0.1, undefined, 0);
    expect(none.originY).toBeCloseTo(0, 9);
    // With no padding the farthest point's cell is still in: x = 1 m is cell 10; a horizontal wall is one row.
    expect(none.width).toBe(11);
    expect(none.height).toBe(1);
    expect(none.data[10]).toBe(100);
  });

  it('draws the walls in the frame given (map from world): rotated and moved', () => {
    const walls: Wall[] = [[0, 0, 2, 0], [2, 0, 2, 1], [0.5, 1, 1.5, 1.6]];
    const frame = { x: 1, y: -0.5, theta: Math.PI / 2 };
    const g = rasterizeWalls(walls, 0.05, frame);
    // The walls in the map frame: (x, y) → (1 − y, −0.5 + x).
    const moved = walls.map(([x1, y1, x2, y2]) => [1 - y1, -0.5 + x1, 1 - y2, -0.5 + x2]);
    expectRaster(g, moved);
  });

  it('with no walls: a free 2 m square plus the padding', () => {
    const g = rasterizeWalls([], 0.5, undefined, 0.5);
    expect(g.originX).toBe(-1.5);
    expect(g.originY).toBe(-1.5);
    // −1.5 … 1.5 m, the cell of 1.5 m included.
    expect(g.width).toBe(7);
    expect(g.height).toBe(7);
    expect([...g.data].every((v) => v === 0)).toBe(true);
  });
});
