/**
 * Issue 16 with issue 10's odometry faults: deskewing takes the robot's motion over each
 * revolution from the odometry, and real odometry stalls, catches up in one step, slips and
 * lies about turns. A scan deskewed with such a motion must not come out worse than the raw
 * (swept) scan. Judged against the truth: each scan's points placed at the true pose at its
 * stamp, their distance to the scene's walls, raw and as the engine received it.
 */
import { describe, expect, it } from 'vitest';
import type { SlamEngine } from '../../src/core/contracts.js';
import { between, compose, type Pose2 } from '../../src/core/pose.js';
import { Rng } from '../../src/core/rng.js';
import { pointSegmentDistanceSq } from '../../src/core/segment.js';
import { scanToPoints, type Odometry, type Scan } from '../../src/core/types.js';
import { getPreset } from '../../src/scene/presets.js';
import type { Wall } from '../../src/scene/types.js';
import type { MotionSource } from '../../src/core/scan-motion.js';
import { FAULT_PROFILES, OdometryFaultInjector, type FaultEvent } from '../../src/sim/odometry-faults.js';
import { SimRobot } from '../../src/sim/sim-robot.js';
import { DeskewingSlam } from '../../src/slam/deskewing.js';
import { GridSlam } from '../../src/slam/grid/index.js';
import { StallSmoother } from '../../src/slam/stall-smoother.js';

interface Sample {
  scan: Scan;
  odometry: Odometry;
  truth: Pose2;
  events: FaultEvent[];
}

/**
 * Issue 16's drive, shortened (8 × (2 s at 0.25 m/s, 2.5 s turning in place at 1.5 rad/s)) in
 * the office with swept scans, its odometry through the profile's faults (and its turn scale
 * error, the part of "rotation that lies" a stream filter cannot add).
 */
function faultyRun(profile: 'stall' | 'real', seed: number): Sample[] {
  const scene = getPreset('office')!;
  const robot = new SimRobot(scene, { seed, motionDistortion: true });
  const p = FAULT_PROFILES[profile];
  // Four times the profile's rates: a drive of 35 s meets each fault several times.
  const dosed = Object.fromEntries(Object.entries(p.faults).map(([k, v]) => [k, k.endsWith('Rate') ? 4 * v : v]));
  const faults = new OdometryFaultInjector(dosed, new Rng(seed + 100));
  const turnScale = 1 + ('turnScaleError' in p.drift ? p.drift.turnScaleError : 0);
  const out: Sample[] = [];
  let lastIn: Pose2 | null = null;
  let scaled: Pose2 = { x: 0, y: 0, theta: 0 };
  for (let k = 0; k < 8 * 22; k++) {
    const phase = k % 22;
    robot.drive(phase < 10 ? { left: 0.25, right: 0.25 } : { left: -0.15, right: 0.15 });
    const s = robot.nextSync();
    if (s.kind !== 'scan') throw new Error(s.reason);
    if (lastIn) {
      const u = between(lastIn, s.odometry.pose);
      scaled = compose(scaled, { ...u, theta: u.theta * turnScale });
    }
    lastIn = { ...s.odometry.pose };
    const f = faults.next({ stamp: s.scan.stamp, odom: scaled, ranges: s.scan.ranges });
    if (!f) continue;
    out.push({ scan: { ...s.scan, stamp: f.stamp, ranges: f.ranges }, odometry: { stamp: f.stamp, pose: f.odom }, truth: s.truth!.pose, events: f.events });
  }
  return out;
}

/** Mean distance [m] of the scan's points, placed at `pose`, to the nearest wall; each capped at 0.3 m (a dropout or a door is not skew). */
function wallError(scan: Scan, pose: Pose2, walls: Wall[]): number {
  const pts = scanToPoints(scan, 8);
  const c = Math.cos(pose.theta), s = Math.sin(pose.theta);
  let sum = 0;
  for (let i = 0; i < pts.length; i += 2) {
    const x = pose.x + c * pts[i]! - s * pts[i + 1]!, y = pose.y + s * pts[i]! + c * pts[i + 1]!;
    let best = 0.09;
    for (const w of walls) best = Math.min(best, pointSegmentDistanceSq(x, y, w[0], w[1], w[2], w[3]));
    sum += Math.sqrt(best);
  }
  return sum / Math.max(1, pts.length / 2);
}

