import { describe, expect, it } from 'vitest';
import { clusterPoints, DEFAULT_CLUSTERING } from '../../../src/slam/features/clustering.js';

/** Points on rays 1° apart at the given ranges. */
function rays(ranges: number[], stepRad = Math.PI / 180): { xy: Float64Array; angles: Float64Array; ranges: Float64Array } {
  const xy = new Float64Array(2 * ranges.length);
  const angles = new Float64Array(ranges.length);
  ranges.forEach((r, i) => {
    angles[i] = i * stepRad;
    xy[2 * i] = r * Math.cos(angles[i]!);
    xy[2 * i + 1] = r * Math.sin(angles[i]!);
  });
  return { xy, angles, ranges: Float64Array.from(ranges) };
}

describe('clusterPoints', () => {
  it('splits where the range jumps and keeps index ranges', () => {
    const r = [...Array(10).fill(2), ...Array(10).fill(4)];
    const { clusters } = clusterPoints(...Object.values(rays(r)) as [Float64Array, Float64Array, Float64Array]);
    expect(clusters).toEqual([{ start: 0, end: 10 }, { start: 10, end: 20 }]);
  });

  it('keeps a far wall whole although its points are farther apart than a near threshold', () => {
    // At 8 m, 1° beams land 14 cm apart: a fixed 10 cm threshold would shatter this arc.
    const { xy, angles, ranges } = rays(Array(30).fill(8));
    expect(clusterPoints(xy, angles, ranges).clusters).toEqual([{ start: 0, end: 30 }]);
    expect(clusterPoints(xy, angles, ranges, { maxGapM: 0.1, minPoints: 1 }).clusters).toHaveLength(30);
  });

  it('splits a 20 cm range step near the robot but not far away (threshold grows with range)', () => {
    const near = rays([1, 1, 1, 1.2, 1.2, 1.2]);
    const far = rays([8, 8, 8, 8.2, 8.2, 8.2]);
    const o = { minPoints: 1 };
    expect(clusterPoints(near.xy, near.angles, near.ranges, o).clusters).toEqual([{ start: 0, end: 3 }, { start: 3, end: 6 }]);
    expect(clusterPoints(far.xy, far.angles, far.ranges, o).clusters).toEqual([{ start: 0, end: 6 }]);
  });

  it('drops clusters with too few points', () => {
    const r = [...Array(10).fill(2), 5, 5, ...Array(10).fill(3)];
    const { clusters, dropped } = clusterPoints(...Object.values(rays(r)) as [Float64Array, Float64Array, Float64Array]);
    expect(clusters.map((c) => [c.start, c.end])).toEqual([[0, 10], [12, 22]]);
    expect(dropped).toEqual([{ start: 10, end: 12 }]);
    expect(DEFAULT_CLUSTERING.minPoints).toBeGreaterThan(2);
  });

  it('never bridges a gap wider than maxGapM (a doorway)', () => {
    const { xy, angles, ranges } = rays(Array(40).fill(30)); // 52 cm apart at 30 m
    expect(clusterPoints(xy, angles, ranges, { maxGapM: 0.4, minPoints: 1 }).clusters).toHaveLength(40);
  });
});
