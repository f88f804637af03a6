import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { ScanMotionTracker, type ScanMotion } from '../../src/core/scan-motion.js';
import { twistPose, type PlanarTwist } from '../../src/core/deskew.js';
import { compose, type Pose2 } from '../../src/core/pose.js';

const T = 0.2;

/** Odometry poses every 0.2 s of a robot following `twistAt(k)` over scan k (exact arcs). */
function drive(twists: PlanarTwist[]): Pose2[] {
  const out: Pose2[] = [{ x: 0, y: 0, theta: 0 }];
  for (const t of twists) out.push(compose(out[out.length - 1]!, twistPose(t, T)));
  return out;
}

function run(poses: Pose2[], stamps = poses.map((_, k) => k * T)): ScanMotion[] {
  const tr = new ScanMotionTracker();
  return poses.map((p, k) => tr.predict(stamps[k]!, p));
}

const turning = { vx: 0, vy: 0, w: 1.5 };

describe('the motion a scan is deskewed with', () => {
  it('is the odometry step when the robot could have made it', () => {
    const twists = [{ vx: 0.05, vy: 0, w: 0 }, { vx: 0.1, vy: 0, w: 0.3 }, { vx: 0.15, vy: 0, w: 0.8 }, { vx: 0.1, vy: 0, w: 1.3 }];
    const m = run(drive(twists));
    expect(m[0]!.source).toBe('none');
    m.slice(1).forEach((x, k) => {
      expect(x.source).toBe('odometry');
      expect(x.twist.vx).toBeCloseTo(twists[k]!.vx, 9);
      expect(x.twist.w).toBeCloseTo(twists[k]!.w, 9);
    });
  });

  it('says how fast the motion changes from one revolution to the next, within what the wheels can do', () => {
    const m = run(drive([{ vx: 0, vy: 0, w: 0 }, { vx: 0.05, vy: 0, w: 0.5 }, { vx: 0.1, vy: 0, w: 1 }, { vx: 0.1, vy: 0, w: 1 }]));
    expect(m[2]!.accel.w).toBeCloseTo(2.5, 9);
    expect(m[2]!.accel.vx).toBeCloseTo(0.25, 9);
    expect(m[3]!.accel.w).toBeCloseTo(2.5, 9);
    expect(m[4]!.accel.w).toBeCloseTo(0, 9);
    // Never more than the limits, and nothing across a gap or from a guess.
    const tr = new ScanMotionTracker();
    tr.predict(0, { x: 0, y: 0, theta: 0 });
    tr.predict(0.2, { x: 0, y: 0, theta: 0 });
    expect(tr.predict(0.4, { x: 0, y: 0, theta: 0.25 }).accel.w).toBeCloseTo(tr.limits.maxTurnAccel, 9);
    expect(tr.predict(1.3, { x: 0, y: 0, theta: 0.5 }).accel.w).toBe(0);
  });

  it('keeps the motion through a frozen odometry and spreads the catch-up over the hold', () => {
    // Turning at 1.5 rad/s; the odometry holds for 3 scans, then reports all 4 scans' turn at once.
    const truth = drive(Array(10).fill(turning));
    const odo = truth.map((p, k) => (k >= 4 && k <= 6 ? truth[3]! : p));
    const m = run(odo);
    expect(m.slice(1, 4).map((x) => x.source)).toEqual(['odometry', 'odometry', 'odometry']);
    // Held: the least the robot could be turning, braking at 5 rad/s² (+25 %, + tolerance) since.
    expect(m.slice(4, 7).map((x) => x.source)).toEqual(['previous', 'none', 'none']);
    expect(m[4]!.twist.w).toBeCloseTo(1.5 - (1.25 * 5 * 0.2 + 0.15), 9);
    expect(m[4]!.note).toMatch(/held/);
    expect(m[7]!.source).toBe('catch-up');
    expect(m[7]!.twist.w).toBeCloseTo(1.5, 9);
    expect(m[8]!.source).toBe('odometry');
  });

  it('believes a stop that the robot can brake for', () => {
    // Braking from 0.3 rad/s: the robot can shed that within one scan, so the still odometry is a stop.
    const m = run(drive([{ vx: 0.05, vy: 0, w: 0.3 }, { vx: 0.05, vy: 0, w: 0.3 }, { vx: 0, vy: 0, w: 0 }, { vx: 0, vy: 0, w: 0 }]));
    expect(m.slice(3).map((x) => [x.source, x.twist.w])).toEqual([['odometry', 0], ['odometry', 0]]);
  });

  it('does not believe a step faster than the robot, a jump, or a stamp that steps back', () => {
    const truth = drive(Array(8).fill({ vx: 0.2, vy: 0, w: 0 }));
    // A kidnap: 2 m sideways between scans 4 and 5.
    const odo = truth.map((p, k) => (k >= 5 ? { ...p, y: p.y + 2 } : p));
    const m = run(odo);
    expect(m[5]!.source).toBe('previous');
    expect(m[5]!.twist.vx).toBeCloseTo(0.2 - (1.25 * 0.5 * 0.2 + 0.03), 9);
    expect(m[5]!.note).toMatch(/faster than the robot/);
    expect(m[6]!.source).toBe('odometry');
    // The same scan stamped again, then a stamp 5 ms back.
    const stamps = truth.map((_, k) => k * T);
    stamps[4] = stamps[3]!;
    stamps[6] = stamps[5]! - 0.005;
    const n = run(truth, stamps);
    expect([n[4]!.source, n[6]!.source]).toEqual(['previous', 'previous']);
    expect(n[4]!.note).toMatch(/did not advance/);
  });

  it('does not believe a motion that changed faster than the robot can accelerate, until enough time has passed', () => {
    // Standing, then odometry says 1.5 rad/s at once: the wheels need 0.3 s to get there.
    const odo = drive([{ vx: 0, vy: 0, w: 0 }, { vx: 0, vy: 0, w: 0 }, turning, turning, turning]);
    const m = run(odo);
    expect(m[3]!.source).toBe('none');
    expect(m[3]!.twist.w).toBe(0);
    expect(m[4]!.source).toBe('odometry');
  });

  it('takes the matcher\'s motion when it is possible and trusts it from then on', () => {
    const tr = new ScanMotionTracker();
    tr.predict(0, { x: 0, y: 0, theta: 0 });
    // Odometry says still (a stall from the start); the matcher saw a 0.1 rad turn (0.5 rad/s).
    expect(tr.predict(0.2, { x: 0, y: 0, theta: 0 }).source).toBe('odometry');
    const c = tr.correct({ x: 0, y: 0, theta: 0.1 });
    expect(c?.source).toBe('matcher');
    expect(c!.twist.w).toBeCloseTo(0.5, 9);
    // Not one tick over the next revolution: the robot stood still through it, so it stopped by
    // the end of the last one, within half a revolution of that one's mean turn. From 0.5 rad/s it
    // can (6.25 rad/s² · 0.1 s + 0.15 rad/s of noise): still odometry is believed again, with no ramp.
    const still = tr.predict(0.4, { x: 0, y: 0, theta: 0 });
    expect(still.source).toBe('odometry');
    expect(still.accel.w).toBe(0);
    // From 2 rad/s it cannot: the odometry froze, and the turn goes on braked.
    const fast = new ScanMotionTracker();
    fast.predict(0, { x: 0, y: 0, theta: 0 });
    fast.predict(0.2, { x: 0, y: 0, theta: 0.4 });
    const frozen = fast.predict(0.4, { x: 0, y: 0, theta: 0.4 });
    expect(frozen.source).toBe('previous');
    expect(frozen.twist.w).toBeCloseTo(2 - (1.25 * 5 * 0.2 + 0.15), 9);
    // An impossible match is refused: too fast, or stopping dead from the trusted turn (a match
    // pinned by the frozen odometry's prior).
    expect(tr.correct({ x: 1, y: 0, theta: 0 })).toBeNull();
    const spin = new ScanMotionTracker();
    spin.predict(0, { x: 0, y: 0, theta: 0 });
    spin.predict(0.2, { x: 0, y: 0, theta: 0.4 });
    expect(spin.predict(0.4, { x: 0, y: 0, theta: 0.8 }).twist.w).toBeCloseTo(2, 9);
    expect(spin.correct({ x: 0, y: 0, theta: 0 })).toBeNull();
    expect(spin.correct({ x: 0, y: 0, theta: 0.42 })?.twist.w).toBeCloseTo(2.1, 9);
    // Held odometry after that trusted turn is a stall: the matcher's motion goes on, braked.
    const next = spin.predict(0.6, { x: 0, y: 0, theta: 0.8 });
    expect(next.source).toBe('previous');
    expect(next.twist.w).toBeCloseTo(2.1 - (1.25 * 5 * 0.2 + 0.15), 9);
  });

  it('never deskews a held scan more than any motion the robot could really be making', () => {
    // Trusted motion w0, then the odometry freezes; the robot really does any w it can reach by then.
    fc.assert(
      fc.property(fc.double({ min: -3, max: 3, noNaN: true }), fc.integer({ min: 1, max: 5 }), fc.double({ min: -1, max: 1, noNaN: true }), (w0, held, u) => {
        const tr = new ScanMotionTracker();
        const l = tr.limits;
        const poses = drive([{ vx: 0, vy: 0, w: w0 }]);
        tr.predict(0, poses[0]!);
        tr.predict(T, poses[1]!);
        let m: ScanMotion | null = null;
        for (let k = 0; k < held; k++) m = tr.predict(T * (k + 2), poses[1]!);
        const reach = l.maxTurnAccel * held * T + l.turnTolerance;
        const truth = w0 + u * reach;
        // Deskewing with w instead of the truth leaves |truth − w| of the turn: at most what the raw scan has.
        expect(Math.abs(truth - m!.twist.w)).toBeLessThanOrEqual(Math.abs(truth) + 1e-12);
      }),
    );
  });

  it('odometry too far from the trusted motion still says whether the robot slowed; none at all is a hold', () => {
    const tr = new ScanMotionTracker();
    tr.predict(0, { x: 0, y: 0, theta: 0 });
    tr.predict(T, { x: 0, y: 0, theta: 0.3 }); // 1.5 rad/s, trusted
    // A base whose turn scale lies says 3.2 rad/s: not reachable, nothing beyond the trusted turn is believed.
    const fast = tr.predict(2 * T, { x: 0, y: 0, theta: 0.3 + 0.64 });
    expect(fast.source).toBe('previous');
    expect(fast.twist.w).toBeCloseTo(1.5 - 0.15, 9);
    // No odometry for a scan (absent, NaN): the trusted turn braked, and the gap counts from the last report.
    const spin = new ScanMotionTracker();
    spin.predict(0, { x: 0, y: 0, theta: 0 });
    spin.predict(T, { x: 0, y: 0, theta: 0.6 }); // 3 rad/s, trusted
    const none = spin.predict(2 * T, { x: NaN, y: 0, theta: 0 });
    expect(none.source).toBe('previous');
    expect(none.note).toMatch(/no odometry/);
    expect(none.twist.w).toBeCloseTo(3 - (1.25 * 5 * T + 0.15), 9);
    expect(spin.predict(3 * T, null).twist.w).toBeLessThan(none.twist.w);
  });
});
