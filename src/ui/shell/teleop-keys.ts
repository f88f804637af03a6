import type { DriveCommand } from '../../core/types.js';

export const TELEOP_KEYS = new Set(['w', 'a', 's', 'd', 'W', 'A', 'S', 'D', 'ArrowUp', 'ArrowDown', 'ArrowLeft', 'ArrowRight']);

/** Teleop turns at this fraction of top speed, so turning in place stays controllable. */
export const TELEOP_TURN_FRACTION = 0.5;
/** Forward speed while also turning, as a fraction of top speed: the arc stays tight enough to steer. */
export const TELEOP_ARC_FRACTION = 0.6;

/** Wheel speeds [m/s] for the set of held keys (forward/back plus turn, like a game pad). */
export function teleopCommand(held: ReadonlySet<string>, maxWheelSpeed: number): DriveCommand {
  const has = (...ks: string[]): boolean => ks.some((k) => held.has(k));
  const fwd = (has('w', 'W', 'ArrowUp') ? 1 : 0) - (has('s', 'S', 'ArrowDown') ? 1 : 0);
  const turn = (has('a', 'A', 'ArrowLeft') ? 1 : 0) - (has('d', 'D', 'ArrowRight') ? 1 : 0);
  const v = fwd * maxWheelSpeed * (turn !== 0 ? TELEOP_ARC_FRACTION : 1);
  const w = turn * maxWheelSpeed * TELEOP_TURN_FRACTION;
  const clamp = (x: number): number => Math.max(-maxWheelSpeed, Math.min(maxWheelSpeed, x));
  return { left: clamp(v - w), right: clamp(v + w) };
}

/**
 * The driving keys held down, and the command each change asks for. Key repeat (a key already
 * held) asks for nothing new; letting go of the last one hands control back to the planner.
 */
export class HeldKeys {
  private readonly held = new Set<string>();

  /** A driving key went down: the new command, or undefined when it was already held. */
  press(key: string, maxWheelSpeed: number): DriveCommand | undefined {
    if (this.held.has(key)) return undefined;
    this.held.add(key);
    return teleopCommand(this.held, maxWheelSpeed);
  }

  /** A key went up: the command for the keys still held, null to hand back, undefined if it was not held. */
  release(key: string, maxWheelSpeed: number): DriveCommand | null | undefined {
    if (!this.held.delete(key)) return undefined;
    return this.held.size ? teleopCommand(this.held, maxWheelSpeed) : null;
  }

  /** Every key let go at once (the page lost focus, so no key-up will come): true if any was held. */
  releaseAll(): boolean {
    const any = this.held.size > 0;
    this.held.clear();
    return any;
  }
}
