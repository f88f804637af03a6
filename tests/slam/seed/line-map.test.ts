import { describe, expect, it } from 'vitest';
import { LineMap, type ObservedSegment } from '../../../src/slam/seed/line-map.js';
import { addPoints, emptyMoments, fitLine } from '../../../src/slam/features/tls.js';

/** An observed segment from (x1, y1) to (x2, y2) with points every 5 cm on it. */
function obs(x1: number, y1: number, x2: number, y2: number): ObservedSegment {
  const n = Math.max(2, Math.round(Math.hypot(x2 - x1, y2 - y1) / 0.05) + 1);
  const xy = new Float64Array(2 * n);
  for (let i = 0; i < n; i++) {
    xy[2 * i] = x1 + ((x2 - x1) * i) / (n - 1);
    xy[2 * i + 1] = y1 + ((y2 - y1) * i) / (n - 1);
  }
  const moments = addPoints(emptyMoments(), xy, 0, n);
  const f = fitLine(moments);
  return { theta: f.theta, rho: f.rho, x1, y1, x2, y2, moments };
}

describe('LineMap association (thesis 6.3.2)', () => {
  it('extends an overlapping segment on the same line to the longest extent', () => {
    const m = new LineMap();
    m.associate(obs(0, 2, 3, 2));
    const r = m.associate(obs(2, 2.02, 5, 2.02));
    expect(r.kind).toBe('extended');
    expect(m.segments).toHaveLength(1);
    const s = m.segments[0]!;
    expect(Math.min(s.x1, s.x2)).toBeCloseTo(0, 1);
    expect(Math.max(s.x1, s.x2)).toBeCloseTo(5, 1);
    // Refit to both point sets: the line runs between the two observations.
    for (const y of [s.y1, s.y2]) expect(Math.abs(y - 2.01)).toBeLessThan(0.02);
  });

  it('never shortens a segment when a shorter piece inside it is seen', () => {
    const m = new LineMap();
    m.associate(obs(0, 0, 4, 0));
    expect(m.associate(obs(1, 0, 2, 0)).kind).toBe('extended');
    const s = m.segments[0]!;
    expect(Math.abs(s.x2 - s.x1)).toBeCloseTo(4, 6);
  });

  it('adds a collinear but disjoint segment (the same wall beyond a door)', () => {
    const m = new LineMap();
    m.associate(obs(0, 2, 2, 2));
    const r = m.associate(obs(3, 2, 5, 2));
    expect(r.kind).toBe('added-disjoint');
    expect(m.segments).toHaveLength(2);
  });

  it('adds a segment whose line matches nothing', () => {
    const m = new LineMap();
    m.associate(obs(0, 2, 2, 2));
    expect(m.associate(obs(0, 2.5, 2, 2.5)).kind).toBe('added-new'); // parallel, 50 cm away
    expect(m.associate(obs(1, 0, 1, 1.5)).kind).toBe('added-new'); // perpendicular
    expect(m.segments).toHaveLength(3);
  });

  it('merges two map segments that an extension bridges', () => {
    const m = new LineMap();
    m.associate(obs(0, 0, 2, 0));
    m.associate(obs(3, 0, 5, 0));
    expect(m.segments).toHaveLength(2);
    expect(m.associate(obs(1.5, 0, 3.5, 0)).kind).toBe('extended');
    expect(m.segments).toHaveLength(1);
    const s = m.segments[0]!;
    expect(Math.abs(s.x2 - s.x1)).toBeCloseTo(5, 6);
  });

  it('exposes the thesis representation [θ, ρ, X1, Y1, X2, Y2]', () => {
    const m = new LineMap();
    m.associate(obs(1, -1, 1, 1));
    const [row] = m.rows();
    expect(row).toHaveLength(6);
    expect(row![0]).toBeCloseTo(0, 9);
    expect(row![1]).toBeCloseTo(1, 9);
  });
});
