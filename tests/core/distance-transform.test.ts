import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { distanceTransform } from '../../src/core/distance-transform.js';

describe('distanceTransform', () => {
  it('matches brute force on random seed sets', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 1, max: 24 }),
        fc.integer({ min: 1, max: 24 }),
        fc.array(fc.nat(), { minLength: 1, maxLength: 12 }),
        (w, h, picks) => {
          const seeds = new Uint8Array(w * h);
          for (const p of picks) seeds[p % (w * h)] = 1;
          const d = distanceTransform(seeds, w, h);
          for (let i = 0; i < w * h; i++) {
            let best = Infinity;
            for (let j = 0; j < w * h; j++) {
              if (!seeds[j]) continue;
              best = Math.min(best, Math.hypot((i % w) - (j % w), Math.floor(i / w) - Math.floor(j / w)));
            }
            if (Math.abs(d[i]! - best) > 1e-4) return false;
          }
          return true;
        },
      ),
      { numRuns: 150 },
    );
  });
  it('gives a large finite distance when there is no obstacle at all', () => {
    const d = distanceTransform(new Uint8Array(12), 4, 3);
    expect(Array.from(d).every((v) => v >= 1e9 && Number.isFinite(v))).toBe(true);
  });
});
