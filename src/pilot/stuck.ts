/**
 * Stuck detection: the robot is stuck when, while the planner asks it to move, it has not
 * moved more than `minProgress` from where it was `window` seconds ago and has not got
 * closer to the goal. The Pilot then asks the planner to replan (reset); after
 * `maxRecoveries` stuck windows in a row it gives up with a reason.
 */
import type { Point2 } from '../core/pose.js';

export interface StuckOptions {
  /** Seconds without progress that count as stuck [s]. */
  window: number;
  /** Displacement or goal-distance gain that counts as progress [m]. */
  minProgress: number;
  /** Replans tried before giving up. */
  maxRecoveries: number;
}

export const DEFAULT_STUCK: Readonly<StuckOptions> = Object.freeze({
  // Longer than the grid planner's 3 s look-around and a 180° turn on the spot at 0.8 rad/s.
  window: 10,
  minProgress: 0.15,
  maxRecoveries: 2,
});

export type StuckVerdict = { kind: 'ok' } | { kind: 'replan'; count: number } | { kind: 'give-up'; why: string };

export class StuckDetector {
  private anchor: Point2 | null = null;
  private anchorTime = 0;
  private anchorGoalDist = Infinity;
  private recoveries = 0;

  constructor(readonly options: StuckOptions = DEFAULT_STUCK) {}

  reset(): void {
    this.anchor = null;
    this.recoveries = 0;
  }

  update(time: number, position: Point2, goalDistance: number): StuckVerdict {
    const o = this.options;
    if (!this.anchor) {
      this.setAnchor(time, position, goalDistance);
      return { kind: 'ok' };
    }
    const moved = Math.hypot(position.x - this.anchor.x, position.y - this.anchor.y);
    if (moved >= o.minProgress || this.anchorGoalDist - goalDistance >= o.minProgress) {
      this.recoveries = 0;
      this.setAnchor(time, position, goalDistance);
      return { kind: 'ok' };
    }
    if (time - this.anchorTime < o.window) return { kind: 'ok' };
    this.setAnchor(time, position, goalDistance);
    if (this.recoveries >= o.maxRecoveries) {
      return {
        kind: 'give-up',
        why: `stuck: no progress at (${position.x.toFixed(2)}, ${position.y.toFixed(2)}) for ${o.window} s after ${this.recoveries} replans`,
      };
    }
    this.recoveries++;
    return { kind: 'replan', count: this.recoveries };
  }

  private setAnchor(time: number, p: Point2, gd: number): void {
    this.anchor = { x: p.x, y: p.y };
    this.anchorTime = time;
    this.anchorGoalDist = gd;
  }
}
