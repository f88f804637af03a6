import { describe, expect, it } from 'vitest';
import { Rng } from '../../src/core/rng.js';
import { pointSegmentDistance } from '../../src/core/segment.js';
import { CELLS_PER_WALL, REGISTRATIONS_PER_WALL } from '../../src/sim/wall-index.js';
import { World } from '../../src/sim/world.js';

/** The nearest hit of a ray by testing every wall. */
function bruteRay(walls: number[][], ox: number, oy: number, a: number): number {
  const dx = Math.cos(a);
  const dy = Math.sin(a);
  let best = Infinity;
  for (const [x1, y1, x2, y2] of walls) {
    const sx = x2! - x1!;
    const sy = y2! - y1!;
    const den = dx * sy - dy * sx;
    if (den === 0) continue;
    const t = ((x1! - ox) * sy - (y1! - oy) * sx) / den;
    const u = ((x1! - ox) * dy - (y1! - oy) * dx) / den;
    if (t >= 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  return best;
}

describe('the wall index is sized by its walls', () => {
  it('four walls a kilometre apart: about a thousand cells, not 250 000', () => {
    const h = 500;
    const w = new World([[-h, -h, h, -h], [h, -h, h, h], [h, h, -h, h], [-h, h, -h, -h]]);
    expect(w.cols * w.rows).toBeLessThanOrEqual(1100);
  });

  it('long crossing walls: cells and registrations within their budgets, and rays exact', () => {
    const rng = new Rng(3);
    const walls = Array.from({ length: 400 }, () => [rng.uniform(-400, 400), rng.uniform(-400, 400), rng.uniform(-400, 400), rng.uniform(-400, 400)]);
    const w = new World(walls as [number, number, number, number][]);
    expect(w.cols * w.rows).toBeLessThanOrEqual(CELLS_PER_WALL * walls.length + 2 * (w.cols + w.rows));
    expect(w.registrations).toBeLessThanOrEqual(REGISTRATIONS_PER_WALL * walls.length + 4 * (w.cols + w.rows));
    for (let k = 0; k < 200; k++) {
      const ox = rng.uniform(-300, 300);
      const oy = rng.uniform(-300, 300);
      const a = rng.uniform(-Math.PI, Math.PI);
      expect(w.castRay(ox, oy, a)).toBeCloseTo(bruteRay(walls, ox, oy, a), 6);
    }
    const p = { x: 10, y: -20 };
    const near = w.nearestWall(p.x, p.y);
    const brute = Math.min(...walls.map(([x1, y1, x2, y2]) => pointSegmentDistance({ x1: x1!, y1: y1!, x2: x2!, y2: y2! }, p)));
    expect(near.distance).toBeCloseTo(brute, 9);
  });
});
