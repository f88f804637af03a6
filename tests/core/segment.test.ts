import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { pointSegmentDistance, pointSegmentDistanceSq, raySegmentDistance, segment, segmentIntersection } from '../../src/core/segment.js';

describe('segments', () => {
  it('intersect where they cross and not where they miss', () => {
    const hit = segmentIntersection(segment(0, 0, 2, 2), segment(0, 2, 2, 0));
    expect(hit).not.toBeNull();
    expect(hit!.x).toBeCloseTo(1, 12);
    expect(hit!.y).toBeCloseTo(1, 12);
    expect(segmentIntersection(segment(0, 0, 1, 0), segment(0, 1, 1, 1))).toBeNull();
    expect(segmentIntersection(segment(0, 0, 1, 1), segment(2, 0, 3, -5))).toBeNull();
  });
  it('measure point distance to the interior and to the end points', () => {
    const s = segment(0, 0, 4, 0);
    expect(pointSegmentDistance(s, { x: 2, y: 3 })).toBeCloseTo(3, 12);
    expect(pointSegmentDistance(s, { x: 7, y: 4 })).toBeCloseTo(5, 12);
    expect(pointSegmentDistance(segment(1, 1, 1, 1), { x: 4, y: 5 })).toBeCloseTo(5, 12); // a point segment
  });
  it('measure the same distance as the nearest of many points along the segment', () => {
    const real = (a: number, b: number) => fc.integer({ min: 0, max: 100_000 }).map((k) => a + ((b - a) * k) / 100_000);
    fc.assert(
      fc.property(real(-5, 5), real(-5, 5), real(-5, 5), real(-5, 5), real(-5, 5), real(-5, 5), (px, py, x1, y1, x2, y2) => {
        let brute = Infinity;
        for (let i = 0; i <= 2000; i++) {
          const t = i / 2000;
          brute = Math.min(brute, Math.hypot(px - (x1 + t * (x2 - x1)), py - (y1 + t * (y2 - y1))));
        }
        const d = pointSegmentDistance(segment(x1, y1, x2, y2), { x: px, y: py });
        expect(d).toBeLessThanOrEqual(brute + 1e-12);
        expect(d).toBeGreaterThan(brute - 0.01);
        expect(pointSegmentDistanceSq(px, py, x1, y1, x2, y2)).toBeCloseTo(d * d, 12);
      }),
      { numRuns: 200 },
    );
  });
  it('cast rays onto segments', () => {
    expect(raySegmentDistance(0, 0, 1, 0, 3, -1, 3, 1)).toBeCloseTo(3, 12);
    expect(raySegmentDistance(0, 0, -1, 0, 3, -1, 3, 1)).toBe(Infinity);
    expect(raySegmentDistance(0, 0, 1, 0, 3, 1, 3, 2)).toBe(Infinity);
  });
});
