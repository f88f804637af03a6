import { describe, expect, it } from 'vitest';
import { deskewedPoints, deskewScan, motionTwist, twistPose, type PlanarTwist } from '../../src/core/deskew.js';
import { compose, type Pose2 } from '../../src/core/pose.js';
import { beamTimeOffset, scanToPoints, type Scan } from '../../src/core/types.js';

/** A square room [−h, h]²: distance from (x, y) along direction a to its wall (from inside). */
function castSquare(h: number, x: number, y: number, a: number): number {
  const dx = Math.cos(a), dy = Math.sin(a);
  const tx = dx > 0 ? (h - x) / dx : dx < 0 ? (-h - x) / dx : Infinity;
  const ty = dy > 0 ? (h - y) / dy : dy < 0 ? (-h - y) / dy : Infinity;
  return Math.min(tx, ty);
}

function wallDistance(h: number, x: number, y: number): number {
  return Math.min(Math.abs(h - Math.abs(x)), Math.abs(h - Math.abs(y)));
}

/**
 * One revolution of `beams` beams over `period` s of a robot moving at constant `twist`,
 * ending at `end` (world), each beam cast from the pose at its own time: what a spinning
 * LDS on a moving robot measures. Written out here, independently of src/core/deskew.ts.
 */
function sweptScan(h: number, end: Pose2, twist: PlanarTwist | ((tau: number) => PlanarTwist), opts: { beams?: number; period?: number; cw?: boolean; angleMin?: number; fov?: number } = {}): Scan {
  const at = typeof twist === 'function' ? twist : () => twist;
  const n = opts.beams ?? 360;
  const period = opts.period ?? 0.2;
  const fov = opts.fov ?? 2 * Math.PI;
  const dt = period / n;
  const scan: Scan = {
    stamp: 10,
    angleMin: opts.angleMin ?? 0,
    angleIncrement: fov / n,
    rangeMin: 0.05,
    rangeMax: 20,
    ranges: new Float32Array(n),
    timeIncrement: opts.cw ? -dt : dt,
    scanTime: period,
  };
  for (let i = 0; i < n; i++) {
    // Integrate the arc by small Euler steps back from the end: a different road to the same poses.
    const tau = beamTimeOffset(scan, i);
    const steps = 2000;
    let p: Pose2 = { x: 0, y: 0, theta: 0 };
    for (let k = 0; k < steps; k++) {
      const d = tau / steps;
      const tw = at((k + 0.5) * d);
      const mid = p.theta + (tw.w * d) / 2;
      p = { x: p.x + (tw.vx * Math.cos(mid) - tw.vy * Math.sin(mid)) * d, y: p.y + (tw.vx * Math.sin(mid) + tw.vy * Math.cos(mid)) * d, theta: p.theta + tw.w * d };
    }
    const w = compose(end, p);
    scan.ranges[i] = castSquare(h, w.x, w.y, w.theta + scan.angleMin + i * scan.angleIncrement);
  }
  return scan;
}

/** Largest distance of the points (robot frame at the stamp, placed at `end`) from the room's walls [m]. */
function worstWallError(h: number, end: Pose2, xy: Float64Array): number {
  let worst = 0;
  for (let k = 0; k < xy.length; k += 2) {
    const c = Math.cos(end.theta), s = Math.sin(end.theta);
    const x = end.x + c * xy[k]! - s * xy[k + 1]!;
    const y = end.y + s * xy[k]! + c * xy[k + 1]!;
    worst = Math.max(worst, wallDistance(h, x, y));
  }
  return worst;
}

