/**
 * The window geometry of the shortest-path reference (src/pilot/shortest-window.ts), checked
 * against references built here independently of the code: the ellipse sampled point by point
 * in polar form from a focus, segments clipped by walking along them, walls rasterised by fine
 * sampling, and free regions flooded with a plain breadth-first search on (x, y) coordinates.
 */
import { describe, expect, it } from 'vitest';
import type { Point2 } from '../../src/core/pose.js';
import type { OccupancyGrid } from '../../src/core/types.js';
import type { Wall } from '../../src/scene/types.js';
import type { CostMap } from '../../src/planner/inflation.js';
import { boxOf, clip, clipSegment, contains, ellipseBox, enclosed, grow, rasterizeBox, type Box } from '../../src/pilot/shortest-window.js';

const box = (minX: number, minY: number, maxX: number, maxY: number): Box => ({ minX, minY, maxX, maxY });
const dist = (p: Point2, q: Point2): number => Math.hypot(p.x - q.x, p.y - q.y);

describe('contains', () => {
  const a = box(0, 0, 10, 5);
  it('holds a box strictly inside and one equal to it (edges count as inside)', () => {
    expect(contains(a, box(1, 1, 9, 4))).toBe(true);
    expect(contains(a, box(0, 0, 10, 5))).toBe(true);
    expect(contains(a, box(0, 1, 9, 4))).toBe(true);
    expect(contains(a, box(1, 0, 9, 4))).toBe(true);
    expect(contains(a, box(1, 1, 10, 4))).toBe(true);
    expect(contains(a, box(1, 1, 9, 5))).toBe(true);
  });
  it('fails when the inner box sticks out on any single side', () => {
    expect(contains(a, box(-0.001, 1, 9, 4))).toBe(false);
    expect(contains(a, box(1, -0.001, 9, 4))).toBe(false);
    expect(contains(a, box(1, 1, 10.001, 4))).toBe(false);
    expect(contains(a, box(1, 1, 9, 5.001))).toBe(false);
  });
  it('is not symmetric: the larger box is not inside the smaller', () => {
    expect(contains(box(1, 1, 9, 4), a)).toBe(false);
  });
});

describe('clip and grow', () => {
  it('clip is the intersection, taking each side from whichever box is tighter there', () => {
    expect(clip(box(0, 0, 10, 10), box(2, -5, 20, 7))).toEqual(box(2, 0, 10, 7));
    expect(clip(box(2, -5, 20, 7), box(0, 0, 10, 10))).toEqual(box(2, 0, 10, 7));
    expect(clip(box(-3, 1, 4, 9), box(-4, 2, 5, 8))).toEqual(box(-3, 2, 4, 8));
  });
  it('clip of a box inside another is the inner box', () => {
    const inner = box(1, 2, 3, 4);
    expect(clip(box(0, 0, 10, 10), inner)).toEqual(inner);
    expect(clip(inner, box(0, 0, 10, 10))).toEqual(inner);
  });
  it('grow moves every side outward by the margin (inward when negative)', () => {
    expect(grow(box(1, 2, 3, 5), 0.5)).toEqual(box(0.5, 1.5, 3.5, 5.5));
    expect(grow(box(1, 2, 3, 5), -0.25)).toEqual(box(1.25, 2.25, 2.75, 4.75));
    expect(grow(box(1, 2, 3, 5), 0)).toEqual(box(1, 2, 3, 5));
  });
});

describe('boxOf', () => {
  it('is the box of the points alone', () => {
    expect(boxOf([{ x: 3, y: -1 }, { x: -2, y: 4 }, { x: 1, y: 7 }], [])).toEqual(box(-2, -1, 3, 7));
    expect(boxOf([{ x: 3, y: -1 }], [])).toEqual(box(3, -1, 3, -1));
  });
  it('is the box of both ends of every wall alone', () => {
    expect(boxOf([], [[5, 6, -1, 2]])).toEqual(box(-1, 2, 5, 6));
    expect(boxOf([], [[-1, 2, 5, 6]])).toEqual(box(-1, 2, 5, 6));
    expect(boxOf([], [[0, 9, 1, 1], [4, 3, -7, 8]])).toEqual(box(-7, 1, 4, 9));
  });
  it('takes each side from whichever point or wall end reaches furthest', () => {
    const walls: Wall[] = [[0, 0, 1, 1], [10, 2, 11, -3]];
    expect(boxOf([{ x: -5, y: 0.5 }, { x: 2, y: 20 }], walls)).toEqual(box(-5, -3, 11, 20));
    // points inside the walls' box change nothing
    expect(boxOf([{ x: 5, y: 0 }], walls)).toEqual(box(0, -3, 11, 2));
  });
  it('of nothing is empty: it contains no box and clips any box to nothing', () => {
    const e = boxOf([], []);
    expect(e.minX).toBeGreaterThan(e.maxX);
    expect(e.minY).toBeGreaterThan(e.maxY);
    expect(contains(e, box(0, 0, 0, 0))).toBe(false);
    expect(contains(e, box(-1e9, -1e9, 1e9, 1e9))).toBe(false);
  });
});

/**
 * The ellipse {p : |pa| + |pb| = sum} sampled in polar form around focus a: along the unit
 * direction v the boundary lies at r = (sum² − d²) / (2 (sum + (a − b)·v)).
 */
function ellipseSamples(a: Point2, b: Point2, sum: number, n = 20000): Point2[] {
  const d = dist(a, b);
  const out: Point2[] = [];
  for (let k = 0; k < n; k++) {
    const th = (2 * Math.PI * k) / n;
    const vx = Math.cos(th);
    const vy = Math.sin(th);
    const r = (sum * sum - d * d) / (2 * (sum + (a.x - b.x) * vx + (a.y - b.y) * vy));
    out.push({ x: a.x + r * vx, y: a.y + r * vy });
  }
  return out;
}

