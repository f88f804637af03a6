import { describe, expect, it } from 'vitest';
import { iterativeEndPointFit } from '../../../src/slam/features/iepf.js';

/** Points sampled every `step` m along a polyline through the given corners. */
function polyline(corners: [number, number][], step = 0.05): { xy: Float64Array; cornerIdx: number[] } {
  const pts: number[] = [];
  const cornerIdx: number[] = [0];
  for (let k = 0; k + 1 < corners.length; k++) {
    const [ax, ay] = corners[k]!, [bx, by] = corners[k + 1]!;
    const n = Math.round(Math.hypot(bx - ax, by - ay) / step);
    for (let i = k === 0 ? 0 : 1; i <= n; i++) pts.push(ax + ((bx - ax) * i) / n, ay + ((by - ay) * i) / n);
    cornerIdx.push(pts.length / 2 - 1);
  }
  return { xy: Float64Array.from(pts), cornerIdx };
}

describe('iterativeEndPointFit', () => {
  it('keeps a straight run as one segment', () => {
    const { xy } = polyline([[0, 0], [3, 0]]);
    expect(iterativeEndPointFit(xy, 0.02)).toEqual([0, xy.length / 2 - 1]);
  });

  it('splits an L at its corner', () => {
    const { xy, cornerIdx } = polyline([[0, 0], [2, 0], [2, 1.5]]);
    expect(iterativeEndPointFit(xy, 0.02)).toEqual(cornerIdx);
  });

  it('finds every corner of a zig-zag and nothing else', () => {
    const { xy, cornerIdx } = polyline([[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]);
    expect(iterativeEndPointFit(xy, 0.05)).toEqual(cornerIdx);
  });

  it('ignores a bump smaller than the threshold and splits on a larger one', () => {
    const { xy } = polyline([[0, 0], [1, 0.03], [2, 0]]);
    expect(iterativeEndPointFit(xy, 0.05)).toHaveLength(2);
    expect(iterativeEndPointFit(xy, 0.01)).toHaveLength(3);
  });

  it('works on a sub-range and returns its end points', () => {
    const { xy } = polyline([[0, 0], [2, 0], [2, 2]]);
    // The corner (2, 0) is point 40: points 30..49 hold it, points 10..29 are straight.
    expect(iterativeEndPointFit(xy, 0.02, 30, 50)).toEqual([30, 40, 49]);
    expect(iterativeEndPointFit(xy, 0.02, 10, 30)).toEqual([10, 29]);
  });
});
