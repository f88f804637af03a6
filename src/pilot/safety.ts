/**
 * The safety layer under every planner: from the scans alone, whatever the map says, it
 * caps the forward (or backward) speed so the robot can stop, at its deceleration limit
 * and with one scan period of latency, before its disc plus a margin touches anything on
 * the arc the command drives. If it has to stop, it turns away from the nearest obstacle
 * instead of standing still (a round robot can always turn on the spot).
 *
 * What it reads is the latest scan plus the last second of scans carried along by the
 * robot's motion (RecentObstacles): a single revolution has blind spots (a wall's end seen
 * edge-on, a post between two beams, a dropped return), and what was there a moment ago
 * is still there.
 */
import { DEFAULT_SCAN_PERIOD, type RobotParams } from '../core/params.js';
import { scanToPoints, type DriveCommand, type Scan } from '../core/types.js';
import { between, transformPointsInPlace, type Pose2 } from '../core/pose.js';
import { twistToWheels, wheelsToTwist } from '../core/drive.js';
import { wrapAngle } from '../core/angle.js';

export interface SafetyOptions {
  /** Kept clear beyond the body radius [m]. */
  margin: number;
  /** Time between commands (the scan period) the robot keeps going before it sees again [s]. */
  latency: number;
  /** Turn rate when it stops and turns away [rad/s]. */
  turnAwayRate: number;
  /** Earlier scans kept as obstacles besides the latest one (0: the latest scan alone). */
  memoryScans: number;
}

export const DEFAULT_SAFETY: Readonly<SafetyOptions> = Object.freeze({
  // Smaller than the planner's 5 cm margin, so it only acts when the plan or the map is wrong.
  margin: 0.03,
  // One LDS revolution at 5 Hz.
  latency: DEFAULT_SCAN_PERIOD,
  turnAwayRate: 0.8,
  // One second of a 5 Hz LDS: a blind spot of one revolution is covered, and what the pose
  // estimate drifts in a second (millimetres) is far below the margin.
  memoryScans: 5,
});

/** Below this forward speed the robot is turning on the spot, which is always safe for a round robot [m/s]. */
const STANDING = 1e-6;
/** Slowing to less than this is as good as stopping: turn instead [m/s]. */
const CRAWL = 0.02;
/** A planner turning faster than this already knows where to go: keep its turn when stopping [rad/s]. */
const TURNING = 0.05;

export interface SafetyResult {
  cmd: DriveCommand;
  /** What the layer did, when it did something. */
  action?: 'slowed' | 'stopped' | 'turned-away';
  /** Free travel along the commanded direction [m]. */
  freeDistance: number;
}

/** Below this turn rate per metre of travel the path is a straight line [1/m]. */
const STRAIGHT_CURVATURE = 1e-3;

/**
 * Free travel [m] along the commanded path before a disc of radius `radius` at the robot's
 * centre touches a scan point. The path is the arc the twist (v, w) drives, held constant
 * (slowing keeps the curvature, so it is the same arc at any speed): a robot that turns
 * while it creeps forward sweeps its side into what lies beside it, which a straight
 * corridor check cannot see.
 */
export function freeTravel(pts: ArrayLike<number>, radius: number, v: number, w = 0): number {
  // Mirror so that the robot drives forward and turns left (or not at all).
  const sx = v >= 0 ? 1 : -1;
  const k = (sx * w) / Math.max(Math.abs(v), 1e-9);
  const sy = k >= 0 ? 1 : -1;
  const curvature = Math.abs(k);
  let best = Infinity;
  for (let i = 0; i < pts.length; i += 2) {
    const px = sx * pts[i]!;
    const py = sy * pts[i + 1]!;
    const t = curvature < STRAIGHT_CURVATURE ? straightHit(px, py, radius) : arcHit(px, py, radius, 1 / curvature);
    if (t < best) best = t;
  }
  return best;
}

/** Travel along +x before the disc touches (px, py). */
function straightHit(px: number, py: number, r: number): number {
  // Only what lies ahead matters: moving away is always allowed.
  if (px <= 0 || py * py >= r * r) return Infinity;
  return Math.max(0, px - Math.sqrt(r * r - py * py));
}

/** Arc length along a left turn of radius R (centre (0, R)) before the disc touches (px, py). */
function arcHit(px: number, py: number, r: number, R: number): number {
  const dx = px;
  const dy = py - R;
  const d = Math.hypot(dx, dy);
  // The disc's centre stays on the circle of radius R round (0, R): it sweeps the annulus R ± r.
  if (Math.abs(d - R) >= r) return Infinity;
  // Already touching and ahead: no travel. Touching behind the centre, the disc leaves it and,
  // on a tight turn, swings back into it: the general case below finds that re-entry (the
  // contact angle then lies behind the start, and the sweep to it wraps round).
  if (px > 0 && px * px + py * py <= r * r) return 0;
  // Contact when the chord from the disc's centre to the point is r. A point within r of the
  // whole circle (R + d ≤ r: nearly turning in place) is never left, so never newly touched:
  // behind the centre it is ignored, as on a straight line.
  const cosRaw = (R * R + d * d - r * r) / (2 * R * d);
  if (cosRaw <= -1) return Infinity;
  const cosHalf = Math.min(1, cosRaw);
  const contact = Math.atan2(dy, dx) - Math.acos(cosHalf);
  // The robot starts at angle -π/2 round the centre and turns counter-clockwise.
  let swept = contact + Math.PI / 2;
  swept -= 2 * Math.PI * Math.floor(swept / (2 * Math.PI));
  return swept * R;
}

