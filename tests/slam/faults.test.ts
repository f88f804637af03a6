/**
 * SLAM on odometry that lies the way real hardware does (bench faults): a stall and its catch-up,
 * slip bursts, a base that turns 10 % wrong with noisy rotation, repeated and lost scans with
 * stamps going backwards, a pick-up, and odometry missing altogether. Each scenario is a drive
 * through a furnished room at a 5 Hz scanner's pace; the truth is known, so each test asks what a
 * user would see: the trajectory and the map stay right.
 */
import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../src/core/pose.js';
import { Rng } from '../../src/core/rng.js';
import type { OccupancyGrid } from '../../src/core/types.js';
import type { SlamEngine } from '../../src/core/contracts.js';
import { localError } from '../../src/eval/index.js';
import { createSlam } from '../../src/slam/index.js';
import { castScan, clutteredRoom, type Wall } from './grid/synthetic.js';

const room = clutteredRoom();

/**
 * A tour of the room at 5 Hz: steps of `speed` m per scan steering round a rounded rectangle;
 * `step(k)` may force scan k's step instead (a fast turn).
 */
function tour(n: number, speed = 0.06, seed = 1, step: (k: number) => Pose2 | null = () => null): Pose2[] {
  const rng = new Rng(seed);
  const out: Pose2[] = [{ x: -1.2, y: -0.6, theta: 0 }];
  for (let k = 1; k < n; k++) {
    const p = out[k - 1]!;
    // Steer toward the next corner of a 3.6 × 2.4 m loop inside the room, with a little wander.
    const corners = [
      { x: 2.4, y: -0.6 },
      { x: 2.4, y: 1.8 },
      { x: -1.2, y: 1.8 },
      { x: -1.2, y: -0.6 },
    ];
    const c = corners[Math.floor(k / 25) % 4]!;
    const want = Math.atan2(c.y - p.y, c.x - p.x);
    let d = want - p.theta;
    d = Math.atan2(Math.sin(d), Math.cos(d));
    const turn = Math.max(-0.3, Math.min(0.3, d)) + rng.gaussian(0, 0.01);
    out.push(compose(p, step(k) ?? { x: speed, y: 0, theta: turn }));
  }
  return out;
}

interface Sample {
  stamp: number;
  odom: Pose2 | null;
  truth: Pose2;
  /** Scan taken where (the truth). */
  scanAt: Pose2;
  /** The laser driver re-sent the last revolution: the very same ranges again. */
  repeat?: boolean;
}

/** Odometry with ordinary noise (σ a share of each step's motion, distance and turn), seeded. */
function noisyOdometry(path: Pose2[], seed = 3, o: { trans?: number; rot?: number; turnScale?: number } = {}): Pose2[] {
  const rng = new Rng(seed);
  const trans = o.trans ?? 0.02, rot = o.rot ?? 0.02, turnScale = o.turnScale ?? 1;
  const out: Pose2[] = [{ x: 0, y: 0, theta: 0 }];
  for (let k = 1; k < path.length; k++) {
    const s = between(path[k - 1]!, path[k]!);
    const m = Math.hypot(s.x, s.y) + Math.abs(s.theta);
    out.push(compose(out[k - 1]!, { x: s.x + rng.gaussian(0, trans * m), y: s.y, theta: s.theta * turnScale + rng.gaussian(0, rot * m) }));
  }
  return out;
}

function run(engine: SlamEngine, samples: Sample[], seed = 7): { est: Pose2[]; truth: Pose2[]; notes: string[] } {
  const rng = new Rng(seed);
  const notes: string[] = [];
  let last: Float32Array | null = null;
  for (const s of samples) {
    const scan = castScan(room, s.scanAt, { sigma: 0.01, rng, stamp: s.stamp });
    if (s.repeat && last) scan.ranges = last.slice();
    last = scan.ranges;
    const u = engine.update(scan, s.odom === null ? (null as never) : { stamp: s.stamp, pose: s.odom });
    notes.push(`${u.info.note ?? ''} ${u.info.warning ?? ''}`);
  }
  return { est: engine.trajectory(), truth: samples.map((s) => s.truth), notes };
}

/** Worst position error over scans [from, to) (all by default); the map frame starts at the first true pose. */
function worstError(est: Pose2[], truth: Pose2[], from = 0, to = est.length): number {
  const T = compose(truth[0]!, { x: 0, y: 0, theta: 0 });
  let worst = 0;
  for (let i = from; i < to; i++) {
    const p = compose(T, est[i]!);
    worst = Math.max(worst, Math.hypot(p.x - truth[i]!.x, p.y - truth[i]!.y));
  }
  return worst;
}

