import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  arcStep,
  bodyVelocity,
  eulerStep,
  fromThesisFrame,
  rampWheel,
  thesisStep,
  toThesisFrame,
  turnRadius,
} from '../../src/sim/kinematics.js';
import { angleDiff } from '../../src/core/angle.js';
import type { Pose2 } from '../../src/core/pose.js';
import { real } from './helpers.js';

const L = 0.2;

function integrate(step: (p: Pose2) => Pose2, p: Pose2, n: number): Pose2 {
  let q = p;
  for (let i = 0; i < n; i++) q = step(q);
  return q;
}

describe('differential drive kinematics', () => {
  it('drives straight along the heading with equal wheel speeds', () => {
    const p = integrate((q) => arcStep(q, 0.3, 0.3, L, 0.01), { x: 1, y: 2, theta: Math.PI / 6 }, 100);
    expect(p.x).toBeCloseTo(1 + 0.3 * Math.cos(Math.PI / 6), 12);
    expect(p.y).toBeCloseTo(2 + 0.3 * Math.sin(Math.PI / 6), 12);
    expect(p.theta).toBeCloseTo(Math.PI / 6, 12);
  });

  it('spins in place with opposite wheel speeds at ω = 2v/L', () => {
    const p = integrate((q) => arcStep(q, -0.1, 0.1, L, 0.01), { x: 1, y: 2, theta: 0 }, 100);
    expect(p.x).toBeCloseTo(1, 12);
    expect(p.y).toBeCloseTo(2, 12);
    expect(p.theta).toBeCloseTo((2 * 0.1) / L, 12); // 1 rad after 1 s
    expect(bodyVelocity(-0.1, 0.1, L)).toEqual({ v: 0, w: 1 });
  });

  it('drives a circle whose radius follows from the wheel speeds', () => {
    const vl = 0.1;
    const vr = 0.3;
    const R = turnRadius(vl, vr, L); // (vr + vl)/(vr − vl) · L/2 = 0.2 m, centre to the left
    expect(R).toBeCloseTo(0.2, 12);
    let p: Pose2 = { x: 0, y: 0, theta: 0 };
    const w = (vr - vl) / L;
    const steps = Math.round((2 * Math.PI) / w / 0.01);
    for (let i = 0; i < steps; i++) {
      p = arcStep(p, vl, vr, L, 0.01);
      expect(Math.hypot(p.x, p.y - R)).toBeCloseTo(R, 10); // on the circle about (0, R)
    }
    expect(Math.hypot(p.x, p.y)).toBeLessThan(0.01); // back near the start after one lap
  });

  it("the thesis's own form (forward = its y axis) equals our REP-103 Euler step after the frame change", () => {
    fc.assert(
      fc.property(
        real(-5, 5),
        real(-5, 5),
        real(-Math.PI, Math.PI),
        real(-0.3, 0.3),
        real(-0.3, 0.3),
        real(0.001, 0.5),
        (x, y, th, vl, vr, dt) => {
          const ours: Pose2 = { x, y, theta: th };
          const t = thesisStep(toThesisFrame(ours), vl, vr, L, dt);
          const back = fromThesisFrame(t);
          const e = eulerStep(ours, vl, vr, L, dt);
          expect(back.x).toBeCloseTo(e.x, 9);
          expect(back.y).toBeCloseTo(e.y, 9);
          expect(angleDiff(back.theta, e.theta)).toBeCloseTo(0, 9);
        },
      ),
    );
  });

  it('the thesis Euler integration converges to our exact arc as Δt shrinks', () => {
    const start: Pose2 = { x: 0, y: 0, theta: 0.3 };
    const exact = arcStep(start, 0.12, 0.27, L, 2); // one exact 2 s arc
    const errAt = (dt: number): number => {
      const n = Math.round(2 / dt);
      const p = fromThesisFrame(integrate((q) => thesisStep(q, 0.12, 0.27, L, dt), toThesisFrame(start), n));
      return Math.hypot(p.x - exact.x, p.y - exact.y);
    };
    const e1 = errAt(0.2); // the thesis's Δt: one LDS period
    const e2 = errAt(0.02);
    const e3 = errAt(0.002);
    expect(e2).toBeLessThan(e1 / 5); // first order: ~10× smaller per 10× smaller Δt
    expect(e3).toBeLessThan(e2 / 5);
    expect(e3).toBeLessThan(1e-3); // < 1 mm over a 0.39 m arc
    // Splitting an arc into pieces changes nothing: it is exact.
    const pieces = integrate((q) => arcStep(q, 0.12, 0.27, L, 0.01), start, 200);
    expect(pieces.x).toBeCloseTo(exact.x, 10);
    expect(pieces.y).toBeCloseTo(exact.y, 10);
  });

  it('ramps wheel speeds at the acceleration limit and saturates at top speed', () => {
    let v = 0;
    const seen: number[] = [];
    for (let i = 0; i < 100; i++) {
      const nv = rampWheel(v, 1.0, 0.3, 0.5, 0.01);
      expect(nv - v).toBeLessThanOrEqual(0.5 * 0.01 + 1e-15);
      v = nv;
      seen.push(v);
    }
    expect(v).toBe(0.3);
    expect(seen[59]).toBeCloseTo(0.3, 12); // 0.6 s to top speed at 0.5 m/s²
    expect(seen[28]!).toBeLessThan(0.3);
    expect(rampWheel(0.3, -1, 0.3, 0.5, 0.01)).toBeCloseTo(0.295, 12);
  });
});
