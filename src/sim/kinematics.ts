/**
 * The thesis's kinematics (4.2) as it wrote them, kept to check the project's drive model
 * (src/core/drive.ts) against. The thesis takes the robot's forward axis as its y axis,
 * i.e. its heading θ_t is ours minus π/2, and integrates with an Euler step that uses the
 * heading after the rotation:
 *   θ_{k+1} = θ_k + ω Δt,  x_{k+1} = x_k + v cos(θ_{k+1} + π/2) Δt,  y_{k+1} = y_k + v sin(θ_{k+1} + π/2) Δt.
 * `thesisStep` keeps that form verbatim; `eulerStep` is the same equation in our frame
 * (θ = θ_t + π/2). Both approach core's exact arc as Δt → 0; the simulator never uses them.
 */
import { wrapAngle } from '../core/angle.js';
import { wheelsToTwist } from '../core/drive.js';
import type { Pose2 } from '../core/pose.js';

/** The thesis 4.2 Euler step in our frame (REP-103: θ = θ_thesis + π/2). */
export function eulerStep(p: Pose2, left: number, right: number, wheelBase: number, dt: number): Pose2 {
  const { v, w } = wheelsToTwist({ left, right }, wheelBase);
  const th = p.theta + w * dt;
  return { x: p.x + v * Math.cos(th) * dt, y: p.y + v * Math.sin(th) * dt, theta: wrapAngle(th) };
}

/**
 * Thesis 4.2 verbatim, in the thesis's own frame: `theta` is the heading of the robot's x
 * axis, forward is its y axis (θ + π/2). Right wheel speed vd, left vi [m/s], wheel
 * distance L [m].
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