function expectTightBox(got: Box, pts: readonly Point2[], tol = 1e-3): void {
  const ext = boxOf(pts, []);
  // holds every sample …
  expect(got.minX).toBeLessThanOrEqual(ext.minX + 1e-9);
  expect(got.minY).toBeLessThanOrEqual(ext.minY + 1e-9);
  expect(got.maxX).toBeGreaterThanOrEqual(ext.maxX - 1e-9);
  expect(got.maxY).toBeGreaterThanOrEqual(ext.maxY - 1e-9);
  // … and no more than that
  expect(ext.minX - got.minX).toBeLessThan(tol);
  expect(ext.minY - got.minY).toBeLessThan(tol);
  expect(got.maxX - ext.maxX).toBeLessThan(tol);
  expect(got.maxY - ext.maxY).toBeLessThan(tol);
}

describe('ellipseBox', () => {
  const dir = (deg: number, len: number, from: Point2): Point2 => ({ x: from.x + len * Math.cos((deg * Math.PI) / 180), y: from.y + len * Math.sin((deg * Math.PI) / 180) });
  const cases: Array<[string, Point2, Point2, number]> = [
    ['0°, at the origin', { x: 0, y: 0 }, { x: 4, y: 0 }, 5],
    ['30°', { x: 1, y: 2 }, dir(30, 3, { x: 1, y: 2 }), 4.5],
    ['90°', { x: 2, y: -1 }, { x: 2, y: 5 }, 7],
    ['135°, negative coordinates', { x: -3, y: -4 }, dir(135, 5, { x: -3, y: -4 }), 6],
    ['far from the origin, 60°', { x: 120, y: 75 }, dir(60, 8, { x: 120, y: 75 }), 9],
    ['far from the origin, negative, 200°', { x: -80, y: -140 }, dir(200, 6, { x: -80, y: -140 }), 10],
    ['far, 300°, a round ellipse', { x: 37, y: -52 }, dir(300, 1, { x: 37, y: -52 }), 12],
    ['far, 10°, a thin ellipse', { x: -45, y: 66 }, dir(10, 10, { x: -45, y: 66 }), 10.2],
  ];
  for (const [name, a, b, sum] of cases) {
    it(`holds the ellipse exactly: ${name}`, () => {
      const pts = ellipseSamples(a, b, sum);
      // the samples really are on the ellipse
      for (const p of pts.slice(0, 50)) expect(dist(p, a) + dist(p, b)).toBeCloseTo(sum, 9);
      expectTightBox(ellipseBox(a, b, sum), pts);
      // the foci in either order give the same box
      expectTightBox(ellipseBox(b, a, sum), pts);
    });
  }
  it('is the box of the segment ab when sum is |ab| or less (no path is shorter than the segment)', () => {
    const a = { x: -7, y: 3 };
    const b = { x: 5, y: 12 };
    const seg = boxOf([a, b], []);
    for (const sum of [15, 10, 0, -3]) {
      const got = ellipseBox(a, b, sum);
      expect(got.minX).toBeCloseTo(seg.minX, 9);
      expect(got.minY).toBeCloseTo(seg.minY, 9);
      expect(got.maxX).toBeCloseTo(seg.maxX, 9);
      expect(got.maxY).toBeCloseTo(seg.maxY, 9);
    }
  });
  it('a horizontal segment with sum below |ab| has no height', () => {
    const got = ellipseBox({ x: 10, y: 4 }, { x: 16, y: 4 }, 2);
    expect(got.minX).toBeCloseTo(10, 9);
    expect(got.maxX).toBeCloseTo(16, 9);
    expect(got.maxY - got.minY).toBeLessThan(1e-9);
  });
  it('is the box of a circle of radius sum/2 when a === b', () => {
    const c = { x: -30, y: 17 };
    const got = ellipseBox(c, c, 6);
    expect(got.minX).toBeCloseTo(-33, 9);
    expect(got.maxX).toBeCloseTo(-27, 9);
    expect(got.minY).toBeCloseTo(14, 9);
    expect(got.maxY).toBeCloseTo(20, 9);
  });
  it('grows with sum: a longer path may go further', () => {
    const a = { x: 3, y: 1 };
    const b = { x: 8, y: 4 };
    const small = ellipseBox(a, b, 7);
    const big = ellipseBox(a, b, 9);
    expect(contains(big, small)).toBe(true);
    expect(contains(small, big)).toBe(false);
  });
});

/** Brute force: the first and last of n + 1 points along the wall that lie in the box (edges included). */
function clipByWalking(w: Wall, b: Box, n = 20000): [number, number, number, number] | null {
  let first: Point2 | null = null;
  let last: Point2 | null = null;
  for (let k = 0; k <= n; k++) {
    const t = k / n;
    const x = w[0] + (w[2] - w[0]) * t;
    const y = w[1] + (w[3] - w[1]) * t;
    if (x >= b.minX && x <= b.maxX && y >= b.minY && y <= b.maxY) {
      first ??= { x, y };
      last = { x, y };
    }
  }
  return first && last ? [first.x, first.y, last.x, last.y] : null;
}

function expectClipLikeWalking(w: Wall, b: Box): void {
  const want = clipByWalking(w, b);
  const got = clipSegment(w, b);
  if (want === null) {
    expect(got).toBeNull();
    return;
  }
  expect(got).not.toBeNull();
  const step = Math.hypot(w[2] - w[0], w[3] - w[1]) / 20000 + 1e-9;
  const [x1, y1, x2, y2] = got!;
  expect(Math.hypot(x1 - want[0], y1 - want[1])).toBeLessThanOrEqual(step);
  expect(Math.hypot(x2 - want[2], y2 - want[3])).toBeLessThanOrEqual(step);
  // the piece lies in the box
  for (const [x, y] of [[x1, y1], [x2, y2]] as const) {
    expect(x).toBeGreaterThanOrEqual(b.minX - 1e-9);
    expect(x).toBeLessThanOrEqual(b.maxX + 1e-9);
    expect(y).toBeGreaterThanOrEqual(b.minY - 1e-9);
    expect(y).toBeLessThanOrEqual(b.maxY + 1e-9);
  }
}

