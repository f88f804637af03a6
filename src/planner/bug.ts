/**
 * BugPlanner: the thesis's trajectory algorithm (ch. 7, figure 36), as it is. It uses only
 * the laser and the pose estimate, never the map:
 *
 * 1. Aim: turn towards the goal, then drive along the straight line to it ("trayectoria
 *    principal"), re-aiming as it goes.
 * 2. If the nearest obstacle in the direction of travel is closer than `minFrontDistance`,
 *    turn until the heading is parallel to the obstacle, using the index of the shortest
 *    LDS reading (the obstacle ends up at ±90°, whichever needs the smaller turn).
 * 3. Follow it straight ahead until the side distance exceeds `sideThreshold` (the wall
 *    ended: a corner or a door) or the front is blocked again (then turn again, step 2).
 * 4. Leave: drive `safetyRun`, turn 90° opposite to the last turn (around the obstacle's
 *    end), drive `safetyRun` again; then re-aim (step 1).
 *
 * The thesis's own verdict (ch. 7, figures 37–38): outside the goal's room it hugs the wall
 * nearest the goal, and it enters other rooms that lie on the straight line. It has no
 * notion of "unreachable"; a goal it cannot find is a timeout. Those failures are kept:
 * they are the baseline GridPlanner is measured against.
 *
 * Frames: REP-103 (the thesis's forward axis is its robot y; here bearings are from +x,
 * CCW, so "parallel with the obstacle on the right" is bearing −90°).
 */
