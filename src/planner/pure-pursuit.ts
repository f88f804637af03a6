/**
 * Pure pursuit path following (Coulter 1992): steer along the arc through a point a
 * lookahead distance ahead on the path; curvature κ = 2·y / L² with y the point's lateral
 * offset in the robot frame. Turns on the spot when the point is far off the heading
 * (a differential drive can), and slows so it can stop at the path's end.
 */
import { wrapAngle } from '../core/angle.js';
import type { Point2, Pose2 } from '../core/pose.js';
import type { RobotParams } from '../core/params.js';
import { stoppingSpeed } from '../core/drive.js';

export interface PurePursuitOptions {
  /** Lookahead distance along the path [m]. */
  lookahead: number;
  /** Top forward speed [m/s] (at most the top wheel speed). */
  maxLinear: number;
  /** Top turn rate [rad/s]. */
  maxAngular: number;
  /** Heading error above which the robot turns on the spot [rad]. */
  rotateInPlace: number;
  /** Proportional gain of the on-the-spot turn [1/s]. */
  turnGain: number;
  /**
   * Look no farther than the end of the current segment, stop there and turn to the next one
   * (no corner cutting: for narrow places, where the cut corner is the jamb).
   */
  stopAtVertices?: boolean;
}

export const DEFAULT_PURE_PURSUIT: Readonly<PurePursuitOptions> = Object.freeze({
  // About the robot's diameter plus a bit: short enough not to cut door jambs (corner
  // cutting of pure pursuit is at most ~L²/(2R) on a turn of radius R), long enough to be smooth.
  lookahead: 0.35,
  maxLinear: 0.3,
  // 0.3 m/s wheels on a 0.2 m base spin the robot at 3 rad/s; 1.5 keeps scans sharp for SLAM.
  maxAngular: 1.5,
  rotateInPlace: Math.PI / 4,
  turnGain: 2.5,
});

/** Within this of a vertex [m], the follower that stops at vertices turns to the next segment. */
const VERTEX_REACHED = 0.02;

export interface PursuitResult {
  v: number;
  w: number;
  /** Segment of the path the robot is on (pass back as `fromSegment` next time). */
  segment: number;
  /** Distance from the robot to the path [m]. */
  crossTrack: number;
  /** Remaining path length from the robot's projection to the end [m]. */
  remaining: number;
  target: Point2;
}

export function purePursuit(
  pose: Pose2,
  path: readonly Point2[],
  fromSegment: number,
  robot: RobotParams,
  o: PurePursuitOptions = DEFAULT_PURE_PURSUIT,
): PursuitResult {
  const last = path[path.length - 1]!;
  if (path.length < 2) {
    return steerTo(pose, last, Math.hypot(last.x - pose.x, last.y - pose.y), 0, 0, robot, o);
  }
  // Project the robot on the path, searching forward from the last segment (and a few ahead).
  let bestSeg = Math.max(0, Math.min(fromSegment, path.length - 2));
  let bestD = Infinity;
  let bestT = 0;
  const end = Math.min(path.length - 2, bestSeg + 8);
  for (let s = bestSeg; s <= end; s++) {
    const a = path[s]!;
    const b = path[s + 1]!;
    const dx = b.x - a.x;
    const dy = b.y - a.y;
    const l2 = dx * dx + dy * dy;
    let t = l2 > 0 ? ((pose.x - a.x) * dx + (pose.y - a.y) * dy) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const d = Math.hypot(pose.x - (a.x + t * dx), pose.y - (a.y + t * dy));
    if (d < bestD - 1e-9) {
      bestD = d;
      bestSeg = s;
      bestT = t;
    }
  }
  if (o.stopAtVertices) {
    // A vertex reached is passed: from there the next segment is the one to follow.
    while (bestSeg < path.length - 2 && Math.hypot(path[bestSeg + 1]!.x - pose.x, path[bestSeg + 1]!.y - pose.y) <= VERTEX_REACHED) {
      bestSeg++;
      bestT = 0;
      bestD = Math.hypot(path[bestSeg]!.x - pose.x, path[bestSeg]!.y - pose.y);
    }
  }
  // Walk the lookahead distance along the path from the projection.
  let s = bestSeg;
  let t = bestT;
  let left = o.lookahead;
  let target: Point2;
  let remaining = 0;
  for (let k = s; k < path.length - 1; k++) {
    const a = path[k]!;
    const b = path[k + 1]!;
    const segLen = Math.hypot(b.x - a.x, b.y - a.y);
    remaining += segLen * (k === s ? 1 - t : 1);
  }
  let stopIn = remaining;
  for (;;) {
    const a = path[s]!;
    const b = path[s + 1]!;
    const segLen = Math.hypot(b.x - a.x, b.y - a.y);
    const rest = segLen * (1 - t);
    if (rest >= left && segLen > 0) {
      const u = t + left / segLen;
      target = { x: a.x + (b.x - a.x) * u, y: a.y + (b.y - a.y) * u };
      if (o.stopAtVertices) stopIn = rest;
      break;
    }
    if (o.stopAtVertices) {
      target = b;
      stopIn = rest;
      break;
    }
    left -= rest;
    s++;
    t = 0;
    if (s >= path.length - 1) {
      target = last;
      break;
    }
  }
  const r = steerTo(pose, target, stopIn, bestSeg, bestD, robot, o);
  return { ...r, remaining };
}

function steerTo(
  pose: Pose2,
  target: Point2,
  remaining: number,
  segment: number,
  crossTrack: number,
  robot: RobotParams,
  o: PurePursuitOptions,
): PursuitResult {
  const dx = target.x - pose.x;
  const dy = target.y - pose.y;
  const c = Math.cos(pose.theta);
  const sn = Math.sin(pose.theta);
  const xr = c * dx + sn * dy;
  const yr = -sn * dx + c * dy;
  const L2 = xr * xr + yr * yr;
  const alpha = wrapAngle(Math.atan2(yr, xr));
  const vTop = Math.min(o.maxLinear, robot.maxWheelSpeed);
  if (L2 < 1e-8) return { v: 0, w: 0, segment, crossTrack, remaining, target };
  if (Math.abs(alpha) > o.rotateInPlace) {
    const w = Math.max(-o.maxAngular, Math.min(o.maxAngular, o.turnGain * alpha));
    return { v: 0, w, segment, crossTrack, remaining, target };
  }
  const kappa = (2 * yr) / L2;
  // Slow in proportion to the heading error, for tight arcs, and to stop at the path's end.
  let v = vTop * (1 - (0.7 * Math.abs(alpha)) / o.rotateInPlace);
  if (Math.abs(kappa) > 1e-9) v = Math.min(v, o.maxAngular / Math.abs(kappa));
  v = Math.min(v, stoppingSpeed(remaining, robot) * 0.8);
  const w = Math.max(-o.maxAngular, Math.min(o.maxAngular, kappa * v));
  return { v, w, segment, crossTrack, remaining, target };
}
