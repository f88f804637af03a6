import { describe, expect, it } from 'vitest';
import { OdometryIntegrator, drawSeedMultipliers, seedPerturb } from '../../src/sim/odometry-noise.js';
import { DEFAULT_ODOMETRY_NOISE, DEFAULT_ROBOT, type OdometryNoise } from '../../src/core/params.js';
import { Rng } from '../../src/core/rng.js';

function stats(xs: number[]): { mean: number; sd: number } {
  const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
  const v = xs.reduce((a, b) => a + (b - mean) ** 2, 0) / (xs.length - 1);
  return { mean, sd: Math.sqrt(v) };
}

const QUIET: OdometryNoise = { ...DEFAULT_ODOMETRY_NOISE, model: 'motion', alpha1: 0, alpha2: 0, alpha3: 0, alpha4: 0, radiusBias: 0, baseBias: 0, slipRate: 0 };

/** Drives `metres` straight (or spins `radians`) in increments of `inc`, many times. */
function runs(noise: OdometryNoise, n: number, inc: number, metres: number, radians = 0, seed = 5) {
  const rng = new Rng(seed);
  const out = [];
  const total = metres || radians;
  const steps = Math.ceil(total / inc - 1e-9);
  inc = total / steps; // whole increments that add up exactly
  const L = DEFAULT_ROBOT.wheelBase;
  for (let k = 0; k < n; k++) {
    const o = new OdometryIntegrator(DEFAULT_ROBOT, noise, rng.fork());
    for (let i = 0; i < steps; i++) {
      if (metres) o.add(inc, inc);
      else o.add((-inc * L) / 2, (inc * L) / 2);
    }
    out.push({ ...o.pose, slips: o.slips });
  }
  return out;
}

describe('odometry noise', () => {
  it('none and a noiseless motion model integrate the wheels exactly', () => {
    const o = new OdometryIntegrator(DEFAULT_ROBOT, { ...DEFAULT_ODOMETRY_NOISE, model: 'none' }, new Rng(1));
    for (let i = 0; i < 100; i++) o.add(0.01, 0.01);
    expect(o.pose.x).toBeCloseTo(1, 12);
    expect(o.pose.y).toBeCloseTo(0, 12);
    const [q] = runs(QUIET, 1, 0.01, 0, Math.PI / 2);
    expect(q!.theta).toBeCloseTo(Math.PI / 2, 12);
    expect(Math.hypot(q!.x, q!.y)).toBeLessThan(1e-12);
  });

  it('motion model: random-walk spread per metre matches alpha3 and alpha2, whatever the step size', () => {
    const noise = { ...QUIET, alpha2: 0.02, alpha3: 0.01 };
    for (const inc of [0.003, 0.03]) {
      const r = runs(noise, 1500, inc, 1);
      const x = stats(r.map((p) => p.x));
      const th = stats(r.map((p) => p.theta));
      expect(x.mean).toBeCloseTo(1, 2);
      expect(x.sd / 0.01).toBeGreaterThan(0.9);
      expect(x.sd / 0.01).toBeLessThan(1.1);
      expect(th.sd / 0.02).toBeGreaterThan(0.9);
      expect(th.sd / 0.02).toBeLessThan(1.1);
    }
  });

  it('motion model: turning noise per radian matches alpha1', () => {
    const r = runs({ ...QUIET, alpha1: 0.05 }, 1500, 0.01, 0, 1);
    const th = stats(r.map((p) => p.theta));
    expect(th.mean).toBeCloseTo(1, 2);
    expect(th.sd / 0.05).toBeGreaterThan(0.9);
    expect(th.sd / 0.05).toBeLessThan(1.1);
  });

  it('motion model: systematic radius and base errors scale distance and rotation', () => {
    const [s] = runs({ ...QUIET, radiusBias: 0.02 }, 1, 0.01, 2);
    expect(s!.x).toBeCloseTo(2 * 1.02, 9);
    const [t] = runs({ ...QUIET, baseBias: 0.05 }, 1, 0.01, 0, Math.PI);
    expect(t!.theta).toBeCloseTo(Math.PI / 1.05, 9);
  });

  it('motion model: slips happen at slipRate per metre', () => {
    const r = runs({ ...QUIET, slipRate: 0.5 }, 40, 0.01, 10);
    const total = r.reduce((a, p) => a + p.slips, 0); // expect 40 · 10 m · 0.5 = 200
    expect(total).toBeGreaterThan(200 - 4 * Math.sqrt(200));
    expect(total).toBeLessThan(200 + 4 * Math.sqrt(200));
    // A run with slips ends off the ideal line; one without stays on it.
    expect(r.some((p) => Math.abs(p.theta) > 0.01)).toBe(true);
  });

  it('seed model (thesis 5.1): each pose component is scaled by 1 + u·f, u in [−1, 1]', () => {
    const rng = new Rng(3);
    const f = 0.02;
    const ratios: number[] = [];
    for (let i = 0; i < 5000; i++) {
      const m = drawSeedMultipliers(f, rng);
      const p = seedPerturb({ x: 2, y: -3, theta: 1 }, m);
      ratios.push(p.x / 2, p.y / -3, p.theta / 1);
    }
    expect(Math.max(...ratios)).toBeLessThanOrEqual(1 + f);
    expect(Math.min(...ratios)).toBeGreaterThanOrEqual(1 - f);
    const { mean, sd } = stats(ratios);
    expect(mean).toBeCloseTo(1, 3);
    expect(sd).toBeCloseTo(f / Math.sqrt(3), 3);
  });
});
