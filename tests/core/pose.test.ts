import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { between, compose, inverse, transformPoint, inverseTransformPoint, wrapAngle, angleDiff } from '../../src/core/index.js';

// fc.double concentrates its draws near zero; integers scaled into the range spread evenly.
const real = (min: number, max: number) => fc.integer({ min: 0, max: 1_000_000 }).map((i) => min + ((max - min) * i) / 1_000_000);
const poseArb = fc.record({ x: real(-100, 100), y: real(-100, 100), theta: real(-10, 10) });

describe('wrapAngle', () => {
  it('maps any angle into [-π, π) keeping its direction', () => {
    fc.assert(
      fc.property(real(-1e4, 1e4), (a) => {
        const w = wrapAngle(a);
        expect(w).toBeGreaterThanOrEqual(-Math.PI);
        expect(w).toBeLessThan(Math.PI);
        expect(Math.cos(w)).toBeCloseTo(Math.cos(a), 6);
        expect(Math.sin(w)).toBeCloseTo(Math.sin(a), 6);
      }),
    );
  });
  it('gives the shortest signed difference across ±π', () => {
    expect(angleDiff(Math.PI - 0.1, -Math.PI + 0.1)).toBeCloseTo(-0.2, 12);
    expect(wrapAngle(3 * Math.PI)).toBeCloseTo(-Math.PI, 12);
  });
});

describe('Pose2 algebra', () => {
  it('compose with the inverse is the identity', () => {
    fc.assert(
      fc.property(poseArb, (p) => {
        const id = compose(p, inverse(p));
        expect(id.x).toBeCloseTo(0, 9);
        expect(id.y).toBeCloseTo(0, 9);
        expect(Math.abs(wrapAngle(id.theta))).toBeLessThan(1e-9);
      }),
    );
  });
  it('between(a, compose(a, d)) recovers d', () => {
    fc.assert(
      fc.property(poseArb, poseArb, (a, d) => {
        const r = between(a, compose(a, d));
        expect(r.x).toBeCloseTo(d.x, 6);
        expect(r.y).toBeCloseTo(d.y, 6);
        expect(angleDiff(r.theta, d.theta)).toBeCloseTo(0, 9);
      }),
    );
  });
  it('transforms points like the thesis matrix T (4.1.2)', () => {
    const p = { x: 1, y: 2, theta: Math.PI / 2 };
    const q = transformPoint(p, { x: 1, y: 0 }); // one metre ahead of a robot facing +y
    expect(q.x).toBeCloseTo(1, 12);
    expect(q.y).toBeCloseTo(3, 12);
    const back = inverseTransformPoint(p, q);
    expect(back.x).toBeCloseTo(1, 12);
    expect(back.y).toBeCloseTo(0, 12);
  });
});
