import { describe, expect, it } from 'vitest';
import { SeedSlam, DEFAULT_SEED_SLAM, type SeedSlamInfo } from '../../../src/slam/seed/index.js';
import { createSlam } from '../../../src/slam/index.js';
import { compose, between, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { absoluteTrajectoryError } from '../../../src/eval/index.js';
import { castScan, ROOM } from './room.js';

const deg = (r: number): number => (r * 180) / Math.PI;

describe('SeedSlam pose correction', () => {
  for (const correspondence of ['nearest', 'raycast'] as const) {
    for (const residual of ['line', 'point'] as const) {
      it(`recovers a known offset in a synthetic room (${correspondence}, ${residual} residuals, no prior)`, () => {
        // Point-to-point residuals slide slowly along walls: they need more re-associations.
        const slam = new SeedSlam({ priorEnabled: false, correspondence, residual, reassociations: residual === 'point' ? 20 : 6 });
        slam.update(castScan(ROOM, { x: 0, y: 0, theta: 0 }), { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
        // The robot really moved to (0.12, −0.08, 3°); odometry says it stood still.
        const truth = { x: 0.12, y: -0.08, theta: 0.05 };
        const u = slam.update(castScan(ROOM, truth, 360, 0.005, new Rng(1)), { stamp: 1, pose: { x: 0, y: 0, theta: 0 } });
        expect(u.info.corrected).toBe(true);
        // Line residuals land on the optimum; point residuals end a little short. Beam (raycast)
        // correspondences with point residuals, the thesis's literal scheme, barely see heading:
        // the ray-cast targets turn with the estimate (docs/seed-slam.md), so the heading stays
        // where odometry put it (0; measured 0.01°) and the 2.9° offset is left as it was.
        const literal = correspondence === 'raycast' && residual === 'point';
        const tolM = residual === 'line' ? 0.01 : 0.02;
        expect(Math.hypot(u.pose.x - truth.x, u.pose.y - truth.y)).toBeLessThan(tolM);
        if (literal) expect(Math.abs(deg(u.pose.theta))).toBeLessThan(0.5);
        else expect(Math.abs(deg(u.pose.theta - truth.theta))).toBeLessThan(residual === 'line' ? 0.3 : 0.5);
      });
    }
  }

  it('keeps odometry and says why when too few points match', () => {
    const slam = new SeedSlam();
    slam.update(castScan(ROOM.slice(0, 4), { x: 0, y: 0, theta: 0 }), { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
    // A different place: a lone wall 9 m away that the map has never seen.
    const u = slam.update(castScan([{ x1: 9, y1: -1, x2: 9, y2: 1 }], { x: 0, y: 0, theta: 0 }), { stamp: 1, pose: { x: 0.01, y: 0, theta: 0 } });
    expect(u.info.corrected).toBe(false);
    expect(u.info.note).toMatch(/too few matched points/);
    expect(u.pose).toEqual({ x: 0.01, y: 0, theta: 0 });
  });

  it('rejects a correction beyond its bound and keeps odometry', () => {
    const slam = new SeedSlam({ priorEnabled: false, maxCorrectionM: 0.02 });
    slam.update(castScan(ROOM, { x: 0, y: 0, theta: 0 }), { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
    const u = slam.update(castScan(ROOM, { x: 0.15, y: 0, theta: 0 }), { stamp: 1, pose: { x: 0, y: 0, theta: 0 } });
    expect(u.info.corrected).toBe(false);
    expect(u.info.note).toMatch(/beyond bound/);
    expect(u.pose).toEqual({ x: 0, y: 0, theta: 0 });
  });

  it('keeps odometry on a scan without walls', () => {
    const slam = new SeedSlam();
    slam.update(castScan(ROOM, { x: 0, y: 0, theta: 0 }), { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
    const empty = castScan([], { x: 0, y: 0, theta: 0 });
    const u = slam.update(empty, { stamp: 1, pose: { x: 0.05, y: 0, theta: 0 } });
    expect(u.info.corrected).toBe(false);
    expect(u.info.note).toMatch(/no wall segments/);
  });
});

describe('SeedSlam over a drive', () => {
  /** A loop around the pillar with biased, noisy odometry. */
  function drive(slam: SeedSlam): { truth: Pose2[]; odom: Pose2[]; est: Pose2[]; infos: SeedSlamInfo[] } {
    const rng = new Rng(7);
    const truth: Pose2[] = [], odom: Pose2[] = [], est: Pose2[] = [], infos: SeedSlamInfo[] = [];
    let t: Pose2 = { x: -1.5, y: -1, theta: 0 };
    let o: Pose2 = { ...t };
    const steps: Pose2[] = [];
    for (let k = 0; k < 4; k++) {
      for (let i = 0; i < 15; i++) steps.push({ x: 0.1, y: 0, theta: 0 });
      for (let i = 0; i < 8; i++) steps.push({ x: 0.02, y: 0, theta: Math.PI / 16 });
    }
    for (const [k, s] of steps.entries()) {
      if (k > 0) {
        t = compose(t, s);
        // 5 % too long, turns 4 % too big, plus noise: the drift `rumbo log corrupt` makes.
        o = compose(o, { x: s.x * 1.05 + rng.gaussian(0, 0.005), y: rng.gaussian(0, 0.002), theta: s.theta * 1.04 + rng.gaussian(0, 0.01) });
      }
      const u = slam.update(castScan(ROOM, t, 360, 0.01, rng), { stamp: k * 0.2, pose: o });
      truth.push(t);
      odom.push(o);
      est.push(u.pose);
      infos.push(u.info as SeedSlamInfo);
    }
    return { truth, odom, est, infos };
  }

  it('ends closer to the truth than odometry (ATE) and corrects most scans', () => {
    const slam = new SeedSlam();
    const { truth, odom, est, infos } = drive(slam);
    const ateSlam = absoluteTrajectoryError(est, truth).rmse;
    const ateOdom = absoluteTrajectoryError(odom, truth).rmse;
    expect(ateSlam).toBeLessThan(ateOdom / 3);
    expect(ateSlam).toBeLessThan(0.05);
    expect(infos.filter((i) => i.corrected).length).toBeGreaterThan(infos.length * 0.9);
    expect(slam.trajectory()).toHaveLength(truth.length);
  });

  it('builds a line map of the room and exposes the last scan\'s features', () => {
    const slam = new SeedSlam();
    const { infos } = drive(slam);
    const lines = slam.map.lines();
    expect(lines.length).toBeGreaterThanOrEqual(6);
    expect(lines.length).toBeLessThan(40);
    const last = infos[infos.length - 1]!;
    expect(last.features.segments.length).toBeGreaterThan(2);
    expect(last.features.clusters.length).toBeGreaterThan(0);
    expect(last.timings.correctionMs).toBeGreaterThanOrEqual(0);
    // The room is 6 m long.
    const longest = Math.max(...lines.map((l) => Math.hypot(l.x2 - l.x1, l.y2 - l.y1)));
    expect(longest).toBeGreaterThan(5.5);
    expect(longest).toBeLessThan(6.3);
  });

  it('rasterises the map: walls occupied, seen floor free, the rest unknown', () => {
    const slam = new SeedSlam();
    drive(slam);
    const g = slam.map.grid();
    const at = (x: number, y: number): number => {
      // The map frame is the odometry frame of the first scan, here the room's.
      const ix = Math.floor((x - g.originX) / g.resolution), iy = Math.floor((y - g.originY) / g.resolution);
      return g.data[iy * g.width + ix]!;
    };
    const near = (x: number, y: number, v: number): boolean => {
      for (let dx = -2; dx <= 2; dx++) for (let dy = -2; dy <= 2; dy++) if (at(x + dx * g.resolution, y + dy * g.resolution) === v) return true;
      return false;
    };
    expect(near(0, -2, 100)).toBe(true); // bottom wall
    expect(near(3, 0, 100)).toBe(true); // right wall
    expect(at(-1, 0)).toBe(0); // open floor
    expect(new Set(g.data).has(-1)).toBe(true);
    expect(slam.map.grid()).toBe(g); // cached until the map changes
  });

  it('is what createSlam("seed") builds, and rejects unknown parameters', () => {
    expect(createSlam('seed').name).toBe('seed');
    expect(() => new SeedSlam({ gateStrat: 1 })).toThrow(/unknown seed SLAM parameter 'gateStrat'/);
    expect(DEFAULT_SEED_SLAM.correspondence).toBe('nearest');
  });
});

describe('odometry composition used by the prediction', () => {
  it('predicts by the odometry increment from the last estimate', () => {
    const slam = new SeedSlam();
    slam.update(castScan(ROOM, { x: 0, y: 0, theta: 0 }), { stamp: 0, pose: { x: 5, y: 5, theta: 1 } });
    const o2 = compose({ x: 5, y: 5, theta: 1 }, { x: 0.1, y: 0, theta: 0 });
    const u = slam.update(castScan(ROOM, { x: 0.1, y: 0, theta: 0 }), { stamp: 1, pose: o2 });
    const d = between({ x: 5, y: 5, theta: 1 }, o2);
    expect(Math.hypot(d.x, d.y)).toBeCloseTo(0.1, 9);
    expect(Math.hypot(u.pose.x - compose({ x: 5, y: 5, theta: 1 }, d).x, u.pose.y - compose({ x: 5, y: 5, theta: 1 }, d).y)).toBeLessThan(0.02);
  });
});

describe('SeedSlam.featuresOf: the features it used, for views to draw', () => {
  it('gives the very features update() used for its last scan, and none for any other', () => {
    const slam = new SeedSlam();
    const first = castScan(ROOM, { x: 0, y: 0, theta: 0 });
    slam.update(first, { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
    const second = { ...castScan(ROOM, { x: 0.1, y: 0, theta: 0.02 }), stamp: 0.2 };
    const u = slam.update(second, { stamp: 0.2, pose: { x: 0.1, y: 0, theta: 0.02 } });
    const used = (u.info as SeedSlamInfo).features;
    expect(used.segments.length).toBeGreaterThan(3);
    expect(slam.featuresOf(second)).toBe(used);
    // A copy of the scan (the Pilot posts copies) is the same scan.
    expect(slam.featuresOf({ ...second, ranges: second.ranges.slice() })).toBe(used);
    expect(slam.featuresOf(first)).toBeNull();
    // A caller that reuses its buffer for the next revolution gets nothing stale.
    second.ranges[10] = second.ranges[10]! + 0.5;
    expect(slam.featuresOf(second)).toBeNull();
  });
});
