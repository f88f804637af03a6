/**
 * The last odometry poses of the real robot with their stamps, so a scan gets the odometry
 * at its own stamp (SerialRobot): linear between the two ODOMs around it, and carried on a
 * little past the newest one, because a turn ends between two ODOMs (every 20 ms) and
 * 20 ms of a 1.5 rad/s turn is 1.7°.
 */
import type { Pose2 } from '../core/pose.js';

/** Odometry is carried past its newest sample by at most this much [s]: older odometry has stopped coming, and a guess would be a lie. */
export const MAX_EXTRAPOLATION_S = 0.05;

export class OdometryHistory {
  /** [t, x, y, θ] per sample, a ring. */
  private readonly h: Float64Array;
  private next = 0;
  private count = 0;

  /** Keeps `capacity` samples (64: 1.3 s of ODOMs at 50 Hz). */
  constructor(capacity = 64) {
    this.h = new Float64Array(capacity * 4);
  }

  /** Appends the pose at `stamp`, or overwrites the newest sample with it. */
  record(stamp: number, pose: Pose2, replaceNewest = false): void {
    const cap = this.h.length / 4;
    if (!replaceNewest || this.count === 0) {
      this.next = (this.next + 1) % cap;
      this.count = Math.min(this.count + 1, cap);
    }
    const i = this.slot(0);
    this.h[i] = stamp;
    this.h[i + 1] = pose.x;
    this.h[i + 2] = pose.y;
    this.h[i + 3] = pose.theta;
  }

  /** Odometry at `t` [s] (`newest` when there is no history yet): see the class. */
  at(t: number, newest: Pose2): Pose2 {
    const h = this.h;
    const n = this.count;
    if (n === 0) return { ...newest };
    // Newest first: find the first sample not after t.
    for (let k = 0; k < n; k++) {
      const i = this.slot(k);
      if (h[i]! > t) continue;
      if (k === 0) {
        const j = this.slot(1);
        const ahead = Math.min(t - h[i]!, MAX_EXTRAPOLATION_S);
        return n > 1 && h[i]! > h[j]! && ahead > 0 ? this.lerp(j, i, 1 + ahead / (h[i]! - h[j]!)) : this.lerp(i, i, 0);
      }
      const j = this.slot(k - 1);
      return this.lerp(i, j, (t - h[i]!) / (h[j]! - h[i]! || 1));
    }
    const i = this.slot(n - 1);
    return { x: h[i + 1]!, y: h[i + 2]!, theta: h[i + 3]! };
  }

  /** Index of the k-th newest sample. */
  private slot(k: number): number {
    const cap = this.h.length / 4;
    return ((this.next - 1 - k + 2 * cap) % cap) * 4;
  }

  /** The pose a fraction f of the way from sample a to sample b (f > 1 goes past b), heading unwrapped. */
  private lerp(a: number, b: number, f: number): Pose2 {
    const h = this.h;
    const dth = Math.atan2(Math.sin(h[b + 3]! - h[a + 3]!), Math.cos(h[b + 3]! - h[a + 3]!));
    const th = h[a + 3]! + f * dth;
    return { x: h[a + 1]! + f * (h[b + 1]! - h[a + 1]!), y: h[a + 2]! + f * (h[b + 2]! - h[a + 2]!), theta: Math.atan2(Math.sin(th), Math.cos(th)) };
  }
}
