/**
 * Deskewing a swept scan: a spinning LDS measures its beams over a whole revolution (0.2 s at
 * 5 Hz) while the robot moves, so the beams of one scan were taken from different poses.
 * Given the robot's motion over the revolution as a constant body twist (a circle arc, what a
 * differential drive does between two scans), each beam is moved to the frame of the robot
 * at the scan's stamp (the end of the revolution, src/core/types.ts):
 *
 *   q_i = exp(τ_i·ξ) ⊕ p_i,   τ_i = beamTimeOffset(scan, i) ≤ 0,
 *
 * with p_i the beam's end point in the robot frame at its own time and exp the SE(2)
 * exponential (the robot's pose at time τ_i relative to its pose at the stamp). Pure
 * functions; which twist to use (odometry, a fallback, the matcher's estimate) is decided by
 * ScanMotionTracker (./scan-motion.ts).
 */
import type { Pose2 } from './pose.js';
import { beamTimeOffset, isSwept, type Scan } from './types.js';

/** Body velocity in the robot frame: forward vx, left vy [m/s], turn rate w [rad/s] (CCW). */
export interface PlanarTwist {
  vx: number;
  vy: number;
  w: number;
}

export const ZERO_TWIST: Readonly<PlanarTwist> = Object.freeze({ vx: 0, vy: 0, w: 0 });

/** Below this turn [rad] the SE(2) exponential and logarithm use their series (no 0/0). */
const SMALL_TURN = 1e-6;

/** sin θ/θ and (1 − cos θ)/θ: the SE(2) exponential's arc of a turn θ (the body-frame displacement per unit of it). */
function arcCoefficients(th: number): [number, number] {
  if (Math.abs(th) < SMALL_TURN) return [1 - (th * th) / 6, th / 2];
  return [Math.sin(th) / th, (1 - Math.cos(th)) / th];
}

/** The pose reached after time `tau` [s] at constant `twist`, relative to the start (tau may be negative). */
export function twistPose(twist: PlanarTwist, tau: number, out: Pose2 = { x: 0, y: 0, theta: 0 }): Pose2 {
  const th = twist.w * tau;
  const ux = twist.vx * tau;
  const uy = twist.vy * tau;
  const [a, b] = arcCoefficients(th);
  out.x = a * ux - b * uy;
  out.y = b * ux + a * uy;
  out.theta = th;
  return out;
}

/**
 * The constant twist that moves by `motion` (a relative pose, in the start's frame) in `dt`
 * [s]: the SE(2) logarithm divided by dt. A turn of more than π between two scans is not
 * representable and is read as the wrapped (shorter) turn.
 */
export function motionTwist(motion: Pose2, dt: number): PlanarTwist {
  const th = motion.theta;
  const [a, b] = arcCoefficients(th);
  const det = a * a + b * b;
  const ux = (a * motion.x + b * motion.y) / det;
  const uy = (-b * motion.x + a * motion.y) / det;
  return { vx: ux / dt, vy: uy / dt, w: th / dt };
}

function isZero(t: PlanarTwist): boolean {
  return t.vx === 0 && t.vy === 0 && t.w === 0;
}

/**
 * Per-beam transforms [cos, sin, tx, ty] × beams taking a beam's point from the robot frame at
 * its own time to the frame at the stamp; null when there is nothing to undo (an
 * instantaneous scan, or no motion). `twist` is the mean over the revolution (the motion
 * from the last scan to this one); with `accel` [per s] the twist changes linearly through
 * it, the mean holding at its middle (scanTime/2 before the stamp): the wheels ramping up or
 * braking inside one revolution.
 */
export function deskewTransforms(scan: Scan, twist: PlanarTwist, accel: PlanarTwist = ZERO_TWIST): Float64Array | null {
  if (!isSwept(scan) || (isZero(twist) && isZero(accel))) return null;
  const n = scan.ranges.length;
  const out = new Float64Array(4 * n);
  const p: Pose2 = { x: 0, y: 0, theta: 0 };
  const put = (i: number): void => {
    out[4 * i] = Math.cos(p.theta);
    out[4 * i + 1] = Math.sin(p.theta);
    out[4 * i + 2] = p.x;
    out[4 * i + 3] = p.y;
  };
  if (isZero(accel)) {
    for (let i = 0; i < n; i++) {
      twistPose(twist, beamTimeOffset(scan, i), p);
      put(i);
    }
    return out;
  }
  // Back in time from the beam measured last, one beam at a time, at the twist of each step's
  // middle. The mean is the motion between two scans: at the middle of the revolution.
  const h = Math.abs(scan.timeIncrement!);
  const mid = -(scan.scanTime && scan.scanTime > 0 ? scan.scanTime : n * h) / 2;
  const step: Pose2 = { x: 0, y: 0, theta: 0 };
  const at: PlanarTwist = { vx: 0, vy: 0, w: 0 };
  const forward = scan.timeIncrement! > 0;
  for (let k = 0; k < n; k++) {
    const i = forward ? n - 1 - k : k;
    if (k > 0) {
      const t = -(k - 0.5) * h - mid;
      at.vx = twist.vx + accel.vx * t;
      at.vy = twist.vy + accel.vy * t;
      at.w = twist.w + accel.w * t;
      twistPose(at, -h, step);
      const c = Math.cos(p.theta), s = Math.sin(p.theta);
      p.x += c * step.x - s * step.y;
      p.y += s * step.x + c * step.y;
      p.theta += step.theta;
    }
    put(i);
  }
  return out;
}

/**
 * Like scanToPoints (the end points of the valid beams no farther than maxRange, packed
 * [x0, y0, …] in beam order) but each moved to the robot frame at the stamp.
 */
