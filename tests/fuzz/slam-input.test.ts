/**
 * Fuzz: whatever the log reader accepts, both SLAM engines take without a throw and answer with
 * finite poses — odometry that jumps by kilometres, ranges at the limits, stamps that repeat or
 * go backwards, a scan of one beam or of thousands.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { MAX_COORDINATE_M } from '../../src/core/limits.js';
import type { Scan } from '../../src/core/types.js';
import { createSlam } from '../../src/slam/index.js';
import { budget } from './budget.js';

const coord = fc.oneof(fc.double({ min: -5, max: 5, noNaN: true }), fc.double({ min: -MAX_COORDINATE_M, max: MAX_COORDINATE_M, noNaN: true }));
const pose = fc.record({ x: coord, y: coord, theta: fc.double({ min: -100, max: 100, noNaN: true }) });
const scan = fc.record({
  beams: fc.oneof(fc.integer({ min: 1, max: 400 }), fc.constant(3000)),
  range: fc.oneof(fc.double({ min: 0, max: 90, noNaN: true }), fc.constantFrom(0, 0.01, 80, 1e6)),
  wiggle: fc.double({ min: 0, max: 3, noNaN: true }),
  stamp: fc.double({ min: -10, max: 1e9, noNaN: true }),
  pose,
});

function toScan(s: { beams: number; range: number; wiggle: number; stamp: number }): Scan {
  const ranges = Float32Array.from({ length: s.beams }, (_, i) => s.range + s.wiggle * Math.sin(i * 0.7));
  return { stamp: s.stamp, angleMin: -Math.PI / 2, angleIncrement: Math.PI / Math.max(1, s.beams), rangeMin: 0.01, rangeMax: 80, ranges };
}

describe('fuzz: SLAM on any log the reader accepts', () => {
  it.each(['seed', 'grid'] as const)('%s SLAM: no throw, finite poses', (engine) => {
    fc.assert(
      fc.property(fc.array(scan, { minLength: 1, maxLength: 8 }), (scans) => {
        const slam = createSlam(engine);
        for (const s of scans) {
          const u = slam.update(toScan(s), { stamp: s.stamp, pose: s.pose });
          expect([u.pose.x, u.pose.y, u.pose.theta].every(Number.isFinite)).toBe(true);
        }
        const g = slam.map.grid();
        expect(g.width * g.height).toBeLessThan(50_000_000);
      }),
      budget(60),
    );
  });
});