describe('clipSegment', () => {
  const b = box(2, -1, 6, 3);
  const walls: Array<[string, Wall]> = [
    ['crossing the box left to right', [0, 0.5, 8, 1.5]],
    ['crossing it right to left', [8, 1.5, 0, 0.5]],
    ['crossing bottom to top, steep', [3, -4, 5, 6]],
    ['crossing top to bottom', [5, 6, 3, -4]],
    ['entering through the left side and ending inside', [-1, 2, 4, 0]],
    ['starting inside and leaving through the top', [4, 0, 5.5, 9]],
    ['leaving through the bottom', [4, 0, 3, -9]],
    ['leaving through the right side', [4, 0, 11, 1]],
    ['crossing two adjacent sides (a corner cut)', [1, 2, 3, 4]],
    ['diagonal through both corners', [0, -3, 8, 5]],
    ['missing the box past a corner', [0, 2, 3, 5]],
    ['missing it below', [0, -2, 8, -3]],
    ['wholly left of it', [-5, 0, 1, 2]],
    ['wholly right of it', [7, 0, 9, 2]],
    ['wholly above it', [3, 4, 5, 7]],
    ['wholly below it', [3, -2, 5, -7]],
    ['the line crosses the box but the segment stops short', [-3, 0, 1, 0.5]],
    ['the line crosses the box, the segment starts beyond it', [9, 1, 12, 1.5]],
    ['vertical, inside', [4, -3, 4, 5]],
    ['vertical, left of the box', [1, -3, 1, 5]],
    ['vertical, right of the box', [7, -3, 7, 5]],
    ['horizontal, inside', [-3, 1, 10, 1]],
    ['horizontal, below', [-3, -2, 10, -2]],
    ['horizontal, above', [-3, 4, 10, 4]],
  ];
  for (const [name, w] of walls) it(`matches walking along the wall: ${name}`, () => expectClipLikeWalking(w, b));

  it('returns a wall wholly inside as it is, in its own direction', () => {
    expect(clipSegment([3, 0, 5, 2], b)).toEqual([3, 0, 5, 2]);
    expect(clipSegment([5, 2, 3, 0], b)).toEqual([5, 2, 3, 0]);
    expect(clipSegment([4, 1, 4, 1], b)).toEqual([4, 1, 4, 1]);
  });
  it('keeps the wall direction: the reversed wall gives the reversed piece', () => {
    const fwd = clipSegment([0, 0.5, 8, 1.5], b)!;
    const back = clipSegment([8, 1.5, 0, 0.5], b)!;
    expect(back[0]).toBeCloseTo(fwd[2], 12);
    expect(back[1]).toBeCloseTo(fwd[3], 12);
    expect(back[2]).toBeCloseTo(fwd[0], 12);
    expect(back[3]).toBeCloseTo(fwd[1], 12);
    expect(fwd[0]).toBeCloseTo(2, 12);
    expect(fwd[1]).toBeCloseTo(0.75, 12);
    expect(fwd[2]).toBeCloseTo(6, 12);
    expect(fwd[3]).toBeCloseTo(1.25, 12);
  });
  const expectPiece = (got: readonly number[] | null, want: readonly number[]): void => {
    expect(got).not.toBeNull();
    for (let k = 0; k < 4; k++) expect(got![k]).toBeCloseTo(want[k]!, 12);
  };
  it('axis-parallel walls exactly on an edge are inside, a hair outside are not', () => {
    // on each of the four edges
    expectPiece(clipSegment([2, -5, 2, 5], b), [2, -1, 2, 3]);
    expectPiece(clipSegment([6, 5, 6, -5], b), [6, 3, 6, -1]);
    expectPiece(clipSegment([0, -1, 9, -1], b), [2, -1, 6, -1]);
    expectPiece(clipSegment([9, 3, 0, 3], b), [6, 3, 2, 3]);
    // just outside each of them
    expect(clipSegment([2 - 1e-9, -5, 2 - 1e-9, 5], b)).toBeNull();
    expect(clipSegment([6 + 1e-9, 5, 6 + 1e-9, -5], b)).toBeNull();
    expect(clipSegment([0, -1 - 1e-9, 9, -1 - 1e-9], b)).toBeNull();
    expect(clipSegment([9, 3 + 1e-9, 0, 3 + 1e-9], b)).toBeNull();
  });
  it('axis-parallel walls inside the box but not reaching it along their length', () => {
    expect(clipSegment([4, 4, 4, 9], b)).toBeNull();
    expect(clipSegment([4, -9, 4, -2], b)).toBeNull();
    expect(clipSegment([-9, 1, 1, 1], b)).toBeNull();
    expect(clipSegment([7, 1, 9, 1], b)).toBeNull();
    expectPiece(clipSegment([4, 2, 4, 9], b), [4, 2, 4, 3]);
    expectPiece(clipSegment([4, 2, 4, -9], b), [4, 2, 4, -1]);
  });
  it('a wall touching a corner is clipped to that single point', () => {
    expect(clipSegment([1, 0, 3, -2], b)).toEqual([2, -1, 2, -1]);
    expect(clipSegment([5, 4, 7, 2], b)).toEqual([6, 3, 6, 3]);
    expect(clipSegment([3, -2, 1, 0], b)).toEqual([2, -1, 2, -1]);
    // and one ending on an edge gives the end point
    expect(clipSegment([0, 0, 2, 1], b)).toEqual([2, 1, 2, 1]);
  });
  it('a point wall is kept when inside or on the edge and dropped when outside', () => {
    expect(clipSegment([2, 3, 2, 3], b)).toEqual([2, 3, 2, 3]);
    expect(clipSegment([1, 1, 1, 1], b)).toBeNull();
    expect(clipSegment([7, 1, 7, 1], b)).toBeNull();
    expect(clipSegment([4, -2, 4, -2], b)).toBeNull();
    expect(clipSegment([4, 4, 4, 4], b)).toBeNull();
  });
  it('random walls against random boxes match walking along them', () => {
    let seed = 12345;
    const rnd = (): number => {
      seed = (seed * 1103515245 + 12345) % 2147483648;
      return seed / 2147483648;
    };
    for (let i = 0; i < 60; i++) {
      const x0 = rnd() * 20 - 10;
      const y0 = rnd() * 20 - 10;
      const bb = box(x0, y0, x0 + 1 + rnd() * 6, y0 + 1 + rnd() * 6);
      const w: Wall = [rnd() * 30 - 15, rnd() * 30 - 15, rnd() * 30 - 15, rnd() * 30 - 15];
      expectClipLikeWalking(w, bb);
    }
  });
});

