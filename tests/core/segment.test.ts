import { describe, expect, it } from 'vitest';
import { pointSegmentDistance, raySegmentDistance, segment, segmentIntersection } from '../../src/core/segment.js';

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
  });
  it('cast rays onto segments', () => {
    expect(raySegmentDistance(0, 0, 1, 0, 3, -1, 3, 1)).toBeCloseTo(3, 12);
    expect(raySegmentDistance(0, 0, -1, 0, 3, -1, 3, 1)).toBe(Infinity);
    expect(raySegmentDistance(0, 0, 1, 0, 3, 1, 3, 2)).toBe(Infinity);
  });
});
