import { describe, expect, it } from 'vitest';
import { snapPoint, snapToGrid } from '../../src/ui/editor/snap.js';

const base = { gridM: 0.1, walls: [] as [number, number, number, number][], endRadiusM: 0.1, axisLock: false };

describe('snapping', () => {
  it('rounds to 5, 10 and 50 cm grids without float drift', () => {
    expect(snapToGrid(0.3100001, 0.1)).toBe(0.3);
    expect(snapToGrid(1.26, 0.05)).toBe(1.25);
    expect(snapToGrid(-0.74, 0.5)).toBe(-0.5);
    expect(snapToGrid(0.123, 0)).toBe(0.123);
  });

  it('prefers a wall end within the radius over the grid', () => {
    const r = snapPoint({ x: 1.04, y: 2.03 }, { ...base, walls: [[1.037, 2.011, 5, 5]] });
    expect(r.kind).toBe('end');
    expect(r.point).toEqual({ x: 1.037, y: 2.011 });
  });

  it('ignores wall ends beyond the radius and snaps to the grid', () => {
    const r = snapPoint({ x: 1.34, y: 2.26 }, { ...base, walls: [[1, 2, 5, 5]] });
    expect(r.kind).toBe('grid');
    expect(r.point).toEqual({ x: 1.3, y: 2.3 });
  });

  it('Shift aligns with the anchor along the dominant axis', () => {
    const h = snapPoint({ x: 3.02, y: 1.17 }, { ...base, axisLock: true, anchor: { x: 1, y: 1 } });
    expect(h).toEqual({ point: { x: 3, y: 1 }, kind: 'axis' });
    const v = snapPoint({ x: 1.2, y: -2.04 }, { ...base, axisLock: true, anchor: { x: 1, y: 1 } });
    expect(v).toEqual({ point: { x: 1, y: -2 }, kind: 'axis' });
  });

  it('snaps to the polyline being drawn (closing a room)', () => {
    const r = snapPoint({ x: 0.02, y: -0.03 }, { ...base, gridM: 0, points: [{ x: 0, y: 0 }] });
    expect(r).toEqual({ point: { x: 0, y: 0 }, kind: 'end' });
  });
});
