/**
 * The differential-drive model, one for the whole project (thesis 4.2, in REP-103 form: x
 * forward, y left, θ CCW from +x). Wheel surface speeds vl, vr [m/s], wheel base L [m]:
 *   v = (vr + vl) / 2,   ω = (vr − vl) / L,   and back: vl = v − ωL/2,  vr = v + ωL/2.
 * Poses move by the exact integral for constant wheel speeds (a circle arc), which the
 * simulator, its odometry model and SerialRobot's step counting all use. The limits are the
 * steppers': a top surface speed and an acceleration they can follow without losing steps.
 * The thesis's own Euler form lives in src/sim/kinematics.ts, to check this one against.
 */
import { wrapAngle } from './angle.js';
import type { RobotParams } from './params.js';
import type { Pose2 } from './pose.js';
import type { DriveCommand } from './types.js';

/** Body velocity: forward speed v [m/s] and turn rate w [rad/s], CCW positive. */
export interface Twist {
  v: number;
  w: number;
}

/** Body twist of a wheel command. */
export function wheelsToTwist(cmd: DriveCommand, wheelBase: number): Twist {
  return { v: (cmd.right + cmd.left) / 2, w: (cmd.right - cmd.left) / wheelBase };
}

/** Wheel speeds for twist (v [m/s], ω [rad/s]), scaled down together to the top wheel speed (keeps the curvature). */
export function twistToWheels(v: number, w: number, robot: Pick<RobotParams, 'wheelBase' | 'maxWheelSpeed'>): DriveCommand {
  let left = v - (w * robot.wheelBase) / 2;
  let right = v + (w * robot.wheelBase) / 2;
  const m = Math.max(Math.abs(left), Math.abs(right));
  if (m > robot.maxWheelSpeed) {
    const k = robot.maxWheelSpeed / m;
    left *= k;
    right *= k;
  }
  return { left, right };
}

/** Radius [m] of the circle the robot centre drives with constant wheel speeds (Infinity when straight). */
export function turnRadius(cmd: DriveCommand, wheelBase: number): number {
  if (cmd.right === cmd.left) return Infinity;
  return ((cmd.right + cmd.left) / (cmd.right - cmd.left)) * (wheelBase / 2);
}

/** Below this |Δθ| [rad] an arc is integrated as a straight line (avoids the ds/Δθ blow-up). */
const STRAIGHT_EPS = 1e-9;

/**
 * Exact pose after an arc of length ds [m] that turns by dth [rad] from `p`, into `out`
 * (may be p). Nearly straight arcs take the chord at the mid heading: second order in dth.
 */
export function integrateArc(p: Pose2, ds: number, dth: number, out: Pose2 = p): Pose2 {
  const th = p.theta;
  let x: number;
  let y: number;
  if (Math.abs(dth) < STRAIGHT_EPS) {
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

/** Exact pose after the wheels cover surface distances dl, dr [m] (not speeds) from `p`, into `out` (may be p). */
export function arcStepDistances(p: Pose2, dl: number, dr: number, wheelBase: number, out: Pose2): Pose2 {
  return integrateArc(p, (dr + dl) / 2, (dr - dl) / wheelBase, out);
}

/** Exact pose after dt [s] at constant wheel speeds left, right [m/s]. */
export function arcStep(p: Pose2, left: number, right: number, wheelBase: number, dt: number, out: Pose2 = { x: 0, y: 0, theta: 0 }): Pose2 {
  return arcStepDistances(p, left * dt, right * dt, wheelBase, out);
}

/** Wheel surface travel of one microstep [m]: one wheel turn is 2π·r over stepsPerRev·microsteps steps. */
export function stepLength(robot: Pick<RobotParams, 'wheelRadius' | 'stepsPerRev' | 'microsteps'>): number {
  return (2 * Math.PI * robot.wheelRadius) / (robot.stepsPerRev * robot.microsteps);
}

/** A wheel speed within ±maxSpeed [m/s]; a non-finite request (NaN, ±∞) is a stop. */
export function clampWheelSpeed(v: number, maxSpeed: number): number {
  return Number.isFinite(v) ? (v > maxSpeed ? maxSpeed : v < -maxSpeed ? -maxSpeed : v) : 0;
}

/**
 * Moves one wheel's `current` speed towards `target` by at most maxAccel·dt, clamped to
 * ±maxSpeed [m/s]: the steppers' own ramp (each wheel on its own, as the firmware does).
 */
export function rampWheel(current: number, target: number, maxSpeed: number, maxAccel: number, dt: number): number {
  const t = target > maxSpeed ? maxSpeed : target < -maxSpeed ? -maxSpeed : target;
  const dv = maxAccel * dt;
  if (t > current + dv) return current + dv;
  if (t < current - dv) return current - dv;
  return t;
}

/**
 * Limits the change from `prev` to `next` over dt [s] to the wheel acceleration limit,
 * scaling both wheels' changes by the same factor so the robot keeps turning the way it meant.
 */
export function limitAcceleration(next: DriveCommand, prev: DriveCommand, dt: number, robot: Pick<RobotParams, 'maxWheelAccel'>): DriveCommand {
  const dl = next.left - prev.left;
  const dr = next.right - prev.right;
  const m = Math.max(Math.abs(dl), Math.abs(dr));
  const lim = robot.maxWheelAccel * Math.max(0, dt);
  if (m <= lim || m === 0) return { left: next.left, right: next.right };
  const k = lim / m;
  return { left: prev.left + dl * k, right: prev.right + dr * k };
}

/** Largest speed [m/s] from which the wheels stop within d [m] at the acceleration limit. */
export function stoppingSpeed(d: number, robot: Pick<RobotParams, 'maxWheelAccel'>): number {
  return d <= 0 ? 0 : Math.sqrt(2 * robot.maxWheelAccel * d);
}
