import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  arcStep,
  arcStepDistances,
  clampWheelSpeed,
  integrateArc,
  limitAcceleration,
  rampWheel,
  stepLength,
  stoppingSpeed,
  turnRadius,
  twistToWheels,
  wheelsToTwist,
} from '../../src/core/drive.js';
import { angleDiff } from '../../src/core/angle.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { Pose2 } from '../../src/core/pose.js';
import { real } from '../sim/helpers.js';

const L = 0.2;

function integrate(step: (p: Pose2) => Pose2, p: Pose2, n: number): Pose2 {
  let q = p;
  for (let i = 0; i < n; i++) q = step(q);
  return q;
}

/** Forward Euler with the heading at the start of each step: first order, no arc assumed. */
function euler(p: Pose2, left: number, right: number, dt: number, n: number): Pose2 {
  const { v, w } = wheelsToTwist({ left, right }, L);
  let { x, y, theta } = p;
  const h = dt / n;
  for (let i = 0; i < n; i++) {
    x += v * Math.cos(theta) * h;
    y += v * Math.sin(theta) * h;
    theta += w * h;
  }
  return { x, y, theta };
}

describe('differential drive: exact arc integration', () => {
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
    expect(wheelsToTwist({ left: -0.1, right: 0.1 }, L)).toEqual({ v: 0, w: 1 });
    // A full turn and a bit comes back wrapped to [−π, π).
    const q = arcStep({ x: 0, y: 0, theta: 3 }, -0.1, 0.1, L, 1);
    expect(q.theta).toBeCloseTo(4 - 2 * Math.PI, 12);
    expect(Math.hypot(q.x, q.y)).toBeLessThan(1e-15);
  });

  it('drives a circle whose radius follows from the wheel speeds', () => {
    const vl = 0.1;
    const vr = 0.3;
    const R = turnRadius({ left: vl, right: vr }, L); // (vr + vl)/(vr − vl) · L/2 = 0.2 m, centre to the left
    expect(R).toBeCloseTo(0.2, 12);
    expect(turnRadius({ left: 0.2, right: 0.2 }, L)).toBe(Infinity);
    let p: Pose2 = { x: 0, y: 0, theta: 0 };
    const w = (vr - vl) / L;
    const steps = Math.round((2 * Math.PI) / w / 0.01);
    for (let i = 0; i < steps; i++) {
      p = arcStep(p, vl, vr, L, 0.01);
      expect(Math.hypot(p.x, p.y - R)).toBeCloseTo(R, 10); // on the circle about (0, R)
    }
    expect(Math.hypot(p.x, p.y)).toBeLessThan(0.01); // back near the start after one lap
  });

  it('is what small-step Euler converges to, for any wheel speeds', () => {
    fc.assert(
      fc.property(real(-Math.PI, Math.PI), real(-0.3, 0.3), real(-0.3, 0.3), real(0.05, 2), (th, vl, vr, dt) => {
        const start: Pose2 = { x: 0.5, y: -1, theta: th };
        const exact = arcStep(start, vl, vr, L, dt);
        const coarse = euler(start, vl, vr, dt, 200);
        const fine = euler(start, vl, vr, dt, 20000);
        const err = (p: Pose2): number => Math.hypot(p.x - exact.x, p.y - exact.y);
        // First order: 100× the steps, about 100× closer, down to rounding (20,000 steps of ~1e-16 m each).
        expect(err(fine)).toBeLessThanOrEqual(err(coarse) / 50 + 1e-9);
        expect(err(fine)).toBeLessThan(1e-4); // < 0.1 mm after up to 0.6 m and 6 rad
        expect(Math.abs(angleDiff(fine.theta, exact.theta))).toBeLessThan(1e-9);
      }),
      { numRuns: 50 },
    );
  });

  it('is exact: one long arc equals the same arc in many pieces', () => {
    const start: Pose2 = { x: 0, y: 0, theta: 0.3 };
    const whole = arcStep(start, 0.12, 0.27, L, 2);
    const pieces = integrate((q) => arcStep(q, 0.12, 0.27, L, 0.01), start, 200);
    expect(pieces.x).toBeCloseTo(whole.x, 10);
    expect(pieces.y).toBeCloseTo(whole.y, 10);
    expect(pieces.theta).toBeCloseTo(whole.theta, 10);
  });

  it('has no seam between nearly straight and curved arcs', () => {
    const p: Pose2 = { x: 1, y: 1, theta: 1 };
    const ds = 0.5;
    // Just below and just above the straight-line threshold (1e-9 rad) the two formulas agree
    // far below a microstep (69 µm): the curved one loses digits to cancellation there.
    const below = integrateArc(p, ds, 0.9e-9, { x: 0, y: 0, theta: 0 });
    const above = integrateArc(p, ds, 1.1e-9, { x: 0, y: 0, theta: 0 });
    expect(Math.hypot(below.x - above.x, below.y - above.y)).toBeLessThan(1e-6);
    // And the straight case is the exact chord: a perfectly straight 0.5 m.
    const straight = integrateArc(p, ds, 0, { x: 0, y: 0, theta: 0 });
    expect(straight).toEqual({ x: 1 + ds * Math.cos(1), y: 1 + ds * Math.sin(1), theta: 1 });
  });

  it('integrates in place or into another pose alike, from wheel distances', () => {
    const p: Pose2 = { x: 0.2, y: 0.1, theta: -2 };
    const out = arcStepDistances(p, 0.03, 0.05, L, { x: 0, y: 0, theta: 0 });
    const q = { ...p };
    expect(arcStepDistances(q, 0.03, 0.05, L, q)).toBe(q);
    expect(q).toEqual(out);
    expect(p).toEqual({ x: 0.2, y: 0.1, theta: -2 });
    expect(out.theta).toBeCloseTo(-2 + 0.02 / L, 14);
  });
});