export function deskewedPoints(scan: Scan, twist: PlanarTwist, maxRange = Infinity, accel: PlanarTwist = ZERO_TWIST): Float64Array {
  const tr = deskewTransforms(scan, twist, accel);
  const { ranges } = scan;
  let n = 0;
  for (let i = 0; i < ranges.length; i++) {
    const r = ranges[i]!;
    if (Number.isFinite(r) && r <= maxRange) n++;
  }
  const out = new Float64Array(2 * n);
  let k = 0;
  for (let i = 0; i < ranges.length; i++) {
    const r = ranges[i]!;
    if (!Number.isFinite(r) || r > maxRange) continue;
    const a = scan.angleMin + i * scan.angleIncrement;
    const x = r * Math.cos(a);
    const y = r * Math.sin(a);
    if (tr) {
      const c = tr[4 * i]!, s = tr[4 * i + 1]!;
      out[k++] = c * x - s * y + tr[4 * i + 2]!;
      out[k++] = s * x + c * y + tr[4 * i + 3]!;
    } else {
      out[k++] = x;
      out[k++] = y;
    }
  }
  return out;
}

/** A wall seen at a shallower angle than this [rad] is not one surface between two beams (Borges & Aldon's λ, as the clustering). */
const INCIDENCE = (10 * Math.PI) / 180;
/** ... and two points farther apart than this [m] never are. */
const MAX_GAP_M = 0.5;

/**
 * The scan as an instantaneous one at its stamp (timeIncrement 0, same beam layout), for
 * code that reads ranges by beam (the safety layer, the planners, free-space tracing). Two
 * neighbouring deskewed points on one surface (no depth jump between them) are joined, and
 * each beam direction between them gets the range where it crosses that chord: exact on a
 * wall, a corner cut by at most the chord's sag (about a centimetre at 2 m with 1° beams). A
 * point with no neighbour on its surface goes to the beam nearest its direction (within half
 * a beam). Where two surfaces land on one beam, the nearer wins. A beam nothing landed on is
 * NaN (turning against the sensor's spin leaves a wedge of directions this revolution never
 * looked at). Returns the scan itself when it is already instantaneous.
 */
export function deskewScan(scan: Scan, twist: PlanarTwist, accel: PlanarTwist = ZERO_TWIST): Scan {
  if (!isSwept(scan)) return scan;
  const tr = deskewTransforms(scan, twist, accel);
  if (!tr) return { ...scan, timeIncrement: 0 };
  const n = scan.ranges.length;
  const inc = scan.angleIncrement;
  const fullCircle = Math.abs(n * inc) >= 2 * Math.PI - 1e-6;
  const q = new Float64Array(2 * n).fill(NaN);
  /** Each point's direction as a fractional beam index, unwrapped to its own beam's neighbourhood. */
  const at = new Float64Array(n).fill(NaN);
  for (let i = 0; i < n; i++) {
    const r = scan.ranges[i]!;
    if (!Number.isFinite(r)) continue;
    const a = scan.angleMin + i * inc;
    const x = r * Math.cos(a), y = r * Math.sin(a);
    const c = tr[4 * i]!, s = tr[4 * i + 1]!;
    const qx = (q[2 * i] = c * x - s * y + tr[4 * i + 2]!);
    const qy = (q[2 * i + 1] = s * x + c * y + tr[4 * i + 3]!);
    let rel = Math.atan2(qy, qx) - scan.angleMin;
    rel -= 2 * Math.PI * Math.round((rel - i * inc) / (2 * Math.PI));
    at[i] = rel / inc;
  }
  const out = new Float32Array(n).fill(NaN);
  const put = (j: number, range: number): void => {
    const k = fullCircle ? ((j % n) + n) % n : j;
    if (k < 0 || k >= n || !(range > 0)) return;
    if (!(out[k]! <= range)) out[k] = range;
  };
  const joined = new Uint8Array(n);
  for (let i = 0; i + 1 < n; i++) {
    if (!joinable(q, i, inc)) continue;
    joined[i] = joined[i + 1] = 1;
    const x1 = q[2 * i]!, y1 = q[2 * i + 1]!;
    const ex = q[2 * i + 2]! - x1, ey = q[2 * i + 3]! - y1;
    const lo = Math.ceil(Math.min(at[i]!, at[i + 1]!) - 1e-9), hi = Math.floor(Math.max(at[i]!, at[i + 1]!) + 1e-9);
    for (let j = lo; j <= hi; j++) {
      const a = scan.angleMin + j * inc;
      const dx = Math.cos(a), dy = Math.sin(a);
      const den = dx * ey - dy * ex;
      if (den === 0) continue;
      put(j, (x1 * ey - y1 * ex) / den);
    }
  }
  for (let i = 0; i < n; i++) if (!joined[i] && at[i] === at[i]) put(Math.round(at[i]!), Math.hypot(q[2 * i]!, q[2 * i + 1]!));
  return { ...scan, ranges: out, timeIncrement: 0 };
}

/** True when the deskewed points of beams i and i + 1 exist and lie on one surface (no depth jump between them). */
function joinable(q: Float64Array, i: number, inc: number): boolean {
  const x1 = q[2 * i]!, y1 = q[2 * i + 1]!, x2 = q[2 * i + 2]!, y2 = q[2 * i + 3]!;
  if (!(x1 === x1 && x2 === x2)) return false;
  const r = Math.min(Math.hypot(x1, y1), Math.hypot(x2, y2));
  const gap = Math.min(MAX_GAP_M, (r * Math.abs(inc)) / Math.sin(INCIDENCE) + 0.03);
  return (x2 - x1) ** 2 + (y2 - y1) ** 2 <= gap * gap;
}
