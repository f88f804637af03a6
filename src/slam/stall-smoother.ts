/**
 * Odometry that stalls and then catches up (a serial link that stops for a second, a driver that
 * drops messages) reports the same pose for a few scans while the robot moves, then the whole
 * motion in one step. Any engine matching those scans must guess the motion the odometry did not
 * report. The smoother does not guess: it holds the scans while the odometry is frozen and the
 * scans say the robot moves, and when the odometry moves again it spreads the caught-up motion
 * over the held scans in proportion to their time (as one would smooth the log by hand) and gives
 * them to the engine in order, then the current one. Fixed-lag smoothing: the held scans' poses
 * arrive up to MAX_HELD scans late; meanwhile the reported pose is extrapolated at constant
 * velocity, and trajectory() has every scan.
 *
 * A frozen odometry with scans that do not change is a robot standing still, and odometry that
 * never moved is no odometry: nothing is held. Nor is a frozen report after a gap in the scans
 * (several scan periods lost): a robot picked up and put down, whose odometry saw nothing of
 * the carry. The engine must see that frozen at once, not as the start of a stall whose next
 * ordinary step could pass for a catch-up.
 * A hold longer than MAX_HELD scans is no stall: the scans go to the engine with the frozen
 * odometry, and its own guard (odometry-guard.ts) decides.
 */
import type { SlamEngine, SlamMap, SlamUpdate } from '../core/contracts.js';
import { between, compose, type Pose2 } from '../core/pose.js';
import { deskewScan, motionTwist, twistPose } from '../core/deskew.js';
import { isSwept, type Odometry, type Scan } from '../core/types.js';
import { ScanPeriod } from './odometry-guard.js';

/** Longest stall smoothed [scans]: real link stalls last 1–6 scans; longer, the robot has stopped or the link is gone. */
const MAX_HELD = 8;
/** Memory of the typical step (exponential average, per unfrozen step). */
const STEP_MEMORY = 0.2;
/**
 * A catch-up after k held scans carries about k + 1 steps of motion, in travel or in turn (a
 * stall over a turn on the spot carries little travel); one that carries less than this share
 * of that in both is no catch-up (a robot picked up and set down reports nothing for the carry,
 * then ordinary steps): the held scans keep the frozen odometry and the engine's guard decides.
 */
const CATCH_UP_SHARE = 0.6;
/** A turn this large [rad] after held scans is a catch-up however little the robot turns per step (straight corridors). */
const CATCH_UP_TURN = 0.35;

/** A beam "changed" when its range moved by more than this [m] (several σ of an LDS's noise at a few metres). */
const BEAM_CHANGE = 0.05;
/** The scans show motion when at least this share of the beams seen in both changed. */
const MOVING_SHARE = 0.15;

/** The exponential average of the steps so far with one more (STEP_MEMORY), the first as it is. */
const average = (mean: number, x: number): number => (Number.isNaN(mean) ? x : mean + STEP_MEMORY * (x - mean));

interface Held {
  scan: Scan;
  stamp: number;
}

function samePose(a: Pose2, b: Pose2): boolean {
  return a.x === b.x && a.y === b.y && a.theta === b.theta;
}

/** Share of the beams, valid in both scans, whose range changed by more than BEAM_CHANGE. */
export function changedShare(a: Scan, b: Scan): number {
  if (a.ranges.length !== b.ranges.length) return 1;
  let both = 0;
  let changed = 0;
  for (let i = 0; i < a.ranges.length; i++) {
    const ra = a.ranges[i]!, rb = b.ranges[i]!;
    if (!Number.isFinite(ra) || !Number.isFinite(rb)) continue;
    both++;
    if (Math.abs(ra - rb) > BEAM_CHANGE) changed++;
  }
  return both > 0 ? changed / both : 0;
}

/**
 * The fraction t of motion `m` along the constant-twist path through it (the SE(2) geodesic: a
 * circular arc, sideways drift included), not the chord: a stall over a turn hides a curve.
 */
export function partOf(m: Pose2, t: number): Pose2 {
  return twistPose(motionTwist(m, 1), t);
}

