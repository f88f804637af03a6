import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { World } from '../../src/sim/world.js';
import { pointSegmentDistance, raySegmentDistance } from '../../src/core/segment.js';
import { real } from './helpers.js';

type Wall = [number, number, number, number];

const coord = real(-6, 6);
const wallArb = fc
  .tuple(coord, coord, coord, coord)
  .filter(([a, b, c, d]) => Math.hypot(c - a, d - b) > 1e-3) as fc.Arbitrary<Wall>;
/** Random worlds: up to 80 walls, some axis-aligned (the common case, and DDA's edge cases). */
const worldArb = fc.array(
  fc.oneof(
    wallArb,
    fc.tuple(coord, coord, real(0.1, 5)).map(([x, y, l]) => [x, y, x + l, y] as Wall),
    fc.tuple(coord, coord, real(0.1, 5)).map(([x, y, l]) => [x, y, x, y + l] as Wall),
  ),
  { minLength: 1, maxLength: 80 },
);
const cellArb = fc.oneof(fc.constant(undefined), real(0.1, 3));

function bruteRay(walls: Wall[], ox: number, oy: number, a: number, maxRange: number): number {
  const dx = Math.cos(a);
  const dy = Math.sin(a);
  let best = Infinity;
  for (const [x1, y1, x2, y2] of walls) best = Math.min(best, raySegmentDistance(ox, oy, dx, dy, x1, y1, x2, y2));
  return best <= maxRange ? best : Infinity;
}

function bruteNearest(walls: Wall[], x: number, y: number): number {
  let best = Infinity;
  for (const [x1, y1, x2, y2] of walls) best = Math.min(best, pointSegmentDistance({ x1, y1, x2, y2 }, { x, y }));
  return best;
}

describe('World ray casting', () => {
  it('agrees with brute force over every wall on random worlds', () => {
    let hits = 0;
    let cast = 0;
    fc.assert(
      fc.property(
        worldArb,
        cellArb,
        fc.array(fc.tuple(real(-8, 8), real(-8, 8), real(-4, 4)), {
          minLength: 1,
          maxLength: 20,
        }),
        real(0.5, 30),
        (walls, cellSize, rays, maxRange) => {
          const world = new World(walls, { cellSize });
          for (const [ox, oy, a] of rays) {
            const got = world.castRay(ox, oy, a, maxRange);
            const want = bruteRay(walls, ox, oy, a, maxRange);
            cast++;
            if (want < Infinity) hits++;
            if (want === Infinity) expect(got).toBe(Infinity);
            else expect(Math.abs(got - want)).toBeLessThan(1e-9 * Math.max(1, want));
          }
        },
      ),
      { numRuns: 300 },
    );
    // Both outcomes were exercised in earnest.
    expect(hits / cast).toBeGreaterThan(0.1); // ~23 % on average over ~3,000 rays
    expect(hits / cast).toBeLessThan(0.95);
  });

  it('finds walls hit exactly at cell borders and grid corners', () => {
    // Cell size 1 with walls on integer lines: rays run along and across cell borders.
    const walls: Wall[] = [
      [0, 0, 4, 0],
      [4, 0, 4, 4],
      [4, 4, 0, 4],
      [0, 4, 0, 0],
      [2, 1, 2, 3],
    ];
    const world = new World(walls, { cellSize: 1 });
    expect(world.castRay(1, 2, 0)).toBeCloseTo(1, 12);
    expect(world.castRay(3, 3, Math.PI / 4)).toBeCloseTo(Math.SQRT2, 12);
    expect(world.castRay(1, 1, -Math.PI / 2)).toBeCloseTo(1, 12);
    // A ray exactly along a zero-thickness wall does not see it (as the brute force): it runs on to y=4.
    expect(world.castRay(2, 0.5, Math.PI / 2)).toBeCloseTo(3.5, 12);
    expect(world.castRay(2.5, 2, Math.PI)).toBeCloseTo(0.5, 12); // onto the interior wall, on a cell border
    expect(world.castRay(10, 2, Math.PI)).toBeCloseTo(6, 12); // from outside the grid
    expect(world.castRay(10, 2, 0)).toBe(Infinity);
    expect(world.castRay(1, 2, 0, 0.5)).toBe(Infinity); // beyond maxRange
  });

  it('casts a full scan from a pose into a preallocated array', () => {
    const world = new World([
      [-1, -1, 1, -1],
      [1, -1, 1, 1],
      [1, 1, -1, 1],
      [-1, 1, -1, -1],
    ]);
    const out = new Float32Array(360);
    const lidar = { beams: 360, rateHz: 5, rangeMin: 0.1, rangeMax: 6, mountYaw: 0 };
    const ret = world.castScan({ x: 0, y: 0, theta: Math.PI / 2 }, lidar, out);
    expect(ret).toBe(out);
    for (let i = 0; i < 360; i++) {
      const a = Math.PI / 2 + (i * Math.PI) / 180;
      const want = 1 / Math.max(Math.abs(Math.cos(a)), Math.abs(Math.sin(a)));
      expect(out[i]!).toBeCloseTo(want, 5);
    }
  });
});

