import { describe, expect, it } from 'vitest';
import { ViewTransform } from '../../src/ui/frames/view-transform.js';
import { transformPoint } from '../../src/core/pose.js';

describe('ViewTransform', () => {
  it('maps world to screen with y up and back', () => {
    const v = new ViewTransform(800, 600, 100, 1, 2);
    expect(v.toScreen(1, 2)).toEqual({ x: 400, y: 300 });
    expect(v.toScreen(2, 3)).toEqual({ x: 500, y: 200 });
    const w = v.toWorld(123, 456);
    const s = v.toScreen(w.x, w.y);
    expect(s.x).toBeCloseTo(123, 9);
    expect(s.y).toBeCloseTo(456, 9);
  });

  it('zooms about the cursor, keeping the world point under it', () => {
    const v = new ViewTransform(800, 600, 50);
    const before = v.toWorld(650, 120);
    v.zoomAt(650, 120, 2.5);
    const after = v.toWorld(650, 120);
    expect(v.scale).toBe(125);
    expect(after.x).toBeCloseTo(before.x, 9);
    expect(after.y).toBeCloseTo(before.y, 9);
  });

  it('pans with the drag', () => {
    const v = new ViewTransform(800, 600, 100);
    const p = v.toScreen(0, 0);
    v.panBy(30, -20);
    const q = v.toScreen(0, 0);
    expect(q.x - p.x).toBeCloseTo(30, 9);
    expect(q.y - p.y).toBeCloseTo(-20, 9);
  });

  it('fits a box inside the margins', () => {
    const v = new ViewTransform(1000, 500);
    v.fit(0, 0, 10, 4, 50);
    const a = v.toScreen(0, 0);
    const b = v.toScreen(10, 4);
    expect(Math.min(a.x, b.x)).toBeGreaterThanOrEqual(49.9);
    expect(Math.max(a.x, b.x)).toBeLessThanOrEqual(950.1);
    expect(Math.min(a.y, b.y)).toBeGreaterThanOrEqual(49.9);
    expect(Math.max(a.y, b.y)).toBeLessThanOrEqual(450.1);
  });

  it('draws a frame\'s coordinates where toScreen puts them, in device pixels', () => {
    const v = new ViewTransform(900, 700, 73, 1.5, -2);
    for (const dpr of [1, 2, 1.25]) {
      for (const frame of [undefined, { x: 2, y: -1, theta: 0.7 }, { x: -3, y: 4, theta: -2.9 }]) {
        const [a, b, c, d, e, f] = v.canvasMatrix(dpr, frame);
        for (const p of [{ x: 0, y: 0 }, { x: 1.2, y: -0.4 }, { x: -5, y: 3 }]) {
          const w = frame ? transformPoint(frame, p) : p;
          const s = v.toScreen(w.x, w.y);
          expect(a * p.x + c * p.y + e).toBeCloseTo(s.x * dpr, 9);
          expect(b * p.x + d * p.y + f).toBeCloseTo(s.y * dpr, 9);
        }
      }
    }
  });
});
