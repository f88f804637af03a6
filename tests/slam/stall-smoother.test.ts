import { describe, expect, it } from 'vitest';
import { integrateArc } from '../../src/core/drive.js';
import type { SlamEngine, SlamMap, SlamUpdate } from '../../src/core/contracts.js';
import { compose, type Pose2 } from '../../src/core/pose.js';
import type { Odometry, Scan } from '../../src/core/types.js';
import { partOf, StallSmoother } from '../../src/slam/stall-smoother.js';

const I = () => ({ x: 0, y: 0, theta: 0 });

describe('StallSmoother interpolation of a caught-up motion', () => {
  it('follows the arc the robot drove, not the chord', () => {
    for (const [ds, dth] of [
      [1.2, Math.PI / 2],
      [0.4, -2.5],
      [2, 0.05],
      [0, 1.4],
    ] as const) {
      const m = integrateArc(I(), ds, dth, I());
      for (const t of [0, 0.25, 0.5, 1]) {
        const want = integrateArc(I(), ds * t, dth * t, I());
        const got = partOf(m, t);
        expect(Math.hypot(got.x - want.x, got.y - want.y)).toBeLessThan(1e-9);
        expect(got.theta).toBeCloseTo(want.theta, 12);
      }
    }
  });

  it('two halves make the whole, sideways drift included', () => {
    const m = { x: 0.7, y: -0.3, theta: 1.1 };
    const half = partOf(m, 0.5);
    const whole = compose(half, half);
    expect(Math.hypot(whole.x - m.x, whole.y - m.y)).toBeLessThan(1e-9);
    expect(whole.theta).toBeCloseTo(m.theta, 12);
  });
});

/** An engine that records the odometry it is given, to see what the smoother hands on. */
class Recorder implements SlamEngine {
  readonly name = 'recorder';
  readonly got: Pose2[] = [];
  /** What each scan's odometry said of itself: measured, a guess (estimated), or motion it did not measure. */
  readonly kinds: ('measured' | 'estimated' | 'unmeasured')[] = [];
  readonly map = { grid: () => null } as unknown as SlamMap;
  update(scan: Scan, odometry: Odometry): SlamUpdate {
    this.got.push({ ...odometry.pose });
    this.kinds.push(odometry.estimated ? 'estimated' : odometry.unmeasured ? 'unmeasured' : 'measured');
    return { pose: { ...odometry.pose }, map: this.map, info: { corrected: false, elapsedMs: 0, stamp: scan.stamp } } as unknown as SlamUpdate;
  }
  pose(): Pose2 {
    return this.got.at(-1) ?? I();
  }
  trajectory(): Pose2[] {
    return this.got.map((p) => ({ ...p }));
  }
}

/** A scan whose ranges change with k (the robot moves), 0.2 s apart. */
function scanAt(k: number): Scan {
  const ranges = new Float32Array(90);
  for (let i = 0; i < ranges.length; i++) ranges[i] = 2 + 0.3 * Math.sin(i * 0.2 + k * 0.9);
  return { stamp: 0.2 * k, angleMin: 0, angleIncrement: (2 * Math.PI) / 90, rangeMin: 0.1, rangeMax: 6, ranges };
}

function feed(odoms: Pose2[], stamps: number[] = odoms.map((_, k) => 0.2 * k)): Pose2[] {
  return feedRecorded(odoms, stamps).got;
}

function feedRecorded(odoms: Pose2[], stamps: number[] = odoms.map((_, k) => 0.2 * k)): Recorder {
  const inner = new Recorder();
  const s = new StallSmoother(inner);
  odoms.forEach((p, k) => s.update({ ...scanAt(k), stamp: stamps[k]! }, { stamp: stamps[k]!, pose: p }));
  return inner;
}

