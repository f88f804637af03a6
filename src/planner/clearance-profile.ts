/**
 * The clearance along a planned path, sampled by arc length, and the follower's speed for it:
 * slow where the path passes close to something (a narrow doorway, a gap between chairs), so
 * that the follower's tracking error stays a small share of the room left and the safety
 * layer can stop within it; full speed where there is room.
 */
import type { Point2 } from '../core/pose.js';
import type { CostMap } from './inflation.js';

export class ClearanceProfile {
  /** Arc length [m] and clearance [m] of each sample. */
  private readonly s: number[] = [];
  private readonly c: number[] = [];
  readonly length: number;

  constructor(cm: CostMap, path: readonly Point2[]) {
    const g = cm.grid;
    const step = g.resolution * 0.5;
    let s0 = 0;
    for (let k = 1; k < path.length; k++) {
      const a = path[k - 1]!;
      const b = path[k]!;
      const L = Math.hypot(b.x - a.x, b.y - a.y);
      const n = Math.max(1, Math.ceil(L / step));
      for (let j = k === 1 ? 0 : 1; j <= n; j++) {
        const u = j / n;
        const cx = Math.floor((a.x + (b.x - a.x) * u - g.originX) / g.resolution);
        const cy = Math.floor((a.y + (b.y - a.y) * u - g.originY) / g.resolution);
        const inside = cx >= 0 && cy >= 0 && cx < g.width && cy < g.height;
        this.s.push(s0 + L * u);
        this.c.push(inside ? cm.clearance[cy * g.width + cx]! : Infinity);
      }
      s0 += L;
    }
    this.length = s0;
  }

  /** The smallest clearance between arc lengths `from` and `to` [m]. */
  min(from: number, to: number): number {
    let m = Infinity;
    // Samples are in arc-length order: a binary search for the first one at or after `from`.
    let lo = 0;
    let hi = this.s.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.s[mid]! < from) lo = mid + 1;
      else hi = mid;
    }
    for (let k = lo; k < this.s.length && this.s[k]! <= to; k++) m = Math.min(m, this.c[k]!);
    return m;
  }
}

export interface NarrowSpeedOptions {
  /** The clearance the robot needs: body radius + the safety layer's margin [m]. */
  needed: number;
  /** Top speed [m/s], and the speed where the room left is `slackLow` or less. */
  vTop: number;
  vLow: number;
  /** Room left beyond `needed` [m] at which the speed starts to fall (slackHigh) and bottoms out (slackLow). */
  slackHigh: number;
  slackLow: number;
}

/** The follower's top speed for a passage of clearance `c` [m]: linear in the room left, between vLow and vTop. */
export function narrowSpeed(c: number, o: NarrowSpeedOptions): number {
  const slack = c - o.needed;
  if (slack >= o.slackHigh) return o.vTop;
  if (slack <= o.slackLow) return o.vLow;
  return o.vLow + ((o.vTop - o.vLow) * (slack - o.slackLow)) / (o.slackHigh - o.slackLow);
}
