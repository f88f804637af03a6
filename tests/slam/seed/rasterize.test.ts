import { describe, expect, it } from 'vitest';
import { LineMapRaster } from '../../../src/slam/seed/rasterize.js';
import type { MapSegment } from '../../../src/slam/seed/line-map.js';

const seg = (x1: number, y1: number, x2: number, y2: number): MapSegment => ({ id: 0, theta: 0, rho: 0, x1, y1, x2, y2, moments: { n: 0, sx: 0, sy: 0, sxx: 0, sxy: 0, syy: 0 }, hits: 1 });

function cell(g: ReturnType<LineMapRaster['grid']>, x: number, y: number): number {
  return g.data[Math.floor((y - g.originY) / g.resolution) * g.width + Math.floor((x - g.originX) / g.resolution)]!;
}

describe('LineMapRaster', () => {
  it('keeps the free space it traced when the explored area grows', () => {
    const r = new LineMapRaster(0.05, 15);
    // One beam straight ahead, 2 m, from the origin.
    r.addKeyframe({ pose: { x: 0, y: 0, theta: 0 }, angleMin: 0, angleIncrement: 0.01, ranges: Float32Array.from([2]) });
    const g1 = r.grid([seg(2, -1, 2, 1)]);
    expect(cell(g1, 1, 0.01)).toBe(0);
    expect(cell(g1, 2.01, 0.5)).toBe(100);
    expect(cell(g1, 1, 1)).toBe(-1);
    // Far away: the layer must grow, and what it held must survive.
    r.addKeyframe({ pose: { x: 30, y: -20, theta: Math.PI / 2 }, angleMin: 0, angleIncrement: 0.01, ranges: Float32Array.from([3]) });
    const g2 = r.grid([seg(2, -1, 2, 1)]);
    expect(g2.width * g2.resolution).toBeGreaterThan(30);
    expect(cell(g2, 1, 0.01)).toBe(0);
    expect(cell(g2, 30.01, -18)).toBe(0);
    expect(cell(g2, 2.01, 0.5)).toBe(100);
  });
  it('gives the same grid whatever grids were asked for before (a view must not change a replay)', () => {
    const beams = Float32Array.from({ length: 90 }, (_, i) => 1 + (i % 7) * 0.3);
    const frames = [
      { pose: { x: 0, y: 0, theta: 0 }, angleMin: 0, angleIncrement: 0.07, ranges: beams },
      { pose: { x: 3, y: 1, theta: 1 }, angleMin: 0, angleIncrement: 0.07, ranges: beams },
      { pose: { x: 9, y: -4, theta: 2 }, angleMin: 0, angleIncrement: 0.07, ranges: beams },
    ];
    // Walls reaching beyond anything a beam saw, so a grid has to grow past the free layer.
    const walls = [seg(-6, -6, 14, -6), seg(14, -6, 14, 8)];
    const quiet = new LineMapRaster(0.05, 15);
    const asked = new LineMapRaster(0.05, 15);
    asked.grid(walls);
    for (const f of frames) {
      quiet.addKeyframe(f);
      asked.addKeyframe(f);
      asked.grid(walls);
    }
    const a = quiet.grid(walls);
    const b = asked.grid(walls);
    expect([b.originX, b.originY, b.width, b.height]).toEqual([a.originX, a.originY, a.width, a.height]);
    expect(Buffer.from(b.data.buffer).equals(Buffer.from(a.data.buffer))).toBe(true);
    expect(cell(b, 14, 7)).toBe(100);
  });
});

