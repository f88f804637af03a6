import { describe, expect, it } from 'vitest';
import { MAX_EXTRAPOLATION_S, OdometryHistory } from '../../src/serial/odometry-history.js';

describe('odometry at a scan stamp', () => {
  // ODOM every 20 ms of a robot turning at 1.5 rad/s while driving at 0.2 m/s along x (small-angle enough for a line).
  const h = new OdometryHistory(8);
  const at = (t: number) => ({ x: 0.2 * t, y: 0, theta: 1.5 * t });
  for (let k = 0; k <= 10; k++) h.record(k * 0.02, at(k * 0.02));

  it('interpolates between the ODOMs around the stamp', () => {
    const p = h.at(0.173, at(0.2));
    expect(p.x).toBeCloseTo(0.2 * 0.173, 12);
    expect(p.theta).toBeCloseTo(1.5 * 0.173, 12);
  });

  it('carries the newest on at its speed for a turn that ended after it, but not for long', () => {
    const p = h.at(0.215, at(0.2));
    expect(p.theta).toBeCloseTo(1.5 * 0.215, 12);
    const far = h.at(1, at(0.2));
    expect(far.theta).toBeCloseTo(1.5 * (0.2 + MAX_EXTRAPOLATION_S), 12);
  });

  it('clamps before the oldest it keeps, and overwrites the newest when asked', () => {
    expect(h.at(0, at(0.2)).theta).toBeCloseTo(1.5 * 0.06, 12); // 8 samples: 0.06 … 0.2
    h.record(0.2, { x: 1, y: 2, theta: 3 }, true);
    expect(h.at(0.2, { x: 0, y: 0, theta: 0 })).toEqual({ x: 1, y: 2, theta: 3 });
  });
});