// ---- rasterizeBox ----------------------------------------------------------------------

const cellAt = (g: OccupancyGrid, cx: number, cy: number): number => g.data[cy * g.width + cx]!;
const occupiedCells = (g: OccupancyGrid): Array<[number, number]> => {
  const out: Array<[number, number]> = [];
  for (let cy = 0; cy < g.height; cy++) for (let cx = 0; cx < g.width; cx++) if (cellAt(g, cx, cy) !== 0) out.push([cx, cy]);
  return out;
};

function segDist(p: Point2, s: readonly [number, number, number, number]): number {
  const dx = s[2] - s[0];
  const dy = s[3] - s[1];
  const l2 = dx * dx + dy * dy;
  const t = l2 === 0 ? 0 : Math.max(0, Math.min(1, ((p.x - s[0]) * dx + (p.y - s[1]) * dy) / l2));
  return Math.hypot(p.x - s[0] - t * dx, p.y - s[1] - t * dy);
}

/**
 * Checks g against the walls' pieces inside the box (found by walking along them): every value
 * is 0 or 100; every occupied cell's centre lies within half a cell diagonal of a piece; and
 * every cell in which a piece runs for more than a quarter cell is occupied.
 */
function expectRaster(g: OccupancyGrid, walls: readonly Wall[], b: Box, res: number): void {
  expect(g.resolution).toBe(res);
  // the origin is a multiple of the cell (to rounding), at or below the box's corner, less than a cell below it
  for (const [o, min] of [[g.originX, b.minX], [g.originY, b.minY]] as const) {
    expect(Math.abs(o / res - Math.round(o / res))).toBeLessThan(1e-6);
    expect(o).toBeLessThanOrEqual(min);
    expect(min - o).toBeLessThan(res);
  }
  // the cells cover the box, with no column or row wholly beyond it
  expect(g.originX + g.width * res).toBeGreaterThanOrEqual(b.maxX - 1e-9);
  expect(g.originY + g.height * res).toBeGreaterThanOrEqual(b.maxY - 1e-9);
  if (g.width > 1) expect(g.originX + (g.width - 1) * res).toBeLessThan(b.maxX + 1e-9);
  if (g.height > 1) expect(g.originY + (g.height - 1) * res).toBeLessThan(b.maxY + 1e-9);
  expect(g.data.length).toBe(g.width * g.height);
  for (const v of g.data) expect(v === 0 || v === 100).toBe(true);
  const pieces = walls.map((w) => clipByWalking(w, b, 4000)).filter((p): p is [number, number, number, number] => p !== null);
  const half = (Math.SQRT2 / 2) * res;
  for (const [cx, cy] of occupiedCells(g)) {
    const c = { x: g.originX + (cx + 0.5) * res, y: g.originY + (cy + 0.5) * res };
    const near = Math.min(...pieces.map((p) => segDist(c, p)));
    expect(near, `cell ${cx},${cy}`).toBeLessThanOrEqual(half + 1e-3 * res);
  }
  // how far each piece runs in each cell, by fine steps
  const run = new Map<number, number>();
  for (const p of pieces) {
    const len = Math.hypot(p[2] - p[0], p[3] - p[1]);
    const n = Math.max(1, Math.ceil(len / (res / 200)));
    for (let k = 0; k < n; k++) {
      const t = (k + 0.5) / n;
      const cx = Math.floor((p[0] + (p[2] - p[0]) * t - g.originX) / res);
      const cy = Math.floor((p[1] + (p[3] - p[1]) * t - g.originY) / res);
      if (cx < 0 || cy < 0 || cx >= g.width || cy >= g.height) continue;
      run.set(cy * g.width + cx, (run.get(cy * g.width + cx) ?? 0) + len / n);
    }
  }
  for (const [i, l] of run) if (l > 0.26 * res) expect(g.data[i], `cell ${i % g.width},${Math.floor(i / g.width)} (run ${l})`).toBe(100);
}

