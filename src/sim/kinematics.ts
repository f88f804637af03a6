/**
 * Differential-drive kinematics (thesis 4.2) in REP-103 form: x forward, y left, θ CCW from
 * +x. Wheel surface speeds vl, vr [m/s], wheel base L [m]:
 *   v = (vr + vl) / 2,   ω = (vr − vl) / L.
 *
 * The thesis writes the same model with the robot's forward axis as its y axis, i.e. its
 * heading θ_t is ours minus π/2, and integrates with an Euler step that uses the heading
 * after the rotation:
 *   θ_{k+1} = θ_k + ω Δt,  x_{k+1} = x_k + v cos(θ_{k+1} + π/2) Δt,  y_{k+1} = y_k + v sin(θ_{k+1} + π/2) Δt.
 * `thesisStep` keeps that form verbatim; `eulerStep` is the same equation in our frame
 * (θ = θ_t + π/2). The simulator uses `arcStep`, the exact integral for constant wheel
 * speeds over Δt (the robot moves on a circle arc), which both Euler forms approach as
 * Δt → 0.
 */
import type { Pose2 } from '../core/pose.js';
import { wrapAngle } from '../core/angle.js';

/** Linear [m/s] and angular [rad/s] body velocity from wheel surface speeds [m/s]. */
export function bodyVelocity(left: number, right: number, wheelBase: number): { v: number; w: number } {
  return { v: (right + left) / 2, w: (right - left) / wheelBase };
}

/** Radius [m] of the circle the robot centre drives with constant wheel speeds (Infinity when straight). */
export function turnRadius(left: number, right: number, wheelBase: number): number {
  if (right === left) return Infinity;
  return ((right + left) / (right - left)) * (wheelBase / 2);
}

/** Below this |Δθ| [rad] the arc is integrated as a straight line (avoids v/ω blow-up). */
const STRAIGHT_EPS = 1e-9;

/**
 * Exact pose after driving wheel arc lengths dl, dr [m] (distances, not speeds) from
 * `p`, into `out` (may be p). REP-103 frame.
 */
export function arcStepDistances(p: Pose2, dl: number, dr: number, wheelBase: number, out: Pose2): Pose2 {
  const ds = (dr + dl) / 2;
  const dth = (dr - dl) / wheelBase;
  const th = p.theta;
  let x: number;
  let y: number;
  if (Math.abs(dth) < STRAIGHT_EPS) {
    // Second-order in dth so nearly straight arcs stay accurate.
    const mid = th + dth / 2;
    x = p.x + ds * Math.cos(mid);
    y = p.y + ds * Math.sin(mid);
  } else {
    const r = ds / dth;
    x = p.x + r * (Math.sin(th + dth) - Math.sin(th));
    y = p.y - r * (Math.cos(th + dth) - Math.cos(th));
  }
  out.x = x;
  out.y = y;
  out.theta = wrapAngle(th + dth);
  return out;
}

/** Exact pose after dt [s] at constant wheel speeds left, right [m/s] (REP-103). */
export function arcStep(p: Pose2, left: number, right: number, wheelBase: number, dt: number, out: Pose2 = { x: 0, y: 0, theta: 0 }): Pose2 {
  return arcStepDistances(p, left * dt, right * dt, wheelBase, out);
}

/** The thesis 4.2 Euler step in our frame (REP-103: θ = θ_thesis + π/2). */
export function eulerStep(p: Pose2, left: number, right: number, wheelBase: number, dt: number): Pose2 {
  const { v, w } = bodyVelocity(left, right, wheelBase);
  const th = p.theta + w * dt;
  return { x: p.x + v * Math.cos(th) * dt, y: p.y + v * Math.sin(th) * dt, theta: wrapAngle(th) };
}

/**
 * Thesis 4.2 verbatim, in the thesis's own frame: `theta` is the heading of the robot's x
 * axis, forward is its y axis (θ + π/2). Right wheel speed vd, left vi [m/s], wheel
 * distance L [m]. Kept to check our REP-103 form against it; never used by the simulator.
 */
export function thesisStep(p: Pose2, vi: number, vd: number, L: number, dt: number): Pose2 {
  const v = (vd + vi) / 2;
  const w = (vd - vi) / L;
  const theta = p.theta + w * dt;
  return {
    x: p.x + v * Math.cos(theta + Math.PI / 2) * dt,
    y: p.y + v * Math.sin(theta + Math.PI / 2) * dt,
    theta,
  };
}

/** Thesis frame → REP-103 frame: forward was the thesis's +y, so our heading is θ_t + π/2. */
export function fromThesisFrame(p: Pose2): Pose2 {
  return { x: p.x, y: p.y, theta: wrapAngle(p.theta + Math.PI / 2) };
}

/** REP-103 frame → thesis frame. */
export function toThesisFrame(p: Pose2): Pose2 {
  return { x: p.x, y: p.y, theta: wrapAngle(p.theta - Math.PI / 2) };
}

/**
 * Moves `current` wheel speed towards `target` by at most maxAccel·dt, clamped to
 * ±maxSpeed [m/s]. The steppers' ramp: they stall if accelerated harder.
 */
export function rampWheel(current: number, target: number, maxSpeed: number, maxAccel: number, dt: number): number {
  const t = target > maxSpeed ? maxSpeed : target < -maxSpeed ? -maxSpeed : target;
  const dv = maxAccel * dt;
  if (t > current + dv) return current + dv;
  if (t < current - dv) return current - dv;
  return t;
}
