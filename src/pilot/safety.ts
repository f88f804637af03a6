/**
 * The safety layer under every planner: from the raw scan alone, whatever the map says,
 * it caps the forward (or backward) speed so the robot can stop, at its deceleration
 * limit and with one scan period of latency, before its disc plus a margin touches
 * anything in its swept corridor. If it has to stop, it turns away from the nearest
 * obstacle instead of standing still (a round robot can always turn on the spot).
 */
import { DEFAULT_SCAN_PERIOD, type RobotParams } from '../core/params.js';
import { scanToPoints, type DriveCommand, type Scan } from '../core/types.js';
import { twistToWheels, wheelsToTwist } from '../core/drive.js';

export interface SafetyOptions {
  /** Kept clear beyond the body radius [m]. */
  margin: number;
  /** Time between commands (the scan period) the robot keeps going before it sees again [s]. */
  latency: number;
  /** Turn rate when it stops and turns away [rad/s]. */
  turnAwayRate: number;
}

export const DEFAULT_SAFETY: Readonly<SafetyOptions> = Object.freeze({
  // Smaller than the planner's 5 cm margin, so it only acts when the plan or the map is wrong.
  margin: 0.03,
  // One LDS revolution at 5 Hz.
  latency: DEFAULT_SCAN_PERIOD,
  turnAwayRate: 0.8,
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

/**
 * Free straight-line travel [m] before a disc of radius `radius` at the robot's centre hits
 * a scan point, forward (dir = 1) or backward (dir = -1).
 */
export function freeTravel(scan: Scan, radius: number, dir: 1 | -1): number {
  let best = Infinity;
  const r2 = radius * radius;
  const pts = scanToPoints(scan);
  for (let i = 0; i < pts.length; i += 2) {
    const px = dir * pts[i]!;
    const py = pts[i + 1]!;
    // Only what lies ahead in the direction of travel matters: moving away is always allowed.
    if (px <= 0 || py * py >= r2) continue;
    const t = Math.max(0, px - Math.sqrt(r2 - py * py));
    if (t < best) best = t;
  }
  return best;
}

/** Bearing [rad, robot frame] of the nearest valid return, or null. */
function nearestBearing(scan: Scan): number | null {
  let best = Infinity;
  let bearing: number | null = null;
  for (let i = 0; i < scan.ranges.length; i++) {
    const d = scan.ranges[i]!;
    if (Number.isFinite(d) && d < best) {
      best = d;
      bearing = scan.angleMin + i * scan.angleIncrement;
    }
  }
  return bearing;
}

export function applySafety(cmd: DriveCommand, scan: Scan, robot: RobotParams, o: SafetyOptions = DEFAULT_SAFETY): SafetyResult {
  const { v, w } = wheelsToTwist(cmd, robot.wheelBase);
  if (Math.abs(v) < STANDING) return { cmd, freeDistance: Infinity };
  const dir: 1 | -1 = v > 0 ? 1 : -1;
  const free = freeTravel(scan, robot.bodyRadius + o.margin, dir);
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