import { angleDiff, wrapAngle } from '../core/angle.js';
import { stoppingSpeed, twistToWheels } from '../core/drive.js';
import type { Planner, PlannerInput, PlannerOutput } from '../core/contracts.js';
import { DEFAULT_ROBOT, type RobotParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import { scanToPoints, type Scan } from '../core/types.js';

export interface BugOptions {
  robot: RobotParams;
  /** Obstacle ahead closer than this starts avoidance [m] (the thesis's "distancia mínima"). */
  minFrontDistance: number;
  /** Half-width of the corridor ahead that counts as "in the direction of travel", beyond the body radius [m]. */
  frontCorridorMargin: number;
  /** Side distance above which the followed obstacle has ended [m] (the thesis's "umbral"). */
  sideThreshold: number;
  /** Half-width of the sector ahead in which the shortest reading is looked for when turning parallel [rad]. */
  frontSector: number;
  /** Half-width of the side sector around ±90° used for the side distance [rad]. */
  sideSector: number;
  /** Straight run before and after the 90° turn when leaving an obstacle [m] ("distancia de seguridad"). */
  safetyRun: number;
  /** Cruise speed [m/s]. */
  speed: number;
  /** Turn rate on the spot [rad/s]. */
  turnRate: number;
  /** Heading error that ends a turn [rad]. */
  turnTolerance: number;
  /** Distance to the goal that counts as reached [m]. */
  goalTolerance: number;
}

export const DEFAULT_BUG: Readonly<BugOptions> = Object.freeze({
  robot: DEFAULT_ROBOT,
  // Body radius 0.15 + the stopping distance at cruise speed (0.06 m) + room to turn: 0.45 m.
  minFrontDistance: 0.45,
  frontCorridorMargin: 0.05,
  // A bit more than the distance it follows at (≈ minFrontDistance), so a door or a corner
  // opens the side, while small gaps between readings do not.
  sideThreshold: 0.75,
  // The obstacle that blocks, not a wall alongside (that one is at ±90°).
  frontSector: (50 * Math.PI) / 180,
  sideSector: (20 * Math.PI) / 180,
  // Enough for the robot's 0.3 m body to clear the corner before and after the 90° turn.
  safetyRun: 0.4,
  speed: 0.25,
  turnRate: 1.0,
  turnTolerance: (3 * Math.PI) / 180,
  goalTolerance: 0.1,
});

type State =
  | { kind: 'aim' }
  | { kind: 'go' }
  | { kind: 'turn'; heading: number; side: 1 | -1 }
  | { kind: 'follow'; heading: number; side: 1 | -1 }
  | { kind: 'leave-run'; heading: number; side: 1 | -1; fromX: number; fromY: number; leg: 1 | 2 }
  | { kind: 'leave-turn'; heading: number; side: 1 | -1 };

/** Leaves `aim` for `go` within this many turn tolerances of the goal's bearing (go keeps correcting). */
const AIMED_TOLERANCES = 3;
/** Past this heading error [rad] going straight makes no headway: aim again. */
const REAIM_ERROR = Math.PI / 4;
/** Turn rate per radian of heading error on the spot [1/s], up to turnRate. */
const TURN_GAIN = 2;
/** Added to a turn on the spot [rad/s] so it ends at its tolerance instead of creeping towards it. */
const MIN_TURN_RATE = 0.1;
/** Turn rate per radian of heading error while driving [1/s]. */
const HEADING_GAIN = 1.5;
/** Share of the stopping speed kept towards the goal: it stops short rather than overshoot. */
const APPROACH_SHARE = 0.8;

/** What a state sees in one step. */
interface Situation {
  pose: Pose2;
  scan: Scan;
  goalHeading: number;
  dGoal: number;
  /** An obstacle ahead closer than minFrontDistance (and than the goal). */
  blocked: boolean;
}

/** The twist a state asks for, and its note. */
interface Motion {
  v: number;
  w: number;
  note: string;
}

export class BugPlanner implements Planner {
  readonly name = 'bug';
  readonly options: BugOptions;
  private state: State = { kind: 'aim' };
  /** State transitions so far, for tests and the UI. */
  readonly log: string[] = [];

  constructor(options: Partial<BugOptions> = {}) {
    this.options = { ...DEFAULT_BUG, ...options };
  }

  reset(): void {
    this.setState({ kind: 'aim' });
  }

  private setState(s: State): void {
    this.state = s;
    this.log.push(s.kind);
  }

  step(input: PlannerInput): PlannerOutput {
    const o = this.options;
    const { pose, goal, scan } = input;
    const dx = goal.x - pose.x;
    const dy = goal.y - pose.y;
    const dGoal = Math.hypot(dx, dy);
    if (dGoal <= o.goalTolerance) return { kind: 'done' };
    const goalHeading = Math.atan2(dy, dx);
    const front = frontDistance(scan, o.robot.bodyRadius + o.frontCorridorMargin);
    // The goal itself is closer than the obstacle ahead: no avoidance needed.
    const blocked = front < o.minFrontDistance && front < dGoal;
    if (this.state.kind === 'aim' && Math.abs(angleDiff(goalHeading, pose.theta)) <= o.turnTolerance * AIMED_TOLERANCES) this.setState({ kind: 'go' });
    const m = this.act({ pose, scan, goalHeading, dGoal, blocked });
    return { kind: 'drive', cmd: twistToWheels(m.v, m.w, o.robot), note: `bug: ${this.state.kind}: ${m.note}` };
  }

  /** What the current state does this step (it may move on to the next state). */
  private act(c: Situation): Motion {
    const s = this.state;
    switch (s.kind) {
      case 'aim':
        return { v: 0, w: this.turnRate(angleDiff(c.goalHeading, c.pose.theta), 0), note: 'aiming at the goal' };
      case 'go':
        return this.go(c);
      case 'turn':
      case 'leave-turn':
        return this.turn(c, s);
      case 'follow':
        return this.follow(c, s);
      case 'leave-run':
        return this.leaveRun(c, s);
    }
  }

  /** On the spot towards a heading error err [rad], fast far off, slower near, never below `floor` [rad/s]. */
  private turnRate(err: number, floor: number): number {
    return Math.sign(err) * Math.min(this.options.turnRate, TURN_GAIN * Math.abs(err) + floor);
  }

  /** Step 1: along the straight line to the goal, re-aiming as it goes. */
  private go(c: Situation): Motion {
    const o = this.options;
    if (c.blocked) {
      this.startTurn(c.scan, c.pose.theta, c.goalHeading);
      return { v: 0, w: 0, note: 'obstacle ahead: turning parallel' };
    }
    const err = angleDiff(c.goalHeading, c.pose.theta);
    if (Math.abs(err) > REAIM_ERROR) {
      this.setState({ kind: 'aim' });
      return { v: 0, w: 0, note: '' };
    }
    const v = Math.min(o.speed, APPROACH_SHARE * stoppingSpeed(c.dGoal, o.robot));
    return { v, w: HEADING_GAIN * err, note: `straight line to the goal (${c.dGoal.toFixed(2)} m)` };
  }

  /** Steps 2 and 4: turn on the spot to the state's heading, then follow (or run on). */
  private turn(c: Situation, s: Extract<State, { kind: 'turn' | 'leave-turn' }>): Motion {
    const err = angleDiff(s.heading, c.pose.theta);
    if (Math.abs(err) > this.options.turnTolerance) {
      return { v: 0, w: this.turnRate(err, MIN_TURN_RATE), note: s.kind === 'turn' ? 'turning parallel to the obstacle' : 'turning 90° around the obstacle' };
    }
    if (s.kind === 'turn') {
      this.setState({ kind: 'follow', heading: s.heading, side: s.side });
      return { v: 0, w: 0, note: 'following the obstacle' };
    }
    this.setState({ kind: 'leave-run', heading: s.heading, side: s.side, fromX: c.pose.x, fromY: c.pose.y, leg: 2 });
    return { v: 0, w: 0, note: '' };
  }

  /** Step 3: straight on along the obstacle until its side opens. */
  private follow(c: Situation, s: Extract<State, { kind: 'follow' }>): Motion {
    const o = this.options;
    if (c.blocked) {
      this.startTurn(c.scan, c.pose.theta, c.goalHeading);
      return { v: 0, w: 0, note: 'blocked while following: turning again' };
    }
    const side = sideDistance(c.scan, s.side, o.sideSector);
    let note = `following (side ${side.toFixed(2)} m)`;
    if (side > o.sideThreshold) {
      this.setState({ kind: 'leave-run', heading: s.heading, side: s.side, fromX: c.pose.x, fromY: c.pose.y, leg: 1 });
      note = 'side clear: safety run';
    }
    return { v: o.speed, w: HEADING_GAIN * angleDiff(s.heading, c.pose.theta), note };
  }

  /** Step 4: the safety runs before and after the 90° turn round the obstacle's end. */
  private leaveRun(c: Situation, s: Extract<State, { kind: 'leave-run' }>): Motion {
    const o = this.options;
    if (c.blocked) {
      this.startTurn(c.scan, c.pose.theta, c.goalHeading);
      return { v: 0, w: 0, note: 'blocked while leaving: turning parallel' };
    }
    const run = Math.hypot(c.pose.x - s.fromX, c.pose.y - s.fromY);
    if (run >= o.safetyRun) {
      // 90° opposite to the last turn: towards the side the obstacle was on.
      if (s.leg === 1) this.setState({ kind: 'leave-turn', heading: wrapAngle(s.heading + s.side * (Math.PI / 2)), side: s.side });
      else this.setState({ kind: 'aim' });
      return { v: 0, w: 0, note: '' };
    }
    return { v: o.speed, w: HEADING_GAIN * angleDiff(s.heading, c.pose.theta), note: `safety run ${s.leg}/2` };
  }

  /**
   * Turn parallel to the obstacle: the shortest reading's bearing φ goes to −90° (obstacle on
   * the right, turn by φ + 90°) or to +90° (on the left, turn by φ − 90°), whichever turn is
   * smaller; on a tie, the one that heads closer to the goal. The shortest reading is taken
   * in the front sector (±frontSector), i.e. of the obstacle that blocks ("el nuevo
   * obstáculo"), not of a wall alongside: in a corner the side wall is nearer than the one
   * ahead. A turn that would head straight into something closer than minFrontDistance
   * gives way to the other.
   */
  private startTurn(scan: Scan, heading: number, goalHeading: number): void {
    const o = this.options;
    const phi = shortestBearing(scan, o.frontSector);
    const toRight = wrapAngle(phi + Math.PI / 2);
    const toLeft = wrapAngle(phi - Math.PI / 2);
    const half = o.robot.bodyRadius + o.frontCorridorMargin;
    const openR = freeAlong(scan, toRight, half) > o.minFrontDistance;
    const openL = freeAlong(scan, toLeft, half) > o.minFrontDistance;
    const dR = Math.abs(toRight);
    const dL = Math.abs(toLeft);
    let right: boolean;
    if (openR !== openL) right = openR;
    else if (Math.abs(dR - dL) < 0.05) {
      right = Math.abs(angleDiff(goalHeading, heading + toRight)) <= Math.abs(angleDiff(goalHeading, heading + toLeft));
    } else right = dR < dL;
    const [turn, side]: [number, 1 | -1] = right ? [toRight, -1] : [toLeft, 1];
    this.setState({ kind: 'turn', heading: wrapAngle(heading + turn), side });
  }
}

/** Distance [m] to the nearest return inside the corridor of half-width `halfWidth` straight ahead (its x). */
export function frontDistance(scan: Scan, halfWidth: number): number {
  return freeAlong(scan, 0, halfWidth);
}

/** Distance [m] to the nearest return inside the corridor of half-width `halfWidth` along `bearing` [rad]. */
export function freeAlong(scan: Scan, bearing: number, halfWidth: number): number {
  let best = Infinity;
  const c = Math.cos(bearing);
  const sn = Math.sin(bearing);
  const pts = scanToPoints(scan);
  for (let i = 0; i < pts.length; i += 2) {
    const px = pts[i]!;
    const py = pts[i + 1]!;
    const x = c * px + sn * py;
    const y = -sn * px + c * py;
    if (x > 0 && Math.abs(y) < halfWidth && x < best) best = x;
  }
  return best;
}

/** Nearest return [m] within ±sector of bearing side·90° (side 1 = left, −1 = right). */
export function sideDistance(scan: Scan, side: 1 | -1, sector: number): number {
  let best = Infinity;
  const centre = (side * Math.PI) / 2;
  for (let i = 0; i < scan.ranges.length; i++) {
    const r = scan.ranges[i]!;
    if (!Number.isFinite(r)) continue;
    const a = scan.angleMin + i * scan.angleIncrement;
    if (Math.abs(angleDiff(a, centre)) <= sector && r < best) best = r;
  }
  return best;
}

/** Bearing [rad, robot frame] of the shortest reading within ±sector of forward (the thesis's "índice" of the minimum). */
export function shortestBearing(scan: Scan, sector = Math.PI): number {
  let best = Infinity;
  let bi = 0;
  for (let i = 0; i < scan.ranges.length; i++) {
    const r = scan.ranges[i]!;
    if (!Number.isFinite(r)) continue;
    if (Math.abs(wrapAngle(scan.angleMin + i * scan.angleIncrement)) > sector) continue;
    if (r < best) {
      best = r;
      bi = i;
    }
  }
  return wrapAngle(scan.angleMin + bi * scan.angleIncrement);
}
