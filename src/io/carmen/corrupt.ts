import { wrapAngle } from '../../core/angle.js';
import { between, compose, inverse, type Pose2 } from '../../core/pose.js';
import type { Rng } from '../../core/rng.js';
import type { CarmenRecord } from './types.js';

/**
 * Turns a corrected log (laser poses = reference trajectory) into one with drifting odometry
 * like a real robot's, keeping the reference as TRUEPOS lines.
 *
 * Motion model: each increment between consecutive front-laser poses (in the earlier pose's
 * frame: distance d [m] along the direction of travel, turn Δθ [rad]) gets zero-mean Gaussian
 * noise and a systematic bias, like a mis-calibrated differential drive:
 *   distance  d' = (d + N(0, trans·(d + 0.1 m/rad·|Δθ|))) · (1 + biasRadius)   (trans: m per m)
 *   turn     Δθ' = Δθ · (1 + biasBase) + N(0, rot·(|Δθ| + d))                  (rot: rad per rad and per m)
 * and the direction of travel turns by half the heading error (the robot turned while driving).
 * biasRadius is the relative wheel-radius error, biasBase the relative wheel-base error. The
 * drift accumulates: the corrupted pose is the previous corrupted pose composed with the noisy
 * increment. (A rotate–translate–rotate split, as in Probabilistic Robotics' odometry model,
 * turns the jitter of a robot standing still into half turns; this form doesn't.)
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

/** Noisy, biased version of the motion from a to b (both true poses), in a's frame. */
export function corruptIncrement(a: Pose2, b: Pose2, o: CorruptOptions, rng: Rng): Pose2 {
  const d = between(a, b);
  const dist = Math.hypot(d.x, d.y);
  const turn = d.theta;
  const eTheta = rng.gaussian(0, o.rot * (Math.abs(turn) + dist));
  const eDist = rng.gaussian(0, o.trans * (dist + Math.abs(turn) * MIN_TURN_LEVER_M));
  const scale = dist > 0 ? ((dist + eDist) * (1 + o.biasRadius)) / dist : 0;
  const turnOut = turn * (1 + o.biasBase) + eTheta;
  // The robot drove while turning: the direction of travel carries half the heading error.
  const tilt = (turnOut - turn) / 2;
  const c = Math.cos(tilt), s = Math.sin(tilt);
  const x = scale * d.x, y = scale * d.y;
  return { x: c * x - s * y, y: s * x + c * y, theta: wrapAngle(turnOut) };
}

/**
 * Turning adds to the distance error as if driving this far per radian [m]. On the spot there is
 * no direction of travel to slip along, so a pure turn gets heading noise only.
 */
const MIN_TURN_LEVER_M = 0.1;

/**
 * What a faulty robot does to each scan's report after the drift (src/sim/odometry-faults.ts's
 * injector fits): it may change the stamp, the odometry and the ranges, or lose the scan (null).
 */
export interface LaserReportFilter {
  next(report: { stamp: number; odom: Pose2; ranges: Float32Array }): { stamp: number; odom: Pose2; ranges: Float32Array } | null;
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
  /** Scans the filter lost (not written, nor their TRUEPOS). */
  dropped = 0;

  constructor(
    private readonly rng: Rng,
    options: Partial<CorruptOptions> = {},
    private readonly filter?: LaserReportFilter,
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
    this.lastTrue = { ...truth };
    this.lastCorrupt = corrupt;
    let reported = corrupt;
    let stamp = rec.stamp;
    let ranges = rec.ranges;
    if (this.filter) {
      const f = this.filter.next({ stamp, odom: corrupt, ranges });
      if (!f) {
        // Lost: nothing is written; lines waiting for a scan wait for the next one.
        this.dropped++;
        return [];
      }
      ({ odom: reported, stamp, ranges } = f);
    }
    const drift = compose(reported, inverse(truth));
    const out = this.flushPending(drift, stamp);
    this.lastDrift = drift;
    this.lastStamp = stamp;
    this.scans++;
    if (rec.type === 'ROBOTLASER1') out.push({ ...rec, stamp, ranges, laserPose: reported, robotPose: compose(drift, rec.robotPose) });
    else out.push({ ...rec, stamp, ranges, laserPose: reported, odomPose: compose(drift, rec.odomPose) });
    out.push({ type: 'TRUEPOS', truePose: { ...truth }, odomPose: reported, stamp, host: rec.host, loggerStamp: rec.loggerStamp });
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
      // span is infinite when the filter lost every scan before this one (lastStamp is still -∞).
      const t = s === undefined || !(span > 0) || span === Infinity ? 0 : Math.min(1, Math.max(0, (s - this.lastStamp) / span));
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