/** Occupied cells (≥ 65 %) farther than 15 cm from every wall, as a share of all occupied cells. */
function strayShare(g: OccupancyGrid, walls: Wall[], toWorld: Pose2): number {
  let stray = 0;
  let occ = 0;
  for (let iy = 0; iy < g.height; iy++) {
    for (let ix = 0; ix < g.width; ix++) {
      if (g.data[iy * g.width + ix]! < 65) continue;
      occ++;
      const p = compose(toWorld, { x: g.originX + (ix + 0.5) * g.resolution, y: g.originY + (iy + 0.5) * g.resolution, theta: 0 });
      let best = Infinity;
      for (const [x1, y1, x2, y2] of walls) {
        const ex = x2 - x1, ey = y2 - y1;
        const t = Math.max(0, Math.min(1, ((p.x - x1) * ex + (p.y - y1) * ey) / (ex * ex + ey * ey)));
        best = Math.min(best, Math.hypot(p.x - x1 - t * ex, p.y - y1 - t * ey));
      }
      if (best > 0.15) stray++;
    }
  }
  return occ ? stray / occ : 1;
}

const plain = (path: Pose2[], odom: Pose2[]): Sample[] => path.map((truth, k) => ({ stamp: k * 0.2, odom: odom[k]!, truth, scanAt: truth }));

