import { wrapAngle } from './angle.js';

/** A point in the plane [m]. */
export interface Point2 {
  x: number;
  y: number;
}

/** A planar pose: position [m] and heading [rad, CCW from +x] (REP-103). */
export interface Pose2 {
  x: number;
  y: number;
  theta: number;
}

export const IDENTITY_POSE: Readonly<Pose2> = Object.freeze({ x: 0, y: 0, theta: 0 });

export function pose(x = 0, y = 0, theta = 0): Pose2 {
  return { x, y, theta };
}

/** a ⊕ b: the pose b, given in a's frame, expressed in a's parent frame. */
export function compose(a: Pose2, b: Pose2): Pose2 {
  const c = Math.cos(a.theta);
  const s = Math.sin(a.theta);
  return {
    x: a.x + c * b.x - s * b.y,
    y: a.y + s * b.x + c * b.y,
    theta: wrapAngle(a.theta + b.theta),
  };
}

/** ⊖a: the inverse transform, so that compose(a, inverse(a)) is the identity. */
export function inverse(a: Pose2): Pose2 {
  const c = Math.cos(a.theta);
  const s = Math.sin(a.theta);
  return {
    x: -c * a.x - s * a.y,
    y: s * a.x - c * a.y,
    theta: wrapAngle(-a.theta),
  };
}

/** The motion from a to b expressed in a's frame: ⊖a ⊕ b. */
export function between(a: Pose2, b: Pose2): Pose2 {
  const c = Math.cos(a.theta);
  const s = Math.sin(a.theta);
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  return { x: c * dx + s * dy, y: -s * dx + c * dy, theta: wrapAngle(b.theta - a.theta) };
}

/** Transforms a point from the pose's frame into its parent frame (thesis 4.1.2, matrix T). */
export function transformPoint(p: Pose2, q: Point2): Point2 {
  const c = Math.cos(p.theta);
  const s = Math.sin(p.theta);
  return { x: p.x + c * q.x - s * q.y, y: p.y + s * q.x + c * q.y };
}

/** Transforms a point from the parent frame into the pose's frame. */
export function inverseTransformPoint(p: Pose2, q: Point2): Point2 {
  const c = Math.cos(p.theta);
  const s = Math.sin(p.theta);
  const dx = q.x - p.x;
  const dy = q.y - p.y;
  return { x: c * dx + s * dy, y: -s * dx + c * dy };
}

/**
 * Transforms packed points [x0, y0, x1, y1, ...] in place (or into `out`) from the pose's
 * frame to the parent frame. Hot loops use this instead of allocating Point2 per beam.
 */
export function transformPointsInPlace<T extends Float64Array | Float32Array>(p: Pose2, xy: T, out: T = xy): T {
  const c = Math.cos(p.theta);
  const s = Math.sin(p.theta);
  for (let i = 0; i + 1 < xy.length; i += 2) {
    const x = xy[i]!;
    const y = xy[i + 1]!;
    out[i] = p.x + c * x - s * y;
    out[i + 1] = p.y + s * x + c * y;
  }
  return out;
}

export function distance(a: Point2, b: Point2): number {
  return Math.hypot(a.x - b.x, a.y - b.y);
}