describe('rasterizeBox', () => {
  it('covers the box: origin at or below its min corner, far corner at or above its max', () => {
    for (const [b, res] of [
      [box(-1.3, 2.7, 1.1, 4.05), 0.25],
      [box(3.05, -7.4, 9.99, -2.01), 0.5],
      [box(10, 20, 13, 21), 1],
      [box(-4.2, -0.3, -1.7, 0.3), 0.1],
    ] as const) {
      const g = rasterizeBox([], b, res);
      expect(g.originX).toBeLessThanOrEqual(b.minX + 1e-12);
      expect(g.originY).toBeLessThanOrEqual(b.minY + 1e-12);
      expect(g.originX).toBeGreaterThan(b.minX - res);
      expect(g.originY).toBeGreaterThan(b.minY - res);
      expect(Math.abs(g.originX / res - Math.round(g.originX / res))).toBeLessThan(1e-9);
      expect(Math.abs(g.originY / res - Math.round(g.originY / res))).toBeLessThan(1e-9);
      expectRaster(g, [], b, res);
      expect(occupiedCells(g)).toEqual([]);
    }
  });
  it('has exact sizes: a 2.6 m × 1.55 m box at 0.25 m from (-1.5, 2.5)', () => {
    const g = rasterizeBox([], box(-1.3, 2.7, 1.1, 4.05), 0.25);
    expect(g.width).toBe(11); // -1.5 … 1.25
    expect(g.height).toBe(7); // 2.5 … 4.25
    const h = rasterizeBox([], box(10, 20, 13, 21), 1);
    expect([h.originX, h.originY, h.width, h.height]).toEqual([10, 20, 3, 1]);
  });
  it('a box of no width or height still has one cell', () => {
    const g = rasterizeBox([[1, 1, 1, 1]], box(1, 1, 1, 1), 0.5);
    expect([g.width, g.height]).toEqual([1, 1]);
    expect(g.originX).toBe(1);
    expect(g.data[0]).toBe(100);
    const h = rasterizeBox([], box(0.5, 1, 2, 1), 0.5);
    expect([h.originX, h.originY, h.width, h.height]).toEqual([0.5, 1, 3, 1]);
    const v = rasterizeBox([], box(1, 0.5, 1, 2), 0.5);
    expect([v.originX, v.originY, v.width, v.height]).toEqual([1, 0.5, 1, 3]);
  });
  it('rasterises walls inside the box, at several resolutions and orientations', () => {
    const walls: Wall[] = [
      [0.13, 0.21, 2.87, 0.21],
      [0.4, 0.4, 2.6, 2.9],
      [2.9, 0.1, 0.3, 1.7],
      [1.55, 0.05, 1.55, 2.95],
      [0.2, 2.7, 2.2, 2.05],
    ];
    for (const res of [0.1, 0.25, 0.3, 0.5])
      for (const b of [box(0, 0, 3, 3), box(0.07, -0.02, 2.93, 3.01), box(-0.6, -0.45, 3.35, 3.2)]) {
        const g = rasterizeBox(walls, b, res);
        expectRaster(g, walls, b, res);
        expect(occupiedCells(g).length).toBeGreaterThan(0);
      }
  });
  it('rasterises walls in negative coordinates, far from the origin', () => {
    const walls: Wall[] = [[-41.3, -17.2, -38.1, -15.9], [-40.05, -18.4, -40.05, -14.2], [-42, -16.33, -37, -16.33]];
    const b = box(-41.7, -18.1, -37.9, -14.6);
    for (const res of [0.2, 0.35]) expectRaster(rasterizeBox(walls, b, res), walls, b, res);
  });
  it('marks exactly the cells an axis-parallel wall through cell centres crosses', () => {
    const res = 0.5;
    const b = box(0, 0, 4, 3); // 8 × 6 cells
    const g = rasterizeBox([[0.25, 1.25, 3.25, 1.25], [2.75, 0.25, 2.75, 2.75]], b, res);
    const want = new Set<string>();
    for (let cx = 0; cx <= 6; cx++) want.add(`${cx},2`);
    for (let cy = 0; cy <= 5; cy++) want.add(`5,${cy}`);
    expect(new Set(occupiedCells(g).map(([x, y]) => `${x},${y}`))).toEqual(want);
  });
  it('a long diagonal wall leaves no gap: every cell along it is marked', () => {
    const res = 0.1;
    const b = box(0, 0, 5, 5);
    const g = rasterizeBox([[0.05, 0.05, 4.95, 4.95]], b, res);
    for (let k = 0; k < 50; k++) expect(cellAt(g, k, k), `cell ${k}`).toBe(100);
    expect(occupiedCells(g).length).toBeLessThan(3 * 50);
    const h = rasterizeBox([[0.05, 2.55, 4.95, 2.55]], b, res);
    for (let k = 0; k < 50; k++) expect(cellAt(h, k, 25), `cell ${k}`).toBe(100);
    expect(occupiedCells(h).length).toBe(50);
  });
  it('marks the cell of the wall end even when the last step into it is short', () => {
    // 0.92 long at 1 m cells: samples every 0.23 m from 0.1, the last one alone in cell 1
    const g = rasterizeBox([[0.1, 0.5, 1.02, 0.5]], box(0, 0, 3, 1), 1);
    expect([cellAt(g, 0, 0), cellAt(g, 1, 0), cellAt(g, 2, 0)]).toEqual([100, 100, 0]);
    const h = rasterizeBox([[1.02, 0.5, 0.1, 0.5]], box(0, 0, 3, 1), 1);
    expect([cellAt(h, 0, 0), cellAt(h, 1, 0), cellAt(h, 2, 0)]).toEqual([100, 100, 0]);
    const v = rasterizeBox([[0.5, 0.1, 0.5, 1.02]], box(0, 0, 1, 3), 1);
    expect([cellAt(v, 0, 0), cellAt(v, 0, 1), cellAt(v, 0, 2)]).toEqual([100, 100, 0]);
  });
  it('walls wholly outside the box give an all-free grid', () => {
    const walls: Wall[] = [[-5, -5, -1, -1], [4, 0, 4, 3], [0, 3.5, 3, 3.5], [1, -2, 2, -0.1], [-3, 1, -0.01, 2]];
    const b = box(0, 0, 3, 3);
    const g = rasterizeBox(walls, b, 0.5);
    expect(occupiedCells(g)).toEqual([]);
    expectRaster(g, walls, b, 0.5);
  });
  it('a wall crossing the box edge is rasterised only inside the box', () => {
    const b = box(1, 1, 3, 3); // grid 1 … 3 at 0.25, the box exactly
    const walls: Wall[] = [[-2, 2.1, 6, 2.1], [2.1, -2, 2.1, 6], [-1, -1.2, 5, 4.8]];
    const g = rasterizeBox(walls, b, 0.25);
    expect([g.originX, g.originY, g.width, g.height]).toEqual([1, 1, 8, 8]);
    expectRaster(g, walls, b, 0.25);
    // the horizontal wall fills its row across the whole box, the vertical one its column
    for (let k = 0; k < 8; k++) {
      expect(cellAt(g, k, 4)).toBe(100);
      expect(cellAt(g, 4, k)).toBe(100);
    }
    // a grid larger than the box (origin rounded down) has no wall beyond the box
    const b2 = box(1.1, 1.1, 2.9, 2.9);
    const g2 = rasterizeBox([[-2, 1.05, 6, 1.05], [1.05, -2, 1.05, 6], [-2, 2.95, 6, 2.95], [2.95, -2, 2.95, 6]], b2, 0.25);
    expect(g2.originX).toBe(1);
    expect(occupiedCells(g2)).toEqual([]);
  });
  it('a point wall marks its cell, and only inside the box', () => {
    const b = box(0, 0, 2, 1.5);
    const g = rasterizeBox([[1.3, 0.7, 1.3, 0.7]], b, 0.5);
    expect(occupiedCells(g)).toEqual([[2, 1]]);
    expect(occupiedCells(rasterizeBox([[2.3, 0.7, 2.3, 0.7]], b, 0.5))).toEqual([]);
  });
  it('walls on the first and last cell row and column: in the grid, none wrapped to another row', () => {
    const res = 0.5;
    const b = box(0, 0, 2, 1.5); // 4 × 3 cells, exactly the box
    // walls along the inside of the bottom row, left column, right column and top row
    const edge: Wall[] = [[0.1, 0.1, 1.9, 0.1], [0.1, 0.1, 0.1, 1.4], [1.9, 0.1, 1.9, 1.4], [0.1, 1.4, 1.9, 1.4]];
    const g = rasterizeBox(edge, b, res);
    const ring = new Set<string>();
    for (let x = 0; x < 4; x++) ring.add(`${x},0`).add(`${x},2`);
    for (let y = 0; y < 3; y++) ring.add(`0,${y}`).add(`3,${y}`);
    expect(new Set(occupiedCells(g).map(([x, y]) => `${x},${y}`))).toEqual(ring);
    // single walls in the corner cells
    expect(occupiedCells(rasterizeBox([[0.1, 0.1, 0.2, 0.2]], b, res))).toEqual([[0, 0]]);
    expect(occupiedCells(rasterizeBox([[1.8, 0.1, 1.9, 0.2]], b, res))).toEqual([[3, 0]]);
    expect(occupiedCells(rasterizeBox([[0.1, 1.3, 0.2, 1.4]], b, res))).toEqual([[0, 2]]);
    expect(occupiedCells(rasterizeBox([[1.8, 1.3, 1.9, 1.4]], b, res))).toEqual([[3, 2]]);
  });
  it('walls lying on the box\'s far edges fall beyond the last cell and are not wrapped in', () => {
    const res = 0.5;
    const b = box(0, 0, 2, 1.5); // cells cover [0, 2) × [0, 1.5)
    // on x = maxX: column 4 does not exist; it must not show up as column 0 of the next row
    const g = rasterizeBox([[2, 0.1, 2, 1.4]], b, res);
    expect(occupiedCells(g)).toEqual([]);
    // on y = maxY: row 3 does not exist
    const h = rasterizeBox([[0.1, 1.5, 1.9, 1.5]], b, res);
    expect(occupiedCells(h)).toEqual([]);
    // the far corner point
    expect(occupiedCells(rasterizeBox([[2, 1.5, 2, 1.5]], b, res))).toEqual([]);
    // the near edges are inside the first row and column
    expect(occupiedCells(rasterizeBox([[0, 0.6, 0, 0.9]], b, res))).toEqual([[0, 1]]);
    expect(occupiedCells(rasterizeBox([[1.1, 0, 1.4, 0]], b, res))).toEqual([[2, 0]]);
  });
  it('walls symmetric about an axis are sampled along their whole length (no gaps)', () => {
    // x1 + x2 = 0 and y1 + y2 = 0: a step count from anything but the wall's own length shows
    const b = box(-2, -2, 2, 2);
    const res = 0.25;
    const g = rasterizeBox([[-1.95, 0.3, 1.95, 0.3], [0.3, -1.95, 0.3, 1.95]], b, res);
    expectRaster(g, [[-1.95, 0.3, 1.95, 0.3], [0.3, -1.95, 0.3, 1.95]], b, res);
    for (let k = 0; k < 16; k++) {
      expect(cellAt(g, k, 9), `row cell ${k}`).toBe(100);
      expect(cellAt(g, 9, k), `column cell ${k}`).toBe(100);
    }
    const d = rasterizeBox([[-1.9, 1.9, 1.9, -1.9]], b, res);
    for (let k = 0; k < 16; k++) expect(cellAt(d, k, 15 - k), `anti-diagonal cell ${k}`).toBe(100);
  });
  it('a wall on the left or bottom edge of a box whose rounded origin would land a hair inside it is drawn, in the cell holding it', () => {
    // 14.35 / 0.05 rounds to 287 exactly, and 287 × 0.05 = 14.350000000000001 > 14.35: an origin
    // taken so would leave the wall on x = minX just left of the first column, off the grid.
    const res = 0.05;
    /** The occupied cells' columns (or rows) hold the coordinate v, to rounding; there is at least one. */
    const holds = (g: OccupancyGrid, axis: 0 | 1, v: number): void => {
      const cells = occupiedCells(g);
      expect(cells.length).toBeGreaterThan(0);
      const origin = axis === 0 ? g.originX : g.originY;
      for (const c of cells) {
        expect(origin + c[axis]! * res).toBeLessThanOrEqual(v + 1e-9);
        expect(origin + (c[axis]! + 1) * res).toBeGreaterThanOrEqual(v - 1e-9);
      }
    };
    const b = box(14.35, 0, 15, 0.5);
    const walls: Wall[] = [[14.35, 0.1, 14.35, 0.4]];
    const g = rasterizeBox(walls, b, res);
    expectRaster(g, walls, b, res);
    holds(g, 0, 14.35);
    for (let cy = 0; cy < g.height; cy++) expect(cellAt(g, g.width - 1, cy), `row ${cy}`).toBe(0);
    holds(rasterizeBox([[14.4, 14.35, 14.9, 14.35]], box(14.35, 14.35, 15, 15), res), 1, 14.35);
    // a hair further in, likewise
    holds(rasterizeBox([[14.36, 0.1, 14.36, 0.4]], b, res), 0, 14.36);
  });
  it('a grid of one row or one column', () => {
    const row = rasterizeBox([[0.3, 0.2, 3.7, 0.2]], box(0, 0, 4, 0.4), 0.5);
    expect([row.width, row.height]).toEqual([8, 1]);
    expect(occupiedCells(row).map(([x]) => x)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
    const col = rasterizeBox([[0.2, 0.3, 0.2, 3.7]], box(0, 0, 0.4, 4), 0.5);
    expect([col.width, col.height]).toEqual([1, 8]);
    expect(occupiedCells(col).map(([, y]) => y)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
  });
});

// ---- enclosed --------------------------------------------------------------------------

/**
 * A cost map from rows drawn top (largest y) first: '#' blocked (Infinity), anything else open
 * (cost 1). Cell (x, y) spans [ox + x·res, ox + (x+1)·res) × [oy + y·res, …).
 */
function costMap(rows: readonly string[], res = 1, originX = 0, originY = 0): CostMap {
  const height = rows.length;
  const width = rows[0]!.length;
  for (const r of rows) expect(r.length).toBe(width);
  const n = width * height;
  const cost = new Float32Array(n);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) cost[y * width + x] = rows[height - 1 - y]![x] === '#' ? Infinity : 1;
  return {
    grid: { resolution: res, originX, originY, width, height, state: new Uint8Array(n), points: new Map() },
    clearance: new Float32Array(n),
    cost,
    relaxed: new Uint8Array(n),
    options: { blockedRadius: 0.2, costRadius: 0.5, proximityWeight: 1, unknownPenalty: 0 },
  };
}

/** The centre of cell (x, y). */
const at = (cm: CostMap, x: number, y: number): Point2 => ({ x: cm.grid.originX + (x + 0.5) * cm.grid.resolution, y: cm.grid.originY + (y + 0.5) * cm.grid.resolution });

/** Reference: breadth-first flood on (x, y) with explicit neighbour bounds. */
function floodStaysInside(cm: CostMap, p: Point2): boolean {
  const { width: W, height: H, resolution: res, originX, originY } = cm.grid;
  const sx = Math.floor((p.x - originX) / res);
  const sy = Math.floor((p.y - originY) / res);
  if (sx < 0 || sy < 0 || sx >= W || sy >= H) return false;
  const blocked = (x: number, y: number): boolean => cm.cost[y * W + x] === Infinity;
  if (blocked(sx, sy)) return false;
  const seen = new Set<string>([`${sx},${sy}`]);
  const queue: Array<[number, number]> = [[sx, sy]];
  while (queue.length > 0) {
    const [x, y] = queue.shift()!;
    if (x === 0 || y === 0 || x === W - 1 || y === H - 1) return false;
    for (const dy of [-1, 0, 1])
      for (const dx of [-1, 0, 1]) {
        const nx = x + dx;
        const ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= W || ny >= H || blocked(nx, ny) || seen.has(`${nx},${ny}`)) continue;
        seen.add(`${nx},${ny}`);
        queue.push([nx, ny]);
      }
  }
  return true;
}

