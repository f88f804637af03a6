import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { arcStep } from '../../src/core/drive.js';
import { eulerStep, fromThesisFrame, thesisStep, toThesisFrame } from '../../src/sim/kinematics.js';
import { angleDiff } from '../../src/core/angle.js';
import type { Pose2 } from '../../src/core/pose.js';
import { real } from './helpers.js';

const L = 0.2;

function integrate(step: (p: Pose2) => Pose2, p: Pose2, n: number): Pose2 {
  let q = p;
  for (let i = 0; i < n; i++) q = step(q);
  return q;
}

describe("the thesis's kinematics (4.2)", () => {
  it('its own form (forward = its y axis) equals our REP-103 Euler step after the frame change', () => {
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

  it('its Euler integration converges to the exact arc of src/core/drive.ts as Δt shrinks', () => {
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
  });
});