/** Bearing [rad, robot frame] of the nearest valid return, or null. */
function nearestBearing(scan: Scan): number | null {
  let best = Infinity;
  let bearing: number | null = null;
  for (let i = 0; i < scan.ranges.length; i++) {
    const d = scan.ranges[i]!;
    if (Number.isFinite(d) && d < best) {
      best = d;
      // Wrapped: a scan from 0 to 2π (the simulator's) puts a return on the right at 330°.
      bearing = wrapAngle(scan.angleMin + i * scan.angleIncrement);
    }
  }
  return bearing;
}

/**
 * The command made safe. `remembered`: obstacle points [x0, y0, x1, y1, …] in the robot's
 * frame now that the latest scan may not show (RecentObstacles.update).
 */
export function applySafety(
  cmd: DriveCommand,
  scan: Scan,
  robot: RobotParams,
  o: SafetyOptions = DEFAULT_SAFETY,
  remembered?: ArrayLike<number>,
): SafetyResult {
  const { v, w } = wheelsToTwist(cmd, robot.wheelBase);
  if (Math.abs(v) < STANDING) return { cmd, freeDistance: Infinity };
  const dir: 1 | -1 = v > 0 ? 1 : -1;
  const r = robot.bodyRadius + o.margin;
  const free = Math.min(freeTravel(scanToPoints(scan), r, v, w), remembered ? freeTravel(remembered, r, v, w) : Infinity);
  // Largest v with v·latency + v²/(2a) ≤ free.
  const a = robot.maxWheelAccel;
  const T = o.latency;
  const vMax = free <= 0 ? 0 : -a * T + Math.sqrt(a * a * T * T + 2 * a * free);
  if (Math.abs(v) <= vMax) return { cmd, freeDistance: free };
  if (vMax > CRAWL) {
    const out = twistToWheels(dir * vMax, w * (vMax / Math.abs(v)), robot);
    return { cmd: out, action: 'slowed', freeDistance: free };
  }
  if (Math.abs(w) > TURNING) return { cmd: twistToWheels(0, w, robot), action: 'stopped', freeDistance: free };
  // Nothing to do but turn: away from the nearest thing, the way the planner leaned if it did.
  const b = nearestBearing(scan);
  const sign = b === null ? 1 : b >= 0 ? -1 : 1;
  return { cmd: twistToWheels(0, sign * o.turnAwayRate, robot), action: 'turned-away', freeDistance: free };
}

/**
 * The last few scans as obstacle points, carried into the robot's frame now by the motion
 * between them. The motion is the pose the caller gives (the Pilot gives SLAM's estimate,
 * which stays right when the wheels slip or the odometry stalls); a jump the robot cannot
 * have driven (a relocalisation, a kidnap) forgets them rather than misplace them, and so
 * does a remembered point inside the body (it cannot be there: the memory is wrong).
 */
export class RecentObstacles {
  private readonly kept: { pose: Pose2; pts: Float64Array }[] = [];

  /**
   * @param scans how many earlier scans to keep
   * @param maxStep largest believable motion between two calls: [m], [rad]
   * @param bodyRadius remembered points closer than this to the centre are dropped [m]
   */
  constructor(
    private readonly scans: number,
    private readonly maxStep: { distance: number; angle: number },
    private readonly bodyRadius: number,
  ) {}

  /** Remember `scan` taken at `pose`; returns the earlier scans' points in the frame of `pose`. */
  update(scan: Scan, pose: Pose2): Float64Array {
    const last = this.kept[this.kept.length - 1];
    if (last) {
      const step = between(last.pose, pose);
      if (Math.hypot(step.x, step.y) > this.maxStep.distance || Math.abs(step.theta) > this.maxStep.angle) this.kept.length = 0;
    }
    let n = 0;
    for (const k of this.kept) n += k.pts.length;
    const out = new Float64Array(n);
    let at = 0;
    const inner = this.bodyRadius * this.bodyRadius;
    for (const k of this.kept) {
      const moved = transformPointsInPlace(between(pose, k.pose), k.pts.slice());
      for (let i = 0; i < moved.length; i += 2) {
        const x = moved[i]!;
        const y = moved[i + 1]!;
        if (x * x + y * y < inner) continue;
        out[at++] = x;
        out[at++] = y;
      }
    }
    if (this.scans > 0) {
      this.kept.push({ pose: { ...pose }, pts: scanToPoints(scan) });
      if (this.kept.length > this.scans) this.kept.shift();
    }
    return out.subarray(0, at);
  }

  clear(): void {
    this.kept.length = 0;
  }
}
