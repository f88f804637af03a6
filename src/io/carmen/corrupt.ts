import { wrapAngle } from '../../core/angle.js';
import { compose, inverse, type Pose2 } from '../../core/pose.js';
import type { Rng } from '../../core/rng.js';
import type { CarmenRecord } from './types.js';

/**
 * Turns a corrected log (laser poses = reference trajectory) into one with drifting odometry
 * like a real robot's, keeping the reference as TRUEPOS lines.
 *
 * Motion model: each increment between consecutive front-laser poses is split into
 * rotate δrot1, translate δtrans, rotate δrot2 (Thrun, Burgard, Fox, Probabilistic Robotics
 * §5.4, sample_motion_model_odometry), and each part gets zero-mean Gaussian noise:
 *   σ_rot  = rot   · (|δrot| [rad] + δtrans [m])     → rad      (rot:   rad per rad turned and per m driven)
 *   σ_trans = trans · (δtrans [m] + |δrot1|+|δrot2| [rad]) → m  (trans: m per m driven and per rad turned)
 * then a systematic bias like a mis-calibrated robot: translations are scaled by (1 + biasRadius)
 * (wrong wheel radius) and rotations by (1 + biasBase) (wrong wheel base). The drift accumulates:
 * the corrupted pose is the previous corrupted pose composed with the noisy increment.
 *
 * Other pose-bearing lines (ODOM, RLASER, the robot pose of ROBOTLASER1) get the same drift as
 * the front laser, interpolated in time between the two surrounding scans, so a log stays
 * self-consistent. Lines before the first scan keep their poses (the drift starts at zero).
 */

export interface CorruptOptions {
  /** Translation noise: σ [m] per m driven (and per rad turned). */
  trans: number;
  /** Rotation noise: σ [rad] per rad turned (and per m driven). */
  rot: number;
  /** Relative error of the wheel radius: every translation is scaled by 1 + biasRadius. */
  biasRadius: number;
  /** Relative error of the wheel base: every rotation is scaled by 1 + biasBase. */
  biasBase: number;
}

/**
 * Drift of a cheap robot over a few hundred metres: about 5 % noise on each motion and a few
 * percent calibration bias, enough that odometry alone visibly fails to close a loop.
 */
export const DEFAULT_CORRUPT: Readonly<CorruptOptions> = Object.freeze({ trans: 0.05, rot: 0.05, biasRadius: 0.02, biasBase: 0.03 });

type Drift = Pose2; // corrupted = drift ⊕ true (a transform of the world frame)

type FrontLaser = Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' | 'ROBOTLASER1' }>;

function isFrontLaser(r: CarmenRecord): r is FrontLaser {
  return r.type === 'FLASER' || r.type === 'ROBOTLASER1';
}

function stampOf(r: CarmenRecord): number | undefined {
  return 'stamp' in r ? r.stamp : undefined;
}

function lerpDrift(a: Drift, b: Drift, t: number): Drift {
  return { x: a.x + (b.x - a.x) * t, y: a.y + (b.y - a.y) * t, theta: wrapAngle(a.theta + wrapAngle(b.theta - a.theta) * t) };
}

/** Noisy, biased version of the motion from a to b (both true poses). */
export function corruptIncrement(a: Pose2, b: Pose2, o: CorruptOptions, rng: Rng): Pose2 {
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  let trans = Math.hypot(dx, dy);
  let rot1 = trans < 1e-9 ? 0 : wrapAngle(Math.atan2(dy, dx) - a.theta);
  // Driving backwards: a small backward step would otherwise read as a half turn.
  if (Math.abs(rot1) > Math.PI / 2) {
    rot1 = wrapAngle(rot1 - Math.PI);
    trans = -trans;
  }
  const rot2 = wrapAngle(b.theta - a.theta - rot1);
  const at = Math.abs(trans);
  const n1 = (rot1 + rng.gaussian(0, o.rot * (Math.abs(rot1) + at))) * (1 + o.biasBase);
  const nt = (trans + rng.gaussian(0, o.trans * (at + Math.abs(rot1) + Math.abs(rot2)))) * (1 + o.biasRadius);
  const n2 = (rot2 + rng.gaussian(0, o.rot * (Math.abs(rot2) + at))) * (1 + o.biasBase);
  return { x: nt * Math.cos(n1), y: nt * Math.sin(n1), theta: wrapAngle(n1 + n2) };
}

export class OdometryCorrupter {
  private readonly o: CorruptOptions;
  private lastTrue: Pose2 | null = null;
  private lastCorrupt: Pose2 | null = null;
  private lastDrift: Drift = { x: 0, y: 0, theta: 0 };
  private lastStamp = -Infinity;
  /** Lines after the last scan, waiting for the next one to interpolate their drift. */
  private pending: CarmenRecord[] = [];
  scans = 0;

  constructor(
    private readonly rng: Rng,
    options: Partial<CorruptOptions> = {},
  ) {
    this.o = { ...DEFAULT_CORRUPT, ...options };
  }

  /** Feeds one input record; returns the records ready to write, in order. */
  push(rec: CarmenRecord): CarmenRecord[] {
    if (rec.type === 'TRUEPOS') throw new Error('the log already has TRUEPOS lines: it is corrupted already');
    if (!isFrontLaser(rec)) {
      if (this.lastTrue === null) return [this.applyDrift(rec, this.lastDrift)];
      this.pending.push(rec);
      return [];
    }
    const truth = rec.laserPose;
    const corrupt = this.lastTrue === null ? { ...truth } : compose(this.lastCorrupt!, corruptIncrement(this.lastTrue, truth, this.o, this.rng));
    const drift = compose(corrupt, inverse(truth));
    const out = this.flushPending(drift, rec.stamp);
    this.lastTrue = { ...truth };
    this.lastCorrupt = corrupt;
    this.lastDrift = drift;
    this.lastStamp = rec.stamp;
    this.scans++;
    if (rec.type === 'ROBOTLASER1') out.push({ ...rec, laserPose: corrupt, robotPose: compose(drift, rec.robotPose) });
    else out.push({ ...rec, laserPose: corrupt, odomPose: compose(drift, rec.odomPose) });
    out.push({ type: 'TRUEPOS', truePose: { ...truth }, odomPose: corrupt, stamp: rec.stamp, host: rec.host, loggerStamp: rec.loggerStamp });
    return out;
  }

  /** Records still held at the end of the input (they keep the last scan's drift). */
  finish(): CarmenRecord[] {
    const out = this.pending.map((r) => this.applyDrift(r, this.lastDrift));
    this.pending = [];
    return out;
  }

  private flushPending(next: Drift, nextStamp: number): CarmenRecord[] {
    const out: CarmenRecord[] = [];
    for (const r of this.pending) {
      const s = stampOf(r);
      const span = nextStamp - this.lastStamp;
      const t = s === undefined || !(span > 0) ? 0 : Math.min(1, Math.max(0, (s - this.lastStamp) / span));
      out.push(this.applyDrift(r, lerpDrift(this.lastDrift, next, t)));
    }
    this.pending = [];
    return out;
  }

  private applyDrift(r: CarmenRecord, d: Drift): CarmenRecord {
    switch (r.type) {
      case 'ODOM':
        return { ...r, pose: compose(d, r.pose) };
      case 'RLASER':
        return { ...r, laserPose: compose(d, r.laserPose), odomPose: compose(d, r.odomPose) };
      default:
        return r;
    }
  }
}
