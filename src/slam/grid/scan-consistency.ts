/**
 * Whether a match's motion agrees with the previous scan on free space. When the odometry did not
 * measure a step (frozen, a catch-up, a guess), several hypotheses can match the submap alike: in
 * a corridor a scan taken 2 m further on also fits where the last one was taken, and the map, seen
 * more often there, may even score it higher (ACES `kidnap` seed 2, scan 53: 0.84 standing still
 * against 0.76 two metres on, the truth). The previous scan is one measurement with no such
 * history: put it and this scan together with a candidate motion, and with the wrong motion one
 * looks through surfaces the other sees (16 % of the beams there, 2 % at the truth).
 *
 * Both scans are robot-frame points. A point of one is seen through by the other when the other
 * scan's two returns either side of its bearing (no further apart than BRACKET) both lie beyond it
 * by more than the tolerance: the other scan saw free space where this one saw a surface. Both
 * neighbours, not one, so the edge of a doorway (one near, one far) is no contradiction. Counted
 * both ways, so driving forward and backward are alike. `witnessed` is the match stage's use of
 * it: which good match at another place to take instead of the best score.
 */
import { between, inverse, type Pose2 } from '../../core/pose.js';

/** Widest bearing gap between the two returns that bracket a point [rad] (a 1° laser, subsampled). */
const BRACKET = (3 * Math.PI) / 180;
/** A return beyond a point by more than this [m] + RANGE_SHARE of its range looks through it. */
const TOLERANCE = 0.05;
const RANGE_SHARE = 0.03;
/** Fewer points compared than this say nothing. */
const MIN_COMPARED = 20;
/** Matches this far apart [m] are different places, not one place found twice. */
const DISTINCT_PLACE = 0.2;
/**
 * The best score gives way to a match the previous scan agrees with (it looks through at most
 * AGREES of the points: the truth scores 0–1.5 % on the shared logs) when the best is looked
 * through MARGIN more (share of points) and RATIO times as often. Both disagreeing (Intel `real`
 * seed 2: 37 % against 18 %) says the previous scan cannot judge, not which is right.
 */
const AGREES = 0.05;
const MARGIN = 0.015;
const RATIO = 2;

interface Polar {
  bearing: Float64Array;
  range: Float64Array;
}

/** The scan's returns in order of bearing. */
function polar(pts: Float64Array): Polar {
  const n = pts.length >> 1;
  const order = Array.from({ length: n }, (_, i) => i);
  const b = order.map((i) => Math.atan2(pts[2 * i + 1]!, pts[2 * i]!));
  order.sort((i, j) => b[i]! - b[j]!);
  return { bearing: Float64Array.from(order, (i) => b[i]!), range: Float64Array.from(order, (i) => Math.hypot(pts[2 * i]!, pts[2 * i + 1]!)) };
}

/** Index of the first bearing ≥ a (bearing.length when none). */
function lowerBound(bearing: Float64Array, a: number): number {
  let lo = 0;
  let hi = bearing.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (bearing[mid]! < a) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/** Points of `from` seen from `pose` (the other scan's pose in from's frame), against the other scan's returns. */
function count(from: Float64Array, pose: Pose2, other: Polar): { compared: number; through: number } {
  const c = Math.cos(pose.theta);
  const s = Math.sin(pose.theta);
  let compared = 0;
  let through = 0;
  for (let k = 0; k + 1 < from.length; k += 2) {
    const dx = from[k]! - pose.x;
    const dy = from[k + 1]! - pose.y;
    const x = c * dx + s * dy;
    const y = -s * dx + c * dy;
    const i = lowerBound(other.bearing, Math.atan2(y, x));
    if (i === 0 || i === other.bearing.length || other.bearing[i]! - other.bearing[i - 1]! > BRACKET) continue;
    compared++;
    const r = Math.hypot(x, y);
    if (Math.min(other.range[i]!, other.range[i - 1]!) > r + TOLERANCE + RANGE_SHARE * r) through++;
  }
  return { compared, through };
}

/**
 * Share of points one scan looks through in the other when `motion` (the current scan's pose in
 * the previous scan's frame) joins them; NaN when too few points fall where both scans see.
 */
export function seeThroughShare(previous: Float64Array, current: Float64Array, motion: Pose2): number {
  const a = count(previous, motion, polar(current));
  const b = count(current, inverse(motion), polar(previous));
  const compared = a.compared + b.compared;
  return compared < MIN_COMPARED ? NaN : (a.through + b.through) / compared;
}

/** The last scan matched and put into the map: its pose in the local frame and its points (robot frame). */
export interface PreviousScan {
  pose: Pose2;
  points: Float64Array;
}

/**
 * Among candidates (good matches of hypotheses), the one to take instead of the best-scoring
 * pose `best`: at another place, agreed with by the previous scan while `best` is clearly not;
 * the least looked-through such one. `seenThrough(pose)`: the share of points looked through
 * when the previous scan is joined to this one at `pose` (see `witness`). Null: keep the best.
 */
export function witnessed<T extends { pose: Pose2 }>(candidates: readonly T[], best: Pose2, seenThrough: (pose: Pose2) => number): T | null {
  if (candidates.length < 2) return null;
  const own = seenThrough(best);
  let out: { c: T; s: number } | null = null;
  for (const c of candidates) {
    if (Math.hypot(c.pose.x - best.x, c.pose.y - best.y) < DISTINCT_PLACE) continue;
    const s = seenThrough(c.pose);
    if (s <= AGREES && own - s >= MARGIN && own >= RATIO * s && (!out || s < out.s)) out = { c, s };
  }
  return out?.c ?? null;
}

/**
 * Whether two scans at their poses (one local frame) agree: enough of their points fall where
 * both see, and at most AGREES of them look through the other's surfaces.
 */
export function agree(a: PreviousScan, b: PreviousScan): boolean {
  const s = seeThroughShare(a.points, b.points, between(a.pose, b.pose));
  return s <= AGREES;
}

/** The previous scan's judge for this scan's candidate poses (the local frame): the share seen through. */
export function witness(previous: PreviousScan, current: Float64Array): (pose: Pose2) => number {
  return (pose) => seeThroughShare(previous.points, current, between(previous.pose, pose));
}