describe('enclosed', () => {
  // 9 wide, 6 high: a closed ring round a 3 × 2 room at x 3…5, y 2…3
  const ring = ['.........', '..#####..', '..#...#..', '..#...#..', '..#####..', '.........'];
  it('a closed ring encloses every open cell inside it', () => {
    const cm = costMap(ring);
    for (let x = 3; x <= 5; x++) for (let y = 2; y <= 3; y++) expect(enclosed(cm, at(cm, x, y)), `${x},${y}`).toBe(true);
  });
  it('the open cells outside the ring are not enclosed', () => {
    const cm = costMap(ring);
    for (const [x, y] of [[0, 0], [1, 3], [7, 2], [4, 5], [8, 5], [1, 1]] as const) expect(enclosed(cm, at(cm, x, y)), `${x},${y}`).toBe(false);
  });
  it('a ring with one orthogonal gap is open, on any of its sides', () => {
    for (const rows of [
      ['.........', '..##.##..', '..#...#..', '..#...#..', '..#####..', '.........'],
      ['.........', '..#####..', '..#...#..', '..#...#..', '..##.##..', '.........'],
      ['.........', '..#####..', '......#..', '..#...#..', '..#####..', '.........'],
      ['.........', '..#####..', '..#...#..', '..#......', '..#####..', '.........'],
    ]) {
      const cm = costMap(rows);
      expect(enclosed(cm, at(cm, 4, 2))).toBe(false);
      expect(floodStaysInside(cm, at(cm, 4, 2))).toBe(false);
    }
  });
  it('a diagonal-only gap lets the region out (moves are 8-connected)', () => {
    // the ring's corner cells missing: inside (3,3) touches (2,4) diagonally only
    const corners = [
      ['.........', '.........', '...####..', '..#...#..', '..#...#..', '..#####..', '.........'],
      ['.........', '.........', '..#####..', '..#...#..', '..#...#..', '..####...', '.........'],
      ['.........', '.........', '..####...', '..#...#..', '..#...#..', '..#####..', '.........'],
      ['.........', '.........', '..#####..', '..#...#..', '..#...#..', '...####..', '.........'],
    ];
    for (const rows of corners) {
      const cm = costMap(rows);
      expect(enclosed(cm, at(cm, 4, 3))).toBe(false);
    }
    // a diagonal ring (blocked cells meeting only at corners) does not hold either
    const diag = costMap(['.......', '...#...', '..#.#..', '.#...#.', '..#.#..', '...#...', '.......']);
    expect(enclosed(diag, at(diag, 3, 3))).toBe(false);
    // but a ring with its corners filled does
    const full = costMap(['.......', '...#...', '..###..', '.##.##.', '..###..', '...#...', '.......']);
    expect(enclosed(full, at(full, 3, 3))).toBe(true);
  });
  it('a region touching only one border is not enclosed, for each border (W ≠ H)', () => {
    // 10 wide, 5 high; the region at x 3…5, y 1…3 broken out to a single border each time;
    // the rest of the border blocked so the region's border cells are the only way out
    const cases: Array<[string, string[]]> = [
      ['left', ['##########', '#######..#', '...#...#.#', '#......#.#', '##########']],
      ['right', ['##########', '#..######.', '#.#...#...', '#.#.......', '##########']],
      ['top', ['####.#####', '####.#####', '###...####', '###...####', '##########']],
      ['bottom', ['##########', '###...####', '###...####', '#####.####', '#####.####']],
    ];
    for (const [side, rows] of cases) {
      const cm = costMap(rows);
      expect(enclosed(cm, at(cm, 4, 2)), side).toBe(false);
      expect(floodStaysInside(cm, at(cm, 4, 2)), side).toBe(false);
    }
    // the same rooms sealed are enclosed
    const sealed = costMap(['##########', '###...####', '###...####', '###...####', '##########']);
    expect(enclosed(sealed, at(sealed, 4, 2))).toBe(true);
  });
  it('a region reaching the right border is open even when the left column is solid (no wrap to the next row)', () => {
    // row-major neighbours of a right-border cell include the next row's first cell
    const cm = costMap(['#######', '#...#..', '#...#.#', '#.....#', '#######']);
    expect(enclosed(cm, at(cm, 2, 2))).toBe(false);
    const cm2 = costMap(['#######', '..#...#', '#.#...#', '#.....#', '#######']);
    expect(enclosed(cm2, at(cm2, 4, 2))).toBe(false);
  });
  it('a point in a cell on the grid border is not enclosed', () => {
    const cm = costMap(['.....', '.....', '.....', '.....']);
    expect(enclosed(cm, at(cm, 0, 2))).toBe(false);
    expect(enclosed(cm, at(cm, 4, 1))).toBe(false);
    expect(enclosed(cm, at(cm, 2, 0))).toBe(false);
    expect(enclosed(cm, at(cm, 2, 3))).toBe(false);
  });
  it('a point outside the grid on any side is not enclosed, even where its row-major index falls into a sealed room', () => {
    // 8 wide, 7 high, a sealed room at x 2…5, y 2…4, grid at (-3, 10) with 0.5 m cells
    const rows = ['########', '########', '##....##', '##....##', '##....##', '########', '########'];
    const cm = costMap(rows, 0.5, -3, 10);
    expect(enclosed(cm, at(cm, 3, 3))).toBe(true);
    // x = 11 is 3 cells past the right edge of row 2: index 2·8 + 11 = cell (3, 3), inside
    expect(enclosed(cm, at(cm, 11, 2))).toBe(false);
    // x = -5 in row 4: index 4·8 − 5 = cell (3, 3), inside
    expect(enclosed(cm, at(cm, -5, 4))).toBe(false);
    expect(enclosed(cm, at(cm, 3, -1))).toBe(false);
    expect(enclosed(cm, at(cm, 3, 7))).toBe(false);
    expect(enclosed(cm, at(cm, 3, 20))).toBe(false);
    expect(enclosed(cm, at(cm, 3, -9))).toBe(false);
    // just outside each side of the grid, in metres
    expect(enclosed(cm, { x: -3.001, y: 11.6 })).toBe(false);
    expect(enclosed(cm, { x: 1.001, y: 11.6 })).toBe(false);
    expect(enclosed(cm, { x: -1.4, y: 9.999 })).toBe(false);
    expect(enclosed(cm, { x: -1.4, y: 13.501 })).toBe(false);
    // and any point in the room, in metres, is enclosed
    expect(enclosed(cm, { x: -1.9, y: 11.01 })).toBe(true);
    expect(enclosed(cm, { x: -0.01, y: 12.49 })).toBe(true);
  });
  it('a point on a blocked cell is not enclosed, even inside a sealed pocket', () => {
    const cm = costMap(['#######', '#.....#', '#..#..#', '#.....#', '#######']);
    expect(enclosed(cm, at(cm, 2, 2))).toBe(true);
    expect(enclosed(cm, at(cm, 3, 2))).toBe(false); // the pillar in the middle
    expect(enclosed(cm, at(cm, 0, 2))).toBe(false); // the wall
  });
  it('an L-shaped room, and a room with an island, are enclosed from any of their cells', () => {
    const L = costMap(['#########', '#..######', '#..######', '#..######', '#.......#', '#.......#', '#########']);
    for (const [x, y] of [[1, 5], [2, 3], [7, 1], [4, 2]] as const) expect(enclosed(L, at(L, x, y)), `${x},${y}`).toBe(true);
    const island = costMap(['##########', '#........#', '#.##..##.#', '#.##..##.#', '#........#', '##########']);
    for (const [x, y] of [[1, 1], [4, 2], [8, 4], [5, 3]] as const) expect(enclosed(island, at(island, x, y)), `${x},${y}`).toBe(true);
    // the L opened at its far end only
    const Lopen = costMap(['#########', '#..######', '#..######', '#..######', '#.......#', '#........', '#########']);
    expect(enclosed(Lopen, at(Lopen, 1, 5))).toBe(false);
    // a room reached only round an island, opened on the far side of it
    const round = costMap(['##########', '#........#', '#.######.#', '#.#....#.#', '#.#.##.#..', '#.#....###', '##########']);
    expect(enclosed(round, at(round, 1, 1))).toBe(false);
    expect(enclosed(round, at(round, 4, 3))).toBe(true);
  });
  it('a tall narrow grid (W < H): rooms at the top and bottom', () => {
    const cm = costMap(['####', '#..#', '####', '#..#', '#..#', '####', '#..#', '###.']);
    expect(enclosed(cm, at(cm, 1, 6))).toBe(true);
    expect(enclosed(cm, at(cm, 2, 4))).toBe(true);
    expect(enclosed(cm, at(cm, 1, 3))).toBe(true);
    expect(enclosed(cm, at(cm, 1, 1))).toBe(false); // its corner opens diagonally onto (3, 0)
  });
  it('agrees with a breadth-first flood on random maps of several shapes', () => {
    let seed = 987654321;
    const rnd = (): number => {
      seed = (seed * 1103515245 + 12345) % 2147483648;
      return seed / 2147483648;
    };
    let trues = 0;
    let falses = 0;
    for (const [W, H] of [[12, 7], [7, 12], [15, 15], [20, 5], [5, 20]] as const)
      for (let m = 0; m < 12; m++) {
        const density = 0.3 + 0.35 * rnd();
        const rows: string[] = [];
        for (let y = 0; y < H; y++) {
          let r = '';
          for (let x = 0; x < W; x++) r += rnd() < density ? '#' : '.';
          rows.push(r);
        }
        const cm = costMap(rows, 0.25, -1.5, 2);
        for (let y = 0; y < H; y++)
          for (let x = 0; x < W; x++) {
            const want = floodStaysInside(cm, at(cm, x, y));
            expect(enclosed(cm, at(cm, x, y)), `${W}×${H} map ${m} at ${x},${y}`).toBe(want);
            if (want) trues++;
            else falses++;
          }
      }
    // the maps exercise both answers
    expect(trues).toBeGreaterThan(20);
    expect(falses).toBeGreaterThan(50);
  });
});
