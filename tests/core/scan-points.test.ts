import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { scanToPoints, transformPoint, transformPointsInPlace, type Scan } from '../../src/core/index.js';

/** Evenly spread reals (fc.double favours tiny magnitudes). */
const real = (min: number, max: number) => fc.integer({ min: 0, max: 1_000_000 }).map((k) => min + ((max - min) * k) / 1_000_000);

describe('scanToPoints', () => {
  it('turns valid beams into robot-frame points and skips missing returns', () => {
    const scan: Scan = {
      stamp: 0,
      angleMin: -Math.PI / 2,
      angleIncrement: Math.PI / 2,
      rangeMin: 0.1,
      rangeMax: 10,
      ranges: Float32Array.from([1, NaN, 2, Infinity]),
    };
    const p = scanToPoints(scan);
    expect(p.length).toBe(4);
    expect(p[0]).toBeCloseTo(0, 12); // beam 0 at −90°: the robot's right
    expect(p[1]).toBeCloseTo(-1, 12);
    expect(p[2]).toBeCloseTo(0, 6); // beam 2 at +90°: the left
    expect(p[3]).toBeCloseTo(2, 6);
    // Up to a range: the 2 m return is dropped at 1.5 m, kept at exactly 2 m.
    expect(Array.from(scanToPoints(scan, 1.5))).toEqual(Array.from(p.slice(0, 2)));
    expect(scanToPoints(scan, 2).length).toBe(4);
  });
});

describe('transformPointsInPlace', () => {
  it('matches transformPoint on every packed point, in place or into another array', () => {
    fc.assert(
      fc.property(
        fc.record({ x: real(-50, 50), y: real(-50, 50), theta: real(-7, 7) }),
        fc.array(real(-20, 20), { minLength: 2, maxLength: 40 }).map((a) => Float64Array.from(a.length % 2 ? a.slice(1) : a)),
        (pose, xy) => {
          const copy = Float64Array.from(xy);
          const out = new Float64Array(xy.length);
          transformPointsInPlace(pose, xy, out);
          transformPointsInPlace(pose, copy);
          for (let i = 0; i < xy.length; i += 2) {
            const q = transformPoint(pose, { x: xy[i]!, y: xy[i + 1]! });
            expect(out[i]).toBeCloseTo(q.x, 9);
            expect(out[i + 1]).toBeCloseTo(q.y, 9);
            expect(copy[i]).toBe(out[i]);
          }
        },
      ),
    );
  });
});