/** What GridSlam was given for a scan, and which motion DeskewingSlam deskewed it with. */
interface Received {
  scan: Scan;
  source: MotionSource | undefined;
}

/** Runs GridSlam behind DeskewingSlam, that behind `outer` (or nothing), and returns what GridSlam received, by stamp. */
function received(samples: Sample[], outer: ((e: SlamEngine) => SlamEngine) | null): Map<number, Received> {
  const grid = new GridSlam();
  const seen = new Map<number, Received>();
  const recorder: SlamEngine = {
    name: grid.name,
    map: grid.map,
    update: (scan, odometry) => {
      seen.set(scan.stamp, { scan, source: undefined });
      return grid.update(scan, odometry);
    },
    pose: () => grid.pose(),
    trajectory: () => grid.trajectory(),
  };
  const deskewing = new DeskewingSlam(recorder);
  const spy: SlamEngine = {
    name: deskewing.name,
    map: deskewing.map,
    update: (scan, odometry) => {
      const u = deskewing.update(scan, odometry);
      const r = seen.get(scan.stamp);
      if (r) r.source = (u.info.deskew as { source: MotionSource } | undefined)?.source;
      return u;
    },
    pose: () => deskewing.pose(),
    trajectory: () => deskewing.trajectory(),
  };
  const slam = outer ? outer(spy) : spy;
  for (const s of samples) slam.update(s.scan, s.odometry);
  return seen;
}

const ODOMETRY_FAULTS: FaultEvent[] = ['stall', 'catch-up', 'slip-spin', 'slip-push', 'stamp-back'];

describe('deskewing with faulty odometry (issue 10 faults on issue 16 swept scans)', () => {
  const walls = getPreset('office')!.walls;
  for (const profile of ['stall', 'real'] as const) {
    const samples = faultyRun(profile, 3);
    for (const [how, outer, gain] of [
      ['deskewing alone', null, 0.9],
      ['behind the stall smoother (createSlam)', (e: SlamEngine) => new StallSmoother(e), 0.5],
    ] as const) {
      it(`${profile}, ${how}: odometry it does not believe never makes a scan worse; the faulted scans come out better`, () => {
        const seen = received(samples, outer);
        let faulted = 0, distrusted = 0, rawSum = 0, deskewedSum = 0, worstDistrusted = -Infinity;
        for (const s of samples) {
          const d = seen.get(s.scan.stamp);
          // A repeated scan shows the last revolution, not this pose: no truth to judge it by.
          if (!d || s.events.includes('repeat')) continue;
          expect(d.scan.timeIncrement ?? 0).toBe(0);
          const raw = wallError(s.scan, s.truth, walls);
          const deskewed = wallError(d.scan, s.truth, walls);
          // Deskewed with the least motion the robot can be making, or standing still on a frozen
          // odometry (which DeskewingSlam sees itself when nothing smooths it): at most 2 mm worse
          // (the resampling's millimetre, and a trusted motion that was itself off by a few mm/s,
          // as after a repeated scan), where the raw scans of a turn are 10 cm off.
          if (d.source === 'previous' || d.source === 'none' || (!outer && s.events.includes('stall'))) {
            distrusted++;
            worstDistrusted = Math.max(worstDistrusted, deskewed - raw);
          }
          if (s.events.some((e) => ODOMETRY_FAULTS.includes(e))) {
            faulted++;
            rawSum += raw;
            deskewedSum += deskewed;
          }
        }
        expect(faulted).toBeGreaterThan(10);
        expect(distrusted).toBeGreaterThan(0);
        expect(worstDistrusted).toBeLessThan(0.002);
        expect(deskewedSum).toBeLessThan(gain * rawSum);
      });
    }
  }
});
