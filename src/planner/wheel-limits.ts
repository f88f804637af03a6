/**
 * From a body twist (v, ω) to wheel surface speeds within the steppers' limits
 * (thesis 4.2 inverted: v_r = v + ωL/2, v_l = v − ωL/2, in REP-103 form).
 */
import type { RobotParams } from '../core/params.js';
import type { DriveCommand } from '../core/types.js';

/** Wheel speeds for twist (v [m/s], ω [rad/s]), scaled down together to the top wheel speed (keeps the curvature). */
export function twistToWheels(v: number, w: number, robot: RobotParams): DriveCommand {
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

/** Body twist of a wheel command. */
export function wheelsToTwist(cmd: DriveCommand, robot: RobotParams): { v: number; w: number } {
  return { v: (cmd.left + cmd.right) / 2, w: (cmd.right - cmd.left) / robot.wheelBase };
}

/**
 * Limits the change from `prev` to `next` over dt [s] to the wheel acceleration limit,
 * scaling both wheels' changes by the same factor so the robot keeps turning the way it meant.
 */
export function limitAcceleration(next: DriveCommand, prev: DriveCommand, dt: number, robot: RobotParams): DriveCommand {
  const dl = next.left - prev.left;
  const dr = next.right - prev.right;
  const m = Math.max(Math.abs(dl), Math.abs(dr));
  const lim = robot.maxWheelAccel * Math.max(0, dt);
  if (m <= lim || m === 0) return { left: next.left, right: next.right };
  const k = lim / m;
  return { left: prev.left + dl * k, right: prev.right + dr * k };
}

/** Largest speed [m/s] from which the wheels stop within d [m] at the acceleration limit. */
export function stoppingSpeed(d: number, robot: RobotParams): number {
  return d <= 0 ? 0 : Math.sqrt(2 * robot.maxWheelAccel * d);
}