describe('World proximity queries', () => {
  it('nearest wall distance and disc overlap agree with brute force', () => {
    fc.assert(
      fc.property(
        worldArb,
        cellArb,
        fc.array(fc.tuple(real(-9, 9), real(-9, 9), real(0.01, 2)), {
          minLength: 1,
          maxLength: 20,
        }),
        (walls, cellSize, queries) => {
          const world = new World(walls, { cellSize });
          for (const [x, y, r] of queries) {
            const want = bruteNearest(walls, x, y);
            expect(world.nearestWallDistance(x, y)).toBeCloseTo(want, 9);
            const hit = world.circleHitsWall(x, y, r);
            if (want < r - 1e-9) {
              expect(hit).toBeGreaterThanOrEqual(0);
              const [x1, y1, x2, y2] = walls[hit]!;
              expect(pointSegmentDistance({ x1, y1, x2, y2 }, { x, y })).toBeLessThan(r);
            } else if (want > r + 1e-9) expect(hit).toBe(-1);
          }
        },
      ),
      { numRuns: 200 },
    );
  });

  it('sweeps a disc to the first contact, never past a wall', () => {
    let contacts = 0;
    let moves = 0;
    fc.assert(
      fc.property(
        worldArb,
        fc.tuple(real(-7, 7), real(-7, 7)),
        fc.tuple(real(-3, 3), real(-3, 3)),
        real(0.05, 0.5),
        (walls, [x0, y0], [mx, my], r) => {
          const world = new World(walls);
          fc.pre(bruteNearest(walls, x0, y0) > r + 1e-6);
          const s = world.sweepCircle(x0, y0, x0 + mx, y0 + my, r);
          moves++;
          if (s !== Infinity) contacts++;
          // Sample the move densely: before s the disc is clear; at s it touches.
          const end = s === Infinity ? 1 : s;
          for (let k = 0; k <= 200; k++) {
            const f = (k / 200) * end;
            expect(bruteNearest(walls, x0 + f * mx, y0 + f * my)).toBeGreaterThan(r - 1e-7);
          }
          if (s !== Infinity) {
            expect(s).toBeGreaterThanOrEqual(0);
            expect(s).toBeLessThanOrEqual(1);
            expect(bruteNearest(walls, x0 + s * mx, y0 + s * my)).toBeCloseTo(r, 6);
          }
        },
      ),
      { numRuns: 200 },
    );
    expect(contacts / moves).toBeGreaterThan(0.03); // ~12 % on average over ~200 moves
    expect(contacts / moves).toBeLessThan(0.95);
  });

  it('lets a disc already touching a wall back away but not go deeper', () => {
    const world = new World([[0, -1, 0, 1]]);
    expect(world.sweepCircle(0.1, 0, 0.2, 0, 0.15)).toBe(Infinity); // overlapping, moving away
    expect(world.sweepCircle(0.1, 0, 0.05, 0, 0.15)).toBe(0); // overlapping, moving in
    expect(world.sweepCircle(1, 0, 0, 0, 0.15)).toBeCloseTo(0.85, 12);
  });
});