describe('SLAM on faulty odometry', () => {
  it('a stall and its catch-up (4 frozen scans, then 0.47 m and 85° in one step) neither moves the pose nor tears the map', () => {
    // A fast robot (0.47 m/s, 1.48 rad/s while turning): the catch-up covers five such steps.
    const fast = { x: 0.1, y: 0, theta: (17.5 * Math.PI) / 180 };
    const path = tour(90, 0.06, 1, (k) => (k >= 38 && k < 50 ? fast : null));
    const odom = noisyOdometry(path);
    const samples = plain(path, odom);
    // Odometry holds at scan 42's report for scans 43–46, then 47 reports all five steps at once.
    const stall = 43;
    const dodge = between(odom[stall - 1]!, odom[stall + 4]!);
    expect(Math.hypot(dodge.x, dodge.y)).toBeGreaterThan(0.45);
    expect((Math.abs(dodge.theta) * 180) / Math.PI).toBeGreaterThan(80);
    for (let k = stall; k < stall + 4; k++) samples[k]!.odom = odom[stall - 1]!;
    for (const engine of [createSlam('grid'), createSlam('seed')]) {
      const r = run(engine, samples);
      const limit = engine.name === 'grid' ? 0.05 : 0.12;
      expect(worstError(r.est, r.truth), engine.name).toBeLessThan(limit);
      // The frozen scans were held and the caught-up motion spread over them (fixed-lag smoothing).
      for (let k = stall; k < stall + 4; k++) expect(r.notes[k]).toMatch(/held until it catches up/);
    }
    const grid = createSlam('grid');
    run(grid, samples);
    expect(strayShare(grid.map.grid(), room, path[0]!)).toBeLessThan(0.02);
  });

  it('a stall on a key-framed log (a scan per 0.3 m or 20°, a 20 s pause inside the stall): the spread guess is checked by the scans, not trusted', () => {
    // Logs of shared datasets keep a scan only when the robot moved enough, so their stamps are
    // irregular: spreading a catch-up by time puts most of it on the pause, where nothing moved.
    const fine = tour(300);
    const key: Sample[] = [];
    let t = 0;
    let last = fine[0]!;
    const odomFine = noisyOdometry(fine);
    for (let k = 0; k < fine.length; k++) {
      t += 0.2;
      const d = between(last, fine[k]!);
      if (k > 0 && Math.hypot(d.x, d.y) < 0.3 && Math.abs(d.theta) < 0.35) continue;
      // The robot stands for 20 s before its 12th key frame (no scan is logged while it stands).
      if (key.length === 12) t += 20;
      key.push({ stamp: t, odom: odomFine[k]!, truth: fine[k]!, scanAt: fine[k]! });
      last = fine[k]!;
    }
    // Frozen over key frames 10–14 (the pause between 11 and 12), caught up at 15.
    for (let k = 10; k < 15; k++) key[k]!.odom = key[9]!.odom;
    const held = between(key[9]!.truth, key[15]!.truth);
    expect(Math.hypot(held.x, held.y) + Math.abs(held.theta)).toBeGreaterThan(1.2);
    const r = run(createSlam('grid'), key);
    expect(worstError(r.est, r.truth)).toBeLessThan(0.08);
  });

  it('a stall over a turn on the spot that reverses (left, then back right, all frozen): each held scan where the scans put it', () => {
    // A key-framed pace (a scan per 30° of turn): the robot stops, turns 60° left and 90° back
    // right while the odometry repeats its last report, then drives on. The catch-up reports only
    // the net 30°, so neither the frozen report (standing still) nor constant velocity (turning on
    // the same way) is where the robot is: the scans must decide, in the frozen report's window.
    const turns = [0.5, 0.5, -0.5, -0.5, -0.5].map((t) => (t * Math.PI) / 3);
    const path = tour(80, 0.06, 2, (k) => (k >= 40 && k < 45 ? { x: 0, y: 0, theta: turns[k - 40]! } : null));
    const odom = noisyOdometry(path);
    const samples = plain(path, odom);
    for (let k = 40; k < 45; k++) samples[k]!.odom = odom[39]!;
    const r = run(createSlam('grid'), samples);
    const T = compose(r.truth[0]!, { x: 0, y: 0, theta: 0 });
    for (let k = 38; k < 48; k++) {
      const e = compose(T, r.est[k]!);
      const off = Math.abs(Math.atan2(Math.sin(e.theta - r.truth[k]!.theta), Math.cos(e.theta - r.truth[k]!.theta)));
      expect((off * 180) / Math.PI, `scan ${k}`).toBeLessThan(2);
    }
    expect(worstError(r.est, r.truth)).toBeLessThan(0.05);
  });

  it('slip bursts (a wheel spinning in place, the robot pushed sideways) do not carry the estimate or the map along', () => {
    const path = tour(140);
    const odom = noisyOdometry(path);
    // Bursts of 3 scans: a spinning wheel reports 4 cm and 20° a scan that never happened; later 10 cm a scan of sideways push goes unreported.
    const faulty: Pose2[] = [odom[0]!];
    for (let k = 1; k < odom.length; k++) {
      let step = between(odom[k - 1]!, odom[k]!);
      if (k >= 30 && k < 33) step = compose(step, { x: 0.04, y: 0, theta: 0.35 });
      if (k >= 90 && k < 93) step = compose(step, { x: 0, y: -0.1, theta: 0 });
      faulty.push(compose(faulty[k - 1]!, step));
    }
    // 12 cm unreported in each burst: the estimate strays by less than that, and is back within 4 cm 10 scans later.
    const grid = createSlam('grid');
    const r = run(grid, plain(path, faulty));
    expect(worstError(r.est, r.truth)).toBeLessThan(0.12);
    for (const after of [43, 103]) expect(worstError(r.est, r.truth, after, after + 20)).toBeLessThan(0.04);
    expect(strayShare(grid.map.grid(), room, path[0]!)).toBeLessThan(0.02);
    // SeedSlam has no relocalisation: a 60° phantom turn leaves it off, but far less than odometry.
    const seed = run(createSlam('seed'), plain(path, faulty));
    expect(worstError(seed.est, seed.truth)).toBeLessThan(worstError(faulty, path) / 2);
  });

  it('a base that turns 10 % wrong with rotation noise 5× its translation noise: local rotation error stays under 0.5°', () => {
    const path = tour(160);
    // Translation noise 5 %, rotation noise 25 % of the motion, and every turn 10 % too far.
    const odom = noisyOdometry(path, 5, { trans: 0.05, rot: 0.25, turnScale: 1.1 });
    const odoLocal = localError(odom, path).rot.mean;
    expect(odoLocal).toBeGreaterThan(1);
    const r = run(createSlam('grid'), plain(path, odom));
    expect(localError(r.est, r.truth).rot.mean).toBeLessThan(0.5);
    const s = run(createSlam('seed'), plain(path, odom));
    expect(localError(s.est, s.truth).rot.mean).toBeLessThan(odoLocal / 2);
  });

  it('repeated and lost scans, with stamps going backwards, are neither matched twice nor a reason to jump', () => {
    const path = tour(120);
    const odom = noisyOdometry(path);
    const all = plain(path, odom);
    const samples: Sample[] = [];
    for (let k = 0; k < all.length; k++) {
      if (k % 17 === 5) continue; // lost
      const s = { ...all[k]! };
      if (k % 13 === 7) s.repeat = true; // the driver re-sent the last revolution
      if (k % 11 === 3) s.stamp -= 0.25; // stamped before the previous scan
      samples.push(s);
    }
    for (const engine of [createSlam('grid'), createSlam('seed')]) {
      const r = run(engine, samples);
      expect(worstError(r.est, r.truth), engine.name).toBeLessThan(engine.name === 'grid' ? 0.05 : 0.1);
      if (engine.name === 'grid') expect(r.notes.filter((n) => /repeated scan/.test(n)).length).toBeGreaterThan(5);
    }
  });

  it('a repeated scan on a base that turns 10 % too far: its pose shares the odometry\'s error with the next matched scan, not all of it', () => {
    // Circling (0.06 m and 11.5° a scan): every turn reported 10 % too large, with little noise.
    const path = tour(160, 0.06, 1, () => ({ x: 0.06, y: 0, theta: 0.2 }));
    const odom = noisyOdometry(path, 5, { trans: 0.02, rot: 0.05, turnScale: 1.1 });
    const samples = plain(path, odom);
    const repeated = samples.map((_, k) => k).filter((k) => k % 9 === 4);
    for (const k of repeated) samples[k]!.repeat = true;
    const r = run(createSlam('grid'), samples);
    expect(r.notes.filter((n) => /repeated scan/.test(n)).length).toBe(repeated.length);
    // Rotation error of the steps into and out of each repeated scan: the scan cannot place
    // itself, so kept on the odometry alone it takes the whole error of the step in, and the
    // next match takes it back on the step out.
    const stepError = (est: Pose2[], k: number): number => {
      const e = between(est[k - 1]!, est[k]!).theta - between(path[k - 1]!, path[k]!).theta;
      return Math.abs(Math.atan2(Math.sin(e), Math.cos(e)));
    };
    let slam = 0, odo = 0;
    for (const k of repeated) {
      slam += stepError(r.est, k) + stepError(r.est, k + 1);
      odo += 2 * stepError(odom, k);
    }
    expect(odo / (2 * repeated.length)).toBeGreaterThan((0.5 * Math.PI) / 180);
    expect(slam).toBeLessThan(0.5 * odo);
  });

  it('picked up and carried 1.2 m with the wheels in the air: found again, the map unharmed', () => {
    const path = tour(150);
    const odom = noisyOdometry(path);
    const samples = plain(path, odom);
    // Scans 60–79 never arrive (carried), and odometry does not see that motion.
    const carried = between(odom[59]!, odom[80]!);
    expect(Math.hypot(carried.x, carried.y)).toBeGreaterThan(1);
    const fixed = samples.filter((_, k) => k < 60 || k >= 80).map((s, i, arr) => (i < 60 ? s : { ...s, odom: compose(arr[59]!.odom!, between(odom[80]!, s.odom!)) }));
    const grid = createSlam('grid');
    const r = run(grid, fixed);
    expect(r.notes.join(' ')).toMatch(/re-localised/);
    expect(worstError(r.est, r.truth, 70)).toBeLessThan(0.05);
    expect(strayShare(grid.map.grid(), room, path[0]!)).toBeLessThan(0.02);
  });

  it('carried 2 m and turned round, then put down: found at once, not taken for a stall', () => {
    const path = tour(160);
    const odom = noisyOdometry(path);
    const samples = plain(path, odom);
    // Scans 56–104 never arrive (carried round two corners); the odometry sees none of it.
    const [up, down] = [55, 105];
    const carried = between(path[up]!, path[down]!);
    expect(Math.hypot(carried.x, carried.y)).toBeGreaterThan(2);
    expect(Math.abs(carried.theta)).toBeGreaterThan(2.5);
    const fixed = samples.filter((_, k) => k <= up || k >= down).map((s, i, arr) => (i <= up ? s : { ...s, odom: compose(arr[up]!.odom!, between(odom[down]!, s.odom!)) }));
    const grid = createSlam('grid');
    const r = run(grid, fixed);
    // The put-down scan is not held as the start of a stall (the next ordinary step is no catch-up).
    expect(r.notes[up + 1]).not.toMatch(/held until it catches up/);
    expect(r.notes.join(' ')).not.toMatch(/started map segment/);
    expect(worstError(r.est, r.truth, up + 4)).toBeLessThan(0.05);
    expect(strayShare(grid.map.grid(), room, path[0]!)).toBeLessThan(0.02);
  });

  it('odometry missing altogether (all zeros, or not a number) runs on scans alone and says so', () => {
    const path = tour(80);
    for (const odom of [{ x: 0, y: 0, theta: 0 }, { x: NaN, y: NaN, theta: NaN }]) {
      const samples = path.map((truth, k) => ({ stamp: k * 0.2, odom, truth, scanAt: truth }));
      const g = run(createSlam('grid'), samples);
      expect(g.notes.join(' ')).toMatch(/no odometry/);
      expect(worstError(g.est, g.truth)).toBeLessThan(0.08);
      const s = run(createSlam('seed'), samples);
      for (const p of s.est) expect(Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isFinite(p.theta)).toBe(true);
      expect(s.notes.join(' ')).toMatch(/no odometry/);
    }
  });
});
