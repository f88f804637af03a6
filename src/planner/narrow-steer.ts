/**
 * Steering through a narrow place by the latest scan, not by the pose estimate. A gap 0.45 m
 * wide leaves the 0.30 m robot 4.5 cm a side once the safety layer's margin is taken, less than
 * a SLAM pose estimate may move between two scans; the scan itself sees the gap's edges to a
 * centimetre, relative to the robot. So in a narrow place the path only says where to go (the
 * direction of its lookahead point), and the heading is chosen among the directions in which
 * a disc of the robot's radius plus the safety margin can travel `reach` metres clear of every
 * return (a vector field histogram reduced to its core; Borenstein & Koren 1991): the free one
 * nearest the path's direction. The robot turns on the spot until it faces that direction, and
 * only then drives, slowly, correcting its heading as it goes.
 */
import { wrapAngle } from '../core/angle.js';

export interface NarrowSteerOptions {
  /** Radius of the disc that must stay clear: body radius + the safety layer's margin (a little more) [m]. */
  radius: number;
  /** Free travel wanted along a direction for it to count as open [m]. */
  reach: number;
  /** Directions searched either side of the path's [rad], at `step` [rad]. */
  span: number;
  step: number;
  /** Drive only when the heading is within this of the chosen direction [rad]. */
  aligned: number;
  /** Forward speed [m/s] and the top turn rate [rad/s]. */
  speed: number;
  maxTurn: number;
  turnGain: number;
}

export const DEFAULT_NARROW_STEER: Readonly<Omit<NarrowSteerOptions, 'radius' | 'speed'>> = Object.freeze({
  // A 0.45 m gap seen from 0.4 m before it: the whole of its depth for a typical jamb or cabinet side.
  reach: 0.45,
  span: Math.PI / 3,
  step: Math.PI / 180,
  // 4°: over the 0.45 m reach the disc drifts 3 cm sideways at most.
  aligned: (4 * Math.PI) / 180,
  maxTurn: 0.8,
  turnGain: 2,
});

/** Free straight travel [m] of a disc of `radius` at the origin along `dir` (robot frame) among `pts` [x0, y0, …]. */
export function freeAlong(pts: Float64Array, dir: number, radius: number): number {
  const c = Math.cos(dir);
  const s = Math.sin(dir);
  const r2 = radius * radius;
  let best = Infinity;
  for (let i = 0; i < pts.length; i += 2) {
    const px = c * pts[i]! + s * pts[i + 1]!;
    const py = -s * pts[i]! + c * pts[i + 1]!;
    if (px <= 0 || py * py >= r2) continue;
    const t = Math.max(0, px - Math.sqrt(r2 - py * py));
    if (t < best) best = t;
  }
  return best;
}

export interface NarrowSteer {
  v: number;
  w: number;
  /** The chosen direction (robot frame) [rad], and what the robot does about it. */
  dir: number;
  action: 'through' | 'turning' | 'creeping' | 'backing';
}

/** With no direction open for `reach`, creep along the most open one if it is open this far [m]; else back up. */
const CREEP = 0.05;

/**
 * The command for the robot whose scan returns (robot frame) are `pts`, the path's lookahead
 * point lying in direction `goalDir` (robot frame) at `goalDist` [m]. When no direction is open
 * for the reach (the robot came in off-centre), it creeps along the most open one, or backs up
 * a little to try again from farther out: never a stand-still.
 */
export function narrowSteer(pts: Float64Array, goalDir: number, goalDist: number, o: NarrowSteerOptions): NarrowSteer {
  const reach = Math.min(o.reach, Math.max(goalDist, 0.1));
  let best = goalDir;
  let bestCost = Infinity;
  let mostFree = -1;
  let mostFreeDir = goalDir;
  const n = Math.round(o.span / o.step);
  for (let k = -n; k <= n; k++) {
    const d = wrapAngle(goalDir + k * o.step);
    const free = freeAlong(pts, d, o.radius);
    // The most open direction, ties to the one nearest the path's.
    if (free > mostFree + 1e-6) {
      mostFree = free;
      mostFreeDir = d;
    }
    if (free < reach) continue;
    // The open direction nearest the path's; on a tie, the one needing less turning.
    const cost = Math.abs(k) + Math.abs(d) * 1e-3;
    if (cost < bestCost) {
      bestCost = cost;
      best = d;
    }
  }
  const open = bestCost < Infinity;
  const dir = open ? best : mostFreeDir;
  const w = Math.max(-o.maxTurn, Math.min(o.maxTurn, o.turnGain * dir));
  const ahead = freeAlong(pts, 0, o.radius);
  if (!open && mostFree < CREEP) {
    // Boxed in ahead: back out a little (the safety layer checks behind too).
    if (freeAlong(pts, Math.PI, o.radius) >= CREEP) return { v: -o.speed / 2, w: 0, dir, action: 'backing' };
    return { v: 0, w, dir, action: 'turning' };
  }
  // Forward only when facing the chosen direction and the heading itself is clear a little way.
  if (Math.abs(dir) > o.aligned || ahead < Math.min(reach, CREEP)) return { v: 0, w, dir, action: 'turning' };
  return { v: open ? o.speed : o.speed / 2, w, dir, action: open ? 'through' : 'creeping' };
}
