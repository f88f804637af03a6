import { describe, expect, it } from 'vitest';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import { Rng } from '../../src/core/rng.js';
import { twistToWheels } from '../../src/core/drive.js';
import { scanToPoints, type Scan } from '../../src/core/types.js';
import { applySafety, DEFAULT_SAFETY, freeTravel, RecentObstacles } from '../../src/pilot/safety.js';

/** First contact by brute force: step the disc's centre along the arc (v, w) in 0.5 mm steps. */
function bruteFreeTravel(pts: number[], r: number, v: number, w: number, maxS = 3): number {
  const ds = 0.0005;
  for (let s = 0; s <= maxS; s += ds) {
    // The pose after s metres of the twist (v, w) held: t = s/|v|.
    const th = (w * s) / Math.abs(v);
    const cx = w === 0 ? Math.sign(v) * s : (v / w) * Math.sin(th);
    const cy = w === 0 ? 0 : (v / w) * (1 - Math.cos(th));
    for (let i = 0; i < pts.length; i += 2) if (Math.hypot(pts[i]! - cx, pts[i + 1]! - cy) <= r) return s;
  }
  return Infinity;
}

/** A 360-beam scan that sees nothing at all. */
function emptyScan(): Scan {
  return { stamp: 0, angleMin: 0, angleIncrement: (2 * Math.PI) / 360, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) };
}

/** A scan with one return per point (the nearest beam to its bearing), the rest empty. */
function scanOf(points: [number, number][]): Scan {
  const s = emptyScan();
  for (const [x, y] of points) {
    let a = Math.atan2(y, x);
    if (a < 0) a += 2 * Math.PI;
    s.ranges[Math.round(a / s.angleIncrement) % 360] = Math.hypot(x, y);
  }
  return s;
}

describe('safety layer: the arc the command drives', () => {
  it('free travel along an arc matches a brute-force sweep of the disc (random points and twists, forward and back)', () => {
    const rng = new Rng(7);
    const r = 0.18;
    for (let trial = 0; trial < 200; trial++) {
      const pts: number[] = [];
      for (let i = 0; i < 3; i++) {
        const a = rng.uniform(-Math.PI, Math.PI);
        const d = rng.uniform(0.2, 1.2);
        pts.push(d * Math.cos(a), d * Math.sin(a));
      }
      const v = rng.uniform(0.02, 0.3) * (rng.next() < 0.5 ? -1 : 1);
      const w = rng.next() < 0.2 ? 0 : rng.uniform(-1.5, 1.5);
      const brute = bruteFreeTravel(pts, r, v, w);
      const got = freeTravel(pts, r, v, w);
      if (!Number.isFinite(brute)) expect(got, `trial ${trial}`).toBeGreaterThan(3 - 0.002);
      else expect(got, `trial ${trial}`).toBeCloseTo(brute, 2);
    }
  });

  it('a robot creeping forward while it turns is stopped by a wall beside it that a straight corridor check misses', () => {
    // A wall point just ahead on the left, outside the straight corridor (|y| > 0.15 + 0.03 m).
    const wall: [number, number] = [0.08, 0.185];
    const scan = scanOf([wall]);
    const straight = applySafety(twistToWheels(0.2, 0, DEFAULT_ROBOT), scan, DEFAULT_ROBOT);
    expect(straight.action).toBeUndefined();
    const turning = applySafety(twistToWheels(0.2, 1, DEFAULT_ROBOT), scan, DEFAULT_ROBOT);
    expect(turning.action).toBe('slowed');
    const r = DEFAULT_ROBOT.bodyRadius + DEFAULT_SAFETY.margin;
    // The scan stores whole-beam bearings: compare with the point the scan holds.
    const held = Array.from(scanToPoints(scan));
    expect(turning.freeDistance).toBeCloseTo(bruteFreeTravel(held, r, 0.2, 1), 2);
  });
});

describe('safety layer: what earlier scans saw', () => {
  const limits = { distance: 0.2, angle: 0.5 };

  it('a wall end the latest scan misses (seen edge-on) still stops the robot: the last scans are remembered', () => {
    const memory = new RecentObstacles(DEFAULT_SAFETY.memoryScans, limits, DEFAULT_ROBOT.bodyRadius);
    // Seen 0.4 m ahead, then the robot drives 0.1 m forward per scan and the next scans miss it.
    memory.update(scanOf([[0.4, 0]]), { x: 0, y: 0, theta: 0 });
    memory.update(emptyScan(), { x: 0.1, y: 0, theta: 0 });
    const remembered = memory.update(emptyScan(), { x: 0.2, y: 0, theta: 0 });
    expect(remembered.length).toBe(2);
    expect(remembered[0]).toBeCloseTo(0.2, 3);
    expect(remembered[1]).toBeCloseTo(0, 3);
    const cmd = twistToWheels(0.25, 0, DEFAULT_ROBOT);
    expect(applySafety(cmd, emptyScan(), DEFAULT_ROBOT).action).toBeUndefined();
    const r = applySafety(cmd, emptyScan(), DEFAULT_ROBOT, DEFAULT_SAFETY, remembered);
    expect(r.action).toBeDefined();
    expect(r.freeDistance).toBeCloseTo(0.2 - DEFAULT_ROBOT.bodyRadius - DEFAULT_SAFETY.margin, 3);
  });

  it('forgets after its window, after a jump the robot cannot drive, and drops points inside the body', () => {
    const keepTwo = new RecentObstacles(2, limits, DEFAULT_ROBOT.bodyRadius);
    keepTwo.update(scanOf([[1, 0]]), { x: 0, y: 0, theta: 0 });
    expect(keepTwo.update(emptyScan(), { x: 0, y: 0, theta: 0 }).length).toBe(2);
    expect(keepTwo.update(emptyScan(), { x: 0, y: 0, theta: 0 }).length).toBe(2);
    expect(keepTwo.update(emptyScan(), { x: 0, y: 0, theta: 0 }).length).toBe(0);

    const jump = new RecentObstacles(5, limits, DEFAULT_ROBOT.bodyRadius);
    jump.update(scanOf([[1, 0]]), { x: 0, y: 0, theta: 0 });
    expect(jump.update(emptyScan(), { x: 1.5, y: 0, theta: 0 }).length).toBe(0);
    jump.update(scanOf([[1, 0]]), { x: 0, y: 0, theta: 0 });
    expect(jump.update(emptyScan(), { x: 0, y: 0, theta: 1.2 }).length).toBe(0);

    const inside = new RecentObstacles(5, limits, DEFAULT_ROBOT.bodyRadius);
    inside.update(scanOf([[0.3, 0]]), { x: 0, y: 0, theta: 0 });
    inside.update(emptyScan(), { x: 0.1, y: 0, theta: 0 });
    expect(inside.update(emptyScan(), { x: 0.2, y: 0, theta: 0 }).length).toBe(0);
  });
});