export class StallSmoother implements SlamEngine {
  readonly name: string;
  private held: Held[] = [];
  /** The odometry report the held scans share, and the last scan given to the engine or held. */
  private frozenOdom: Pose2 | null = null;
  private lastOdom: Pose2 | null = null;
  private lastScan: Scan | null = null;
  /** The odometry's motion over the last scan's revolution and how long it took [s] (to compare a swept scan with the next). */
  private lastStep: { motion: Pose2; dt: number } | null = null;
  private lastStamp = NaN;
  /** Odometry has moved at least once (odometry that never moves is no odometry: nothing to smooth). */
  private sawMotion = false;
  /** Typical odometry step while it moves (travel [m], turn [rad], and travel per second [m/s], each averaged), NaN before the first. */
  private typical = { travel: NaN, turn: NaN, speed: NaN };
  /** The engine's last two poses, for the constant-velocity pose reported while scans are held. */
  private prevPose: Pose2 | null = null;
  private lastPose: Pose2 | null = null;
  private readonly period = new ScanPeriod();

  constructor(readonly inner: SlamEngine) {
    this.name = inner.name;
  }

  get map(): SlamMap {
    return this.inner.map;
  }

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const odom = odometry?.pose && Number.isFinite(odometry.pose.x) && Number.isFinite(odometry.pose.y) && Number.isFinite(odometry.pose.theta) ? odometry.pose : null;
    const frozen = odom !== null && this.lastOdom !== null && samePose(odom, this.lastOdom);
    if (odom !== null && this.lastOdom !== null && !frozen) this.sawMotion = true;
    const afterGap = this.lastScan !== null && this.period.observe(scan.stamp - this.lastScan.stamp);
    // Moving when the scans differ both as measured and with the last one deskewed (a swept scan differs from a still one after it while the robot stops).
    const moving =
      frozen && this.sawMotion && this.held.length === 0 && this.lastScan !== null && !afterGap && changedShare(this.lastScan, scan) >= MOVING_SHARE && changedShare(this.still(this.lastScan), scan) >= MOVING_SHARE;
    this.lastStep = odom !== null && this.lastOdom !== null && this.lastScan !== null ? { motion: between(this.lastOdom, odom), dt: scan.stamp - this.lastScan.stamp } : null;
    this.lastScan = scan;
    if (frozen && this.sawMotion && (moving || this.held.length > 0) && this.held.length < MAX_HELD) {
      if (this.held.length === 0) this.frozenOdom = { ...odom };
      this.held.push({ scan, stamp: scan.stamp });
      return this.holding(scan);
    }
    if (this.held.length > 0) {
      // Held too long: a stop or a lost link, not a stall; the engine's guard judges the frozen
      // report as any other (a robot standing among walking people is not a carry each time).
      if (frozen) this.release(null, scan.stamp, false);
      else this.release(odom && this.isCatchUp(odom, scan.stamp) ? odom : null, scan.stamp, true);
    } else if (odom && this.lastOdom && !frozen) {
      const d = between(this.lastOdom, odom);
      const dt = this.lastStep?.dt ?? 0;
      const t = this.typical;
      const travel = Math.hypot(d.x, d.y);
      this.typical = { travel: average(t.travel, travel), turn: average(t.turn, Math.abs(d.theta)), speed: dt > 0 ? average(t.speed, travel / dt) : t.speed };
    }
    if (odom) this.lastOdom = { ...odom };
    return this.pass(scan, odometry);
  }

  /**
   * Whether the odometry's move after the held scans carries their motion too: at least
   * CATCH_UP_SHARE of the k + 1 typical steps, and halfway from one ordinary step to them, by
   * steps and (when the stamps allow) by time at the typical speed. After one held scan that is
   * 1.5 steps, and more when the held scans came late (Intel `kidnap` seed 4, scan 875: 7.4 s for a
   * scan every 3.7 s, a carry; then an ordinary 1.16 m step, which a typical 0.77 m step × 1.2 passed).
   */
  private isCatchUp(now: Pose2, nowStamp: number): boolean {
    const { travel, turn, speed } = this.typical;
    if (!(travel > 0) && !(turn > 0)) return true;
    const m = between(this.frozenOdom!, now);
    const k = this.held.length;
    const steps = Math.max(CATCH_UP_SHARE * (k + 1), (k + 2) / 2);
    let needTravel = steps * travel;
    const span = nowStamp - this.lastStamp;
    const ordinary = nowStamp - this.held[k - 1]!.stamp;
    if (speed > 0 && span > 0 && ordinary > 0 && ordinary <= span) needTravel = Math.max(needTravel, speed * Math.max(CATCH_UP_SHARE * span, (span + ordinary) / 2));
    return (travel > 0 && Math.hypot(m.x, m.y) >= needTravel) || Math.abs(m.theta) >= Math.max(steps * (turn > 0 ? turn : 0), CATCH_UP_TURN);
  }

  pose(): Pose2 {
    return this.inner.pose();
  }

  /**
   * The last scan as seen from the pose at its stamp. A swept scan (a spinning LDS,
   * src/core/deskew.ts) of a robot that was still moving differs from the next one even when
   * the robot stopped at its stamp: its beams were taken from the poses before. Deskewed with the
   * odometry's mean motion over its revolution it is about what a robot standing there sees,
   * so a real stop right after motion is not taken for a stall. About: a robot that braked to a
   * stop early in that revolution is better compared raw (hence both comparisons).
   */
  private still(scan: Scan): Scan {
    const step = this.lastStep;
    if (!isSwept(scan) || !step || !(step.dt > 0)) return scan;
    return deskewScan(scan, motionTwist(step.motion, step.dt));
  }

  trajectory(): Pose2[] {
    // Scans still held at the end keep the last pose: the odometry never said where they went.
    const t = this.inner.trajectory();
    const last = t[t.length - 1] ?? { x: 0, y: 0, theta: 0 };
    for (let i = 0; i < this.held.length; i++) t.push({ ...last });
    return t;
  }

  private pass(scan: Scan, odometry: Odometry): SlamUpdate {
    const u = this.inner.update(scan, odometry);
    this.prevPose = this.lastPose;
    this.lastPose = { ...u.pose };
    this.lastStamp = scan.stamp;
    return u;
  }

  /**
   * Gives the held scans to the engine: with the caught-up motion spread over them by time when
   * the odometry moved again (`now`), marked `estimated` (a guess the engine checks against the
   * scans and does not learn from), else with the frozen odometry, marked `unmeasured` when the
   * odometry then moved (`moved`: an ordinary step, no catch-up; the motion while held is unknown).
   */
  private release(now: Pose2 | null, nowStamp: number, moved: boolean): void {
    const from = this.frozenOdom!;
    const held = this.held;
    this.held = [];
    const motion = now ? between(from, now) : null;
    const t0 = this.lastStamp;
    const span = nowStamp - t0;
    held.forEach((h, i) => {
      // By time when the stamps allow, else evenly by scan.
      const byTime = Number.isFinite(t0) && span > 0 && h.stamp > t0 && h.stamp < nowStamp;
      const t = byTime ? (h.stamp - t0) / span : (i + 1) / (held.length + 1);
      const pose = motion ? compose(from, partOf(motion, t)) : from;
      // A spread pose is a guess. Without a catch-up the frozen report stands as it is: the
      // robot may have been carried (a pick-up), and the engine's own guard must see it frozen.
      this.pass(h.scan, motion ? { stamp: h.stamp, pose, estimated: true } : { stamp: h.stamp, pose, unmeasured: moved });
    });
  }

  /** The reply for a held scan: where constant velocity puts the robot, with why. */
  private holding(scan: Scan): SlamUpdate {
    const base = this.lastPose ?? this.inner.pose();
    const step = this.prevPose && this.lastPose ? between(this.prevPose, this.lastPose) : { x: 0, y: 0, theta: 0 };
    let pose = base;
    for (let i = 0; i < this.held.length; i++) pose = compose(pose, step);
    return {
      pose,
      map: this.inner.map,
      info: {
        corrected: false,
        elapsedMs: 0,
        note: `odometry frozen while the scans move (${this.held.length} scan(s)): held until it catches up, pose extrapolated`,
        held: this.held.length,
        stamp: scan.stamp,
      },
    };
  }
}
