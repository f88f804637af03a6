import { angleDiff, radToDeg } from '../core/angle.js';
import { between, type Pose2 } from '../core/pose.js';

/**
 * Relative-motion error of Kümmerle et al. 2009 ("On measuring the accuracy of SLAM
 * algorithms", Auton. Robots 27(4)). For a set of relations (i, j), compare the estimated motion
 * δ_ij = x_i ⊖ x_j... written here as between(x_i, x_j) (the motion from i to j in i's frame) with
 * the true one. Per relation the translation error is the norm of the difference of the two
 * relative translations [m] and the rotation error is the absolute wrapped difference of the two
 * relative rotations [deg], as the paper's metricEvaluator tool reports them. Because only
 * relative motions are compared, a trajectory and any rigidly moved copy score the same.
 */

export interface Stat {
  mean: number;
  std: number;
}

export interface RelativeError {
  trans: Stat;
  /** Degrees. */
  rot: Stat;
  /** Number of relations scored. */
  count: number;
}

export interface RelativeErrorOptions {
  /** Revisit relations: minimum index gap between the two scans. */
  minIndexGap: number;
  /** Revisit relations: maximum distance [m] between the two true poses. */
  maxDistanceM: number;
}

/** 100 scans apart and within 2 m: the robot came back to a place it had left. */
export const DEFAULT_RELATIVE_ERROR: Readonly<RelativeErrorOptions> = Object.freeze({ minIndexGap: 100, maxDistanceM: 2 });

/** Streaming mean and population standard deviation (Welford). */
class Welford {
  n = 0;
  private m = 0;
  private s = 0;
  add(v: number): void {
    this.n++;
    const d = v - this.m;
    this.m += d / this.n;
    this.s += d * (v - this.m);
  }
  stat(): Stat {
    return this.n === 0 ? { mean: NaN, std: NaN } : { mean: this.m, std: Math.sqrt(this.s / this.n) };
  }
}

function check(est: readonly Pose2[], truth: readonly Pose2[]): void {
  if (est.length !== truth.length) throw new Error(`estimate has ${est.length} poses, truth has ${truth.length}`);
}

/** Error of one relation: translation [m] and absolute rotation [rad]. */
export function relationError(estI: Pose2, estJ: Pose2, trueI: Pose2, trueJ: Pose2): { trans: number; rot: number } {
  const de = between(estI, estJ);
  const dt = between(trueI, trueJ);
  return { trans: Math.hypot(de.x - dt.x, de.y - dt.y), rot: Math.abs(angleDiff(de.theta, dt.theta)) };
}

/** Scores the given relations [i, j] (indices into both trajectories). */
export function relativeError(est: readonly Pose2[], truth: readonly Pose2[], pairs: Iterable<readonly [number, number]>): RelativeError {
  check(est, truth);
  const t = new Welford();
  const r = new Welford();
  for (const [i, j] of pairs) {
    const e = relationError(est[i]!, est[j]!, truth[i]!, truth[j]!);
    t.add(e.trans);
    r.add(radToDeg(e.rot));
  }
  return { trans: t.stat(), rot: r.stat(), count: t.n };
}

/** Consecutive scans (i, i+1). */
export function* localPairs(n: number): Generator<[number, number]> {
  for (let i = 0; i + 1 < n; i++) yield [i, i + 1];
}

/** Pairs at least minIndexGap scans apart whose true positions are within maxDistanceM. */
export function* revisitPairs(truth: readonly Pose2[], options: Partial<RelativeErrorOptions> = {}): Generator<[number, number]> {
  const o = { ...DEFAULT_RELATIVE_ERROR, ...options };
  const n = truth.length;
  const xs = new Float64Array(n);
  const ys = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    xs[i] = truth[i]!.x;
    ys[i] = truth[i]!.y;
  }
  const d2 = o.maxDistanceM * o.maxDistanceM;
  for (let i = 0; i < n; i++) {
    for (let j = i + o.minIndexGap; j < n; j++) {
      const dx = xs[j]! - xs[i]!;
      const dy = ys[j]! - ys[i]!;
      if (dx * dx + dy * dy <= d2) yield [i, j];
    }
  }
}

export function localError(est: readonly Pose2[], truth: readonly Pose2[]): RelativeError {
  return relativeError(est, truth, localPairs(truth.length));
}

export function revisitError(est: readonly Pose2[], truth: readonly Pose2[], options: Partial<RelativeErrorOptions> = {}): RelativeError {
  return relativeError(est, truth, revisitPairs(truth, options));
}
