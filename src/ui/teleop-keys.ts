import type { DriveCommand } from '../core/types.js';

export const TELEOP_KEYS = new Set(['w', 'a', 's', 'd', 'W', 'A', 'S', 'D', 'ArrowUp', 'ArrowDown', 'ArrowLeft', 'ArrowRight']);

/** Teleop turns at this fraction of top speed, so turning in place stays controllable. */
export const TELEOP_TURN_FRACTION = 0.5;

/** Wheel speeds [m/s] for the set of held keys (forward/back plus turn, like a game pad). */
export function teleopCommand(held: ReadonlySet<string>, maxWheelSpeed: number): DriveCommand {
  const has = (...ks: string[]): boolean => ks.some((k) => held.has(k));
  const fwd = (has('w', 'W', 'ArrowUp') ? 1 : 0) - (has('s', 'S', 'ArrowDown') ? 1 : 0);
  const turn = (has('a', 'A', 'ArrowLeft') ? 1 : 0) - (has('d', 'D', 'ArrowRight') ? 1 : 0);
  const v = fwd * maxWheelSpeed * (turn !== 0 ? 0.6 : 1);
  const w = turn * maxWheelSpeed * TELEOP_TURN_FRACTION;
  const clamp = (x: number): number => Math.max(-maxWheelSpeed, Math.min(maxWheelSpeed, x));
  return { left: clamp(v - w), right: clamp(v + w) };
}