describe('differential drive: twist and wheels', () => {
  it('converts a twist to wheel speeds and back', () => {
    const c = twistToWheels(0.1, 0.5, DEFAULT_ROBOT);
    expect(c.left).toBeCloseTo(0.05, 14);
    expect(c.right).toBeCloseTo(0.15, 14);
    const t = wheelsToTwist(c, DEFAULT_ROBOT.wheelBase);
    expect(t.v).toBeCloseTo(0.1, 14);
    expect(t.w).toBeCloseTo(0.5, 14);
  });

  it('scales both wheels together to the top speed, keeping the curvature', () => {
    const c = twistToWheels(0.5, 2, DEFAULT_ROBOT); // wants 0.3 and 0.7 m/s
    expect(Math.max(Math.abs(c.left), Math.abs(c.right))).toBeCloseTo(DEFAULT_ROBOT.maxWheelSpeed, 14);
    const t = wheelsToTwist(c, DEFAULT_ROBOT.wheelBase);
    expect(t.w / t.v).toBeCloseTo(2 / 0.5, 12);
  });
});

describe('differential drive: limits', () => {
  it('ramps a wheel at the acceleration limit and saturates at top speed', () => {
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

  it('limits a whole command to the acceleration limit, both wheels by the same factor', () => {
    const robot = { maxWheelAccel: 0.5 };
    const prev = { left: 0.1, right: 0.1 };
    const c = limitAcceleration({ left: 0.3, right: -0.1 }, prev, 0.2, robot); // wants +0.2 and −0.2
    expect(Math.max(Math.abs(c.left - prev.left), Math.abs(c.right - prev.right))).toBeCloseTo(0.1, 14);
    expect((c.left - prev.left) / (c.right - prev.right)).toBeCloseTo(-1, 12);
    // Within the limit it passes unchanged (a copy), braking included; with no time, nothing changes.
    const small = { left: 0.15, right: 0.05 };
    const passed = limitAcceleration(small, prev, 0.2, robot);
    expect(passed).toEqual(small);
    expect(passed).not.toBe(small);
    const brake = limitAcceleration({ left: -0.3, right: -0.3 }, { left: 0.3, right: 0.3 }, 0.2, robot);
    expect(brake.left).toBeCloseTo(0.2, 14);
    expect(brake.right).toBeCloseTo(0.2, 14);
    expect(limitAcceleration({ left: 1, right: 1 }, prev, 0, robot)).toEqual(prev);
  });

  it('clamps wheel speeds to ±top speed and turns nonsense into a stop', () => {
    expect(clampWheelSpeed(0.5, 0.3)).toBe(0.3);
    expect(clampWheelSpeed(-0.5, 0.3)).toBe(-0.3);
    expect(clampWheelSpeed(0.1, 0.3)).toBe(0.1);
    for (const bad of [NaN, Infinity, -Infinity]) expect(clampWheelSpeed(bad, 0.3)).toBe(0);
  });

  it('stops within d from the stopping speed at the acceleration limit', () => {
    for (const d of [0.05, 0.3, 1]) {
      const v0 = stoppingSpeed(d, DEFAULT_ROBOT);
      let v = v0;
      let travelled = 0;
      const dt = 1e-4;
      while (v > 0) {
        const nv = rampWheel(v, 0, 1, DEFAULT_ROBOT.maxWheelAccel, dt);
        travelled += ((v + nv) / 2) * dt;
        v = nv;
      }
      expect(travelled).toBeLessThanOrEqual(d + 1e-9);
      expect(travelled).toBeGreaterThan(d * 0.999);
    }
    expect(stoppingSpeed(0, DEFAULT_ROBOT)).toBe(0);
    expect(stoppingSpeed(-1, DEFAULT_ROBOT)).toBe(0);
  });

  it('counts the wheel travel of one microstep from the stepper geometry', () => {
    // 200 full steps × 16 microsteps per turn of a 35 mm wheel: 68.7 µm a microstep.
    expect(stepLength(DEFAULT_ROBOT)).toBeCloseTo((2 * Math.PI * 0.035) / 3200, 15);
    expect(stepLength({ wheelRadius: 0.05, stepsPerRev: 400, microsteps: 8 })).toBeCloseTo((2 * Math.PI * 0.05) / 3200, 15);
  });
});
