import { describe, expect, it } from 'vitest';
import { integrateArc } from '../../src/core/drive.js';
import { compose } from '../../src/core/pose.js';
import { partOf } from '../../src/slam/stall-smoother.js';

const I = () => ({ x: 0, y: 0, theta: 0 });

describe('StallSmoother interpolation of a caught-up motion', () => {
  it('follows the arc the robot drove, not the chord', () => {
    for (const [ds, dth] of [
      [1.2, Math.PI / 2],
      [0.4, -2.5],
      [2, 0.05],
      [0, 1.4],
    ] as const) {
      const m = integrateArc(I(), ds, dth, I());
      for (const t of [0, 0.25, 0.5, 1]) {
        const want = integrateArc(I(), ds * t, dth * t, I());
        const got = partOf(m, t);
        expect(Math.hypot(got.x - want.x, got.y - want.y)).toBeLessThan(1e-9);
        expect(got.theta).toBeCloseTo(want.theta, 12);
      }
    }
  });

  it('two halves make the whole, sideways drift included', () => {
    const m = { x: 0.7, y: -0.3, theta: 1.1 };
    const half = partOf(m, 0.5);
    const whole = compose(half, half);
    expect(Math.hypot(whole.x - m.x, whole.y - m.y)).toBeLessThan(1e-9);
    expect(whole.theta).toBeCloseTo(m.theta, 12);
  });
});