describe('StallSmoother on what real links do', () => {
  const straight = (k: number) => ({ x: 0.1 * k, y: 0, theta: 0 });

  it('a stall of 3 scans and its catch-up: the held scans get the motion spread over them', () => {
    const odoms = [0, 1, 2, 3, 4, 4, 4, 4, 8, 9].map((k) => straight(k));
    const { got, kinds } = feedRecorded(odoms);
    expect(got.length).toBe(10);
    for (let k = 5; k <= 7; k++) expect(got[k]!.x).toBeCloseTo(0.1 * k, 6);
    // The spread poses are a guess the scans must confirm; the catch-up itself is measured.
    expect(kinds).toEqual([...Array(5).fill('measured'), 'estimated', 'estimated', 'estimated', 'measured', 'measured']);
  });

  it('a pick-up (the odometry misses one scan, then ordinary steps) is no catch-up: nothing is invented', () => {
    // Scan 5 reports no motion (set down after being carried); scan 6 moves an ordinary step.
    const odoms = [0, 1, 2, 3, 4, 4, 5, 6].map((k) => straight(k));
    const { got, kinds } = feedRecorded(odoms);
    expect(got.length).toBe(8);
    // The held scan keeps the frozen odometry rather than half of the next ordinary step, and
    // says that the motion to it was not measured: the engine must let its scan decide where it is
    // (Intel kidnap seed 3, scan 813: carried 1.9 m in 9 s, which was no gap, and tracked 1.9 m off).
    expect(got[5]!.x).toBeCloseTo(0.4, 9);
    expect(got[6]!.x).toBeCloseTo(0.5, 9);
    expect(kinds).toEqual([...Array(5).fill('measured'), 'unmeasured', 'measured', 'measured']);
  });

  it('after one held scan, a step a little longer than usual is no catch-up; one carrying two steps is', () => {
    // Key frames 1 m apart; one scan reports no motion; then 1.3 m, where a catch-up would carry 2 m.
    const odoms = [0, 1, 2, 3, 4].map((k) => straight(10 * k));
    const got = feed([...odoms, odoms[4]!, straight(53)]);
    expect(got[5]!.x).toBeCloseTo(4, 9); // frozen report handed on, nothing spread
    const caught = feed([...odoms, odoms[4]!, straight(60)]);
    expect(caught[5]!.x).toBeCloseTo(5, 6); // the 2 m spread over both scans
  });

  it('a held scan that came late (scans lost: a carry) is no catch-up when the odometry then moves an ordinary step', () => {
    // Intel kidnap seed 4, scan 875: 1 m steps every 3.7 s; the held scan 7.4 s after the last,
    // then a 1.6 m step in 3.7 s. By steps (1.5 needed) that passed; by time the held scan's
    // 7.4 s alone would have carried 2 m, the step is the robot's own.
    const stamps = [0, 3.7, 7.4, 11.1, 14.8, 22.2, 25.9];
    const odoms = [0, 1, 2, 3, 4].map((k) => straight(10 * k));
    const got = feed([...odoms, odoms[4]!, straight(56)], stamps);
    expect(got[5]!.x).toBeCloseTo(4, 9);
    // The same held scan followed by what its time and the step's carry (3 m): a catch-up, spread by time.
    const caught = feed([...odoms, odoms[4]!, straight(70)], stamps);
    expect(caught[5]!.x).toBeCloseTo(4 + (3 * 7.4) / 11.1, 6);
  });

  it('a stall over a turn on the spot (key frames 1 m apart, then 0.35 m and 90° in one step) is a catch-up too', () => {
    // Intel, stall seed 1: little travel against 1 m steps, so the turn was taken for a pick-up
    // and the held scans went on with the frozen report; constant velocity then turned them 75° wrong.
    const odoms = [0, 1, 2, 3, 4].map((k) => ({ x: k, y: 0, theta: 0 }));
    odoms.push(odoms[4]!, odoms[4]!, { x: 4.35, y: 0, theta: Math.PI / 2 });
    const got = feed(odoms);
    expect(got.length).toBe(8);
    expect(got[5]!.theta).toBeCloseTo(Math.PI / 6, 6);
    expect(got[6]!.theta).toBeCloseTo(Math.PI / 3, 6);
  });

  it('a hold that outlasts any stall (a robot standing among walking people) hands its scans on frozen, not as motion unmeasured', () => {
    // The scans change every time (scanAt), the odometry stays put for 12 scans after moving.
    const odoms = [0, 1, 2, 3, 4, ...Array(12).fill(4), 5].map((k) => straight(k));
    const { got, kinds } = feedRecorded(odoms);
    expect(got.length).toBe(odoms.length);
    expect(kinds.slice(5, 13)).toEqual(Array(8).fill('measured'));
    expect(kinds).not.toContain('estimated');
  });

  it('odometry that never moved is no odometry: nothing is held', () => {
    const got = feed(Array.from({ length: 6 }, () => I()));
    expect(got.length).toBe(6);
  });
});
