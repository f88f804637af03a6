import { describe, expect, it } from 'vitest';
import { OdometryCalibration } from '../../../src/slam/seed/odometry-calibration.js';
import { DEFAULT_SEED_SLAM } from '../../../src/slam/seed/index.js';
import { Rng } from '../../../src/core/rng.js';

describe('OdometryCalibration', () => {
  it('learns a wheel radius 5 % too big and a base 4 % too small from corrected motions', () => {
    const c = new OdometryCalibration(DEFAULT_SEED_SLAM);
    const rng = new Rng(2);
    for (let i = 0; i < 2000; i++) {
      const truth = { x: rng.uniform(0, 0.2), y: rng.gaussian(0, 0.005), theta: rng.gaussian(0, 0.2) };
      const raw = { x: truth.x * 1.05, y: truth.y * 1.05, theta: truth.theta * 0.96 };
      c.learn(raw, { x: truth.x + rng.gaussian(0, 0.01), y: truth.y, theta: truth.theta + rng.gaussian(0, 0.005) });
    }
    // ~200 scans of memory with 5–10 % noise per step: within about a percent.
    expect(Math.abs(c.trans - 1 / 1.05)).toBeLessThan(0.015);
    expect(Math.abs(c.rot - 1 / 0.96)).toBeLessThan(0.015);
    const d = c.apply({ x: 1.05, y: 0, theta: 0.96 });
    expect(Math.abs(d.x - 1)).toBeLessThan(0.015);
    expect(Math.abs(d.theta - 1)).toBeLessThan(0.015);
  });

  it('stays within its bound and does nothing when switched off', () => {
    const c = new OdometryCalibration(DEFAULT_SEED_SLAM);
    for (let i = 0; i < 3000; i++) c.learn({ x: 1, y: 0, theta: 1 }, { x: 3, y: 0, theta: 3 });
    expect(c.trans).toBe(1 + DEFAULT_SEED_SLAM.calibrationMaxError);
    const off = new OdometryCalibration({ ...DEFAULT_SEED_SLAM, calibrateOdometry: false });
    off.learn({ x: 1, y: 0, theta: 1 }, { x: 3, y: 0, theta: 3 });
    expect(off.apply({ x: 1, y: 2, theta: 3 })).toEqual({ x: 1, y: 2, theta: 3 });
  });
});