describe('deskewing a swept scan', () => {
  const end: Pose2 = { x: 0.3, y: -0.2, theta: 0.7 };

  it('puts the points of a robot turning at 2 rad/s in a square room back on the walls within 1 cm', () => {
    const twist = { vx: 0, vy: 0, w: 2 };
    const scan = sweptScan(2, end, twist);
    const raw = worstWallError(2, end, scanToPoints(scan));
    const fixed = worstWallError(2, end, deskewedPoints(scan, twist));
    // 0.4 rad over the revolution: the raw scan is off by decimetres.
    expect(raw).toBeGreaterThan(0.3);
    expect(fixed).toBeLessThan(0.01);
    expect(fixed).toBeLessThan(1e-4);
  });

  it('undoes an arc (driving while turning), a clockwise sensor and a 180° scan too', () => {
    const cases = [
      { twist: { vx: 0.3, vy: 0, w: 1.5 }, opts: {} },
      { twist: { vx: 0.3, vy: 0, w: -1.5 }, opts: { cw: true } },
      { twist: { vx: 0.25, vy: 0.02, w: 0.8 }, opts: { beams: 181, fov: Math.PI, angleMin: -Math.PI / 2, period: 0.0133 * 2 } },
    ];
    for (const { twist, opts } of cases) {
      const scan = sweptScan(2.5, end, twist, opts);
      expect(worstWallError(2.5, end, scanToPoints(scan))).toBeGreaterThan(0.01);
      expect(worstWallError(2.5, end, deskewedPoints(scan, twist))).toBeLessThan(1e-4);
    }
  });

  it('undoes a motion that changes through the revolution: the wheels ramping up', () => {
    // From standing to 2 rad/s and 0.1 m/s within the 0.2 s: the mean is half, the change 10 rad/s² and 0.5 m/s².
    const accel = { vx: 0.5, vy: 0, w: 10 };
    const mean = { vx: 0.05, vy: 0, w: 1 };
    const scan = sweptScan(2, end, (tau) => ({ vx: mean.vx + accel.vx * (tau + 0.1), vy: 0, w: mean.w + accel.w * (tau + 0.1) }));
    const constant = worstWallError(2, end, deskewedPoints(scan, mean));
    const ramped = worstWallError(2, end, deskewedPoints(scan, mean, Infinity, accel));
    expect(constant).toBeGreaterThan(0.01);
    expect(ramped).toBeLessThan(1e-3);
    // The same as a scan.
    const pts = scanToPoints(deskewScan(scan, mean, accel));
    const errors: number[] = [];
    for (let k = 0; k < pts.length; k += 2) errors.push(worstWallError(2, end, Float64Array.of(pts[k]!, pts[k + 1]!)));
    errors.sort((a, b) => a - b);
    expect(errors[errors.length - 9]!).toBeLessThan(1e-3);
  });

  it('with the wrong motion it is as wrong as the motion: a still robot stays put, the real motion fixes it', () => {
    const scan = sweptScan(2, end, { vx: 0, vy: 0, w: 0 });
    expect(worstWallError(2, end, deskewedPoints(scan, { vx: 0, vy: 0, w: 0 }))).toBeLessThan(1e-5);
    expect(worstWallError(2, end, deskewedPoints(scan, { vx: 0, vy: 0, w: 1.5 }))).toBeGreaterThan(0.2);
  });

  it('as a scan: the same beams, on the walls but where a beam cuts a corner, instantaneous', () => {
    const twist = { vx: 0.3, vy: 0, w: -2 };
    const scan = sweptScan(2, end, twist);
    const out = deskewScan(scan, twist);
    expect(out.timeIncrement).toBe(0);
    expect([out.angleMin, out.angleIncrement, out.ranges.length, out.stamp]).toEqual([scan.angleMin, scan.angleIncrement, 360, scan.stamp]);
    const pts = scanToPoints(out);
    const errors: number[] = [];
    for (let k = 0; k < pts.length; k += 2) errors.push(worstWallError(2, end, Float64Array.of(pts[k]!, pts[k + 1]!)));
    errors.sort((a, b) => a - b);
    // On a wall the chord between two neighbouring points is the wall; the 4 corners cut by a beam's chord.
    expect(errors[errors.length - 9]!).toBeLessThan(1e-4);
    expect(errors[errors.length - 1]!).toBeLessThan(0.015);
    // Turning against the spin leaves a wedge the revolution never saw (0.4 rad of 2π), the rest is covered.
    const seen = out.ranges.filter((r) => Number.isFinite(r)).length;
    expect(seen).toBeGreaterThan(360 * 0.9);
    expect(seen).toBeLessThan(360 - 15);
    // An instantaneous scan is already deskewed.
    const still = { ...scan, timeIncrement: 0 };
    expect(deskewScan(still, twist)).toBe(still);
  });

  it('as a scan, keeps the nearer surface where two overlap and does not bridge a depth jump', () => {
    // Turning with the spin: the revolution's end sees again what its start saw (0.4 rad of overlap).
    const twist = { vx: 0, vy: 0, w: 2 };
    const scan = sweptScan(2, end, twist);
    // A post in front of the far wall, seen by a few beams: the ranges jump there.
    for (let i = 100; i < 104; i++) scan.ranges[i] = 0.8;
    const out = deskewScan(scan, twist);
    const rangesNear = Array.from(out.ranges).filter((r) => r < 1);
    expect(rangesNear.length).toBeGreaterThan(2);
    expect(Math.max(...rangesNear)).toBeLessThan(0.81);
    // Nothing between the post and the wall behind it: no range between 0.81 m and the wall's.
    const wallNear = Math.min(...Array.from(out.ranges).filter((r) => r > 0.81));
    expect(wallNear).toBeGreaterThan(1.5);
    // Every direction is covered but at the post's two edges, which no chord may cross.
    const holes = Array.from(out.ranges.keys()).filter((j) => !Number.isFinite(out.ranges[j]!));
    expect(holes.length).toBeLessThanOrEqual(2);
    for (const j of holes) expect(Math.min(...[99, 104].map((e) => Math.abs(j - e)))).toBeLessThanOrEqual(25);
  });

  it('motionTwist and twistPose are inverse: the SE(2) log and exp', () => {
    for (const m of [{ x: 0.05, y: 0.001, theta: 0.3 }, { x: -0.02, y: 0.01, theta: -1e-9 }, { x: 0, y: 0, theta: 2.5 }]) {
      const t = motionTwist(m, 0.2);
      const back = twistPose(t, 0.2);
      expect(back.x).toBeCloseTo(m.x, 12);
      expect(back.y).toBeCloseTo(m.y, 12);
      expect(back.theta).toBeCloseTo(m.theta, 12);
    }
  });
});
