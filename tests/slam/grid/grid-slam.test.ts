import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import type { OccupancyGrid } from '../../../src/core/types.js';
import { createSlam } from '../../../src/slam/index.js';
import { GridSlam, type GridSlamInfo } from '../../../src/slam/grid/index.js';
import { box, castScan, clutteredRoom, type Wall } from './synthetic.js';

interface Drive {
  truth: Pose2[];
  infos: GridSlamInfo[];
  slam: GridSlam;
}

/** Drives `path` (true poses, one per 0.2 s scan) with noisy odometry through `walls`. */
function drive(walls: Wall[], path: Pose2[], opts: { odomNoise?: number; odometry?: 'none' | 'noisy'; options?: Record<string, unknown>; seed?: number } = {}): Drive {
  const rng = new Rng(opts.seed ?? 1);
  const slam = new GridSlam(opts.options ?? {});
  let odom = { x: 0, y: 0, theta: 0 };
  const infos: GridSlamInfo[] = [];
  const noise = opts.odomNoise ?? 0.05;
  for (let k = 0; k < path.length; k++) {
    if (k > 0) {
      const step = between(path[k - 1]!, path[k]!);
      const d = Math.hypot(step.x, step.y) + Math.abs(step.theta);
      odom = compose(odom, {
        x: step.x * 1.02 + rng.gaussian(0, noise * d),
        y: step.y + rng.gaussian(0, noise * d * 0.3),
        theta: step.theta * 1.03 + rng.gaussian(0, noise * d),
      });
    }
    const scan = castScan(walls, path[k]!, { sigma: 0.01, rng, stamp: k * 0.2 });
    const pose = opts.odometry === 'none' ? { x: 0, y: 0, theta: 0 } : odom;
    infos.push(slam.update(scan, { stamp: k * 0.2, pose }).info as GridSlamInfo);
  }
  return { truth: path, infos, slam };
}

/** Error of the estimate after aligning its first pose with the truth's. */
function ate(est: Pose2[], truth: Pose2[]): number {
  const T = compose(truth[0]!, { x: 0, y: 0, theta: 0 });
  let s = 0;
  for (let i = 0; i < est.length; i++) {
    const p = compose(T, est[i]!);
    s += (p.x - truth[i]!.x) ** 2 + (p.y - truth[i]!.y) ** 2;
  }
  return Math.sqrt(s / est.length);
}

/** Loop around a point: radius r, n scans for a full turn (plus a bit so it re-enters the start). */
function loopPath(cx: number, cy: number, r: number, n: number, turns = 1.15): Pose2[] {
  const out: Pose2[] = [];
  for (let k = 0; k < n * turns; k++) {
    const a = (2 * Math.PI * k) / n;
    out.push({ x: cx + r * Math.sin(a), y: cy - r * Math.cos(a), theta: a });
  }
  return out;
}

/** Occupied cells (≥ 65 %) farther than `tol` from every wall. */
function strayOccupied(g: OccupancyGrid, walls: Wall[], toMap: Pose2, tol: number): number {
  let stray = 0;
  for (let iy = 0; iy < g.height; iy++) {
    for (let ix = 0; ix < g.width; ix++) {
      if (g.data[iy * g.width + ix]! < 65) continue;
      const p = compose(toMap, { x: g.originX + (ix + 0.5) * g.resolution, y: g.originY + (iy + 0.5) * g.resolution, theta: 0 });
      let best = Infinity;
      for (const [x1, y1, x2, y2] of walls) {
        const ex = x2 - x1;
        const ey = y2 - y1;
        const t = Math.max(0, Math.min(1, ((p.x - x1) * ex + (p.y - y1) * ey) / (ex * ex + ey * ey)));
        best = Math.min(best, Math.hypot(p.x - x1 - t * ex, p.y - y1 - t * ey));
      }
      if (best > tol) stray++;
    }
  }
  return stray;
}

describe('GridSlam engine', () => {
  const room = clutteredRoom();

  it('is what createSlam("grid") builds, and rejects unknown options clearly', () => {
    expect(createSlam('grid').name).toBe('grid');
    expect(() => new GridSlam({ resolutoin: 0.05 })).toThrow(/unknown grid SLAM parameter 'resolutoin' \(did you mean 'resolution'\?\)/);
    expect(() => new GridSlam({ resolution: 'fine' })).toThrow(/'resolution' must be a number/);
  });

  it('maps a room on a loop with drifting odometry: ATE < 3 cm, loop closed, one pose per scan', () => {
    const path = loopPath(1, 0.5, 1.1, 120);
    const { slam, infos, truth } = drive(room, path);
    const traj = slam.trajectory();
    expect(traj.length).toBe(path.length);
    expect(ate(traj, truth)).toBeLessThan(0.03);
    expect(infos[infos.length - 1]!.loopClosures).toBeGreaterThan(0);
    expect(infos.filter((i) => i.corrected).length).toBeGreaterThan(0.95 * path.length);
    // Info carries timings and scores.
    const last = infos[infos.length - 1]!;
    expect(last.elapsedMs).toBeGreaterThan(0);
    expect(last.score).toBeGreaterThan(0.5);
  });

  it('calibrates biased odometry online from long steps (distance +2 %, turn +3 %)', () => {
    // 0.29 m / 15° steps, three turns: enough least-squares information for both factors.
    const path = loopPath(1, 0.5, 1.1, 24, 3);
    // Off by default (params.ts says why): switched on with the ±10 % clamp.
    const { infos, slam, truth } = drive(room, path, { odomNoise: 0.01, options: { odomCalibrationMax: 0.1 } });
    const last = infos[infos.length - 1]!;
    expect(last.odometryScale).toBeGreaterThan(0.97);
    expect(last.odometryScale).toBeLessThan(0.99); // odometry says 1.02× the distance → 0.98
    expect(last.odometryTurnScale).toBeGreaterThan(0.96);
    expect(last.odometryTurnScale).toBeLessThan(0.985); // 1.03× the turn → 0.971
    expect(ate(slam.trajectory(), truth)).toBeLessThan(0.03);
    // Off (the default), the prediction uses raw odometry.
    const off = drive(room, path, { odomNoise: 0.01 });
    expect(off.infos[off.infos.length - 1]!.odometryScale).toBe(1);
  });

  it('exports a ROS-style grid: walls occupied, the inside free, the outside unknown', () => {
    const walls = box(-2, -2, 3, 2);
    const { slam } = drive(walls, loopPath(0.5, 0, 0.6, 40, 0.5));
    const g = slam.map.grid();
    expect(g.resolution).toBeCloseTo(0.05);
    const at = (x: number, y: number): number => g.data[Math.floor((y - g.originY) / g.resolution) * g.width + Math.floor((x - g.originX) / g.resolution)]!;
    // The map frame is the first pose: truth (0.5, -0.6, 0).
    const m = (x: number, y: number): [number, number] => [x - 0.5, y + 0.6];
    expect(at(...m(0.5, 0.5))).toBeLessThan(30); // free inside
    expect(at(...m(3.0, 0.0))).toBeGreaterThan(65); // the east wall
    expect(at(...m(-2.0, 0.3))).toBeGreaterThan(65); // the west wall
    for (const v of g.data) expect(v === -1 || (v >= 0 && v <= 100)).toBe(true);
    expect(g.data.some((v) => v === -1)).toBe(true);
    expect(slam.map.lines()).toEqual([]);
  });

  it('beams without a return clear only up to clearDistance and mark nothing occupied', () => {
    // Only a wall to the east; every other beam is NaN.
    const walls: Wall[] = [[2, -3, 2, 3]];
    const slam = new GridSlam({ clearDistance: 1.5 });
    const scan = castScan(walls, { x: 0, y: 0, theta: 0 }, { rangeMax: 6 });
    slam.update(scan, { stamp: 0, pose: { x: 0, y: 0, theta: 0 } });
    const g = slam.map.grid();
    const at = (x: number, y: number): number => {
      const ix = Math.floor((x - g.originX) / g.resolution);
      const iy = Math.floor((y - g.originY) / g.resolution);
      return ix < 0 || iy < 0 || ix >= g.width || iy >= g.height ? -1 : g.data[iy * g.width + ix]!;
    };
    expect(at(-1.0, 0)).toBeGreaterThanOrEqual(0); // cleared behind (no return)
    expect(at(-1.0, 0)).toBeLessThan(50);
    expect(at(-2.5, 0)).toBe(-1); // beyond the clear distance: unknown
    expect(at(2.02, 0)).toBeGreaterThan(50); // the wall
  });

  it('blind scans (no returns at all) keep odometry and neither corrupt the map nor split it', () => {
    const path = loopPath(1, 0.5, 0.8, 100, 0.5);
    const rng = new Rng(4);
    const slam = new GridSlam();
    const notes: string[] = [];
    let last: GridSlamInfo | null = null;
    let odom: Pose2 = { x: 0, y: 0, theta: 0 };
    let before: OccupancyGrid | null = null;
    let after: OccupancyGrid | null = null;
    const odomPoses: Pose2[] = [];
    const estimates: Pose2[] = [];
    for (let k = 0; k < path.length; k++) {
      // Odometry drifting as in drive(): 2 % long, 3 % over-turning, 5 % noise.
      if (k > 0) {
        const step = between(path[k - 1]!, path[k]!);
        const d = Math.hypot(step.x, step.y) + Math.abs(step.theta);
        odom = compose(odom, { x: step.x * 1.02 + rng.gaussian(0, 0.05 * d), y: step.y + rng.gaussian(0, 0.015 * d), theta: step.theta * 1.03 + rng.gaussian(0, 0.05 * d) });
      }
      const scan = castScan(room, path[k]!, { sigma: 0.01, rng, stamp: k * 0.2 });
      if (k >= 20 && k < 32) scan.ranges.fill(NaN);
      const u = slam.update(scan, { stamp: k * 0.2, pose: odom });
      last = u.info as GridSlamInfo;
      odomPoses.push(odom);
      estimates.push(u.pose);
      if (k >= 20 && k < 32) notes.push(u.info.note ?? '');
      if (k === 19) before = slam.map.grid();
      if (k === 31) after = slam.map.grid();
    }
    expect(notes.every((n) => /returns: scan not matched nor inserted/.test(n))).toBe(true);
    // Through the blackout the pose follows odometry: each step is odometry's step.
    for (let k = 21; k < 32; k++) {
      const e = between(estimates[k - 1]!, estimates[k]!);
      const o = between(odomPoses[k - 1]!, odomPoses[k]!);
      expect(Math.hypot(e.x - o.x, e.y - o.y), `scan ${k}`).toBeLessThan(1e-9);
      expect(Math.abs(e.theta - o.theta), `scan ${k}`).toBeLessThan(1e-9);
    }
    // Nothing was written into the map meanwhile: the grid after the last blind scan is the
    // grid before the first, cell by cell.
    expect(after!.width).toBe(before!.width);
    expect(after!.height).toBe(before!.height);
    expect([after!.originX, after!.originY]).toEqual([before!.originX, before!.originY]);
    let changed = 0;
    for (let i = 0; i < before!.data.length; i++) if (after!.data[i] !== before!.data[i]) changed++;
    expect(changed).toBe(0);
    // And once the scans come back the map is still the room's: no stray walls, one segment.
    expect(last!.segment).toBe(0);
    expect(ate(slam.trajectory(), path)).toBeLessThan(0.03);
    const g = slam.map.grid();
    expect(strayOccupied(g, room, path[0]!, 0.15)).toBeLessThan(0.02 * g.data.filter((v) => v >= 65).length);
  });

  it('maps a room from scans alone when odometry is identity (no wheels)', () => {
    const path = loopPath(1, 0.5, 0.8, 100, 1);
    const { slam, infos, truth } = drive(room, path, { odometry: 'none' });
    expect(infos[5]!.mode).toBe('scan-only');
    expect(ate(slam.trajectory(), truth)).toBeLessThan(0.05);
    const g = slam.map.grid();
    expect(strayOccupied(g, room, truth[0]!, 0.15)).toBeLessThan(0.02 * g.data.filter((v) => v >= 65).length);
  });

  it('reports an odometry jump and keeps both the pose and the map', () => {
    const path = loopPath(1, 0.5, 0.8, 100, 0.6);
    const rng = new Rng(2);
    const slam = new GridSlam();
    let warned = '';
    for (let k = 0; k < path.length; k++) {
      // Odometry = truth, except that from scan 30 on it is offset by a 3 m / 90° glitch.
      const glitch = k >= 30 ? { x: 3, y: -1, theta: Math.PI / 2 } : { x: 0, y: 0, theta: 0 };
      const o = compose(glitch, between(path[0]!, path[k]!));
      const u = slam.update(castScan(room, path[k]!, { sigma: 0.01, rng, stamp: k * 0.2 }), { stamp: k * 0.2, pose: o });
      if (u.info.warning) warned += u.info.warning;
    }
    expect(warned).toMatch(/odometry step of .* is not plausible/);
    const traj = slam.trajectory();
    expect(ate(traj, path)).toBeLessThan(0.03);
    const g = slam.map.grid();
    expect(strayOccupied(g, room, path[0]!, 0.15)).toBeLessThan(0.02 * g.data.filter((v) => v >= 65).length);
  });

  it('a robot picked up and put down elsewhere in the room re-localises without corrupting the map', () => {
    const a = loopPath(1, 0.5, 0.8, 100, 0.5);
    // Carried 1.6 m and turned 100° while odometry saw nothing (wheels in the air).
    const start = compose(a[a.length - 1]!, { x: 0, y: 0, theta: 0 });
    const dropped = { x: 0.0, y: 1.6, theta: start.theta + 1.75 };
    const b: Pose2[] = [];
    for (let k = 0; k < 30; k++) b.push(compose(dropped, { x: 0.02 * k, y: 0, theta: 0.01 * k }));
    const rng = new Rng(9);
    const slam = new GridSlam();
    let odom = { x: 0, y: 0, theta: 0 };
    const notes: string[] = [];
    const all = [...a, ...b];
    for (let k = 0; k < all.length; k++) {
      if (k > 0 && k !== a.length) odom = compose(odom, between(all[k - 1]!, all[k]!));
      const u = slam.update(castScan(room, all[k]!, { sigma: 0.01, rng, stamp: k * 0.2 }), { stamp: k * 0.2, pose: odom });
      notes.push(`${u.info.note ?? ''} ${u.info.warning ?? ''}`);
    }
    // The first scans after the drop did not match and were kept out of the map...
    expect(notes.slice(a.length, a.length + 3).join(' ')).toMatch(/not inserted/);
    // ...then the engine found itself again.
    expect(notes.join(' ')).toMatch(/re-localised/);
    const traj = slam.trajectory();
    const endErr = Math.hypot(...(() => {
      const p = compose(all[0]!, traj[traj.length - 1]!);
      const t = all[all.length - 1]!;
      return [p.x - t.x, p.y - t.y];
    })());
    expect(endErr).toBeLessThan(0.05);
    // The scans kept out of the map after the drop are reported where they were, too: moved with
    // the relocalisation, not left on the odometry's chain from before the carry (1.6 m, 100° off).
    for (let k = a.length; k < all.length; k++) {
      const est = between(traj[0]!, traj[k]!), tru = between(all[0]!, all[k]!);
      expect(Math.hypot(est.x - tru.x, est.y - tru.y)).toBeLessThan(0.05);
      expect(Math.abs(Math.atan2(Math.sin(est.theta - tru.theta), Math.cos(est.theta - tru.theta)))).toBeLessThan(0.03);
    }
    const g = slam.map.grid();
    expect(strayOccupied(g, room, all[0]!, 0.15)).toBeLessThan(0.02 * g.data.filter((v) => v >= 65).length);
  });

  it('does not close a loop between two identical rooms the robot knows are apart', () => {
    // Rooms A and B are exact copies 6 m apart (doors east and west, same furniture), joined by a
    // corridor; the robot drives A → corridor → B. B's scans match A's submaps perfectly 6 m away:
    // only the uncertainty-sized search window keeps that closure from being made.
    const roomAt = (dx: number): Wall[] => [
      [dx - 1.5, -1.5, dx + 1.5, -1.5],
      [dx - 1.5, 1.5, dx + 1.5, 1.5],
      [dx - 1.5, -1.5, dx - 1.5, -0.4],
      [dx - 1.5, 0.4, dx - 1.5, 1.5],
      [dx + 1.5, -1.5, dx + 1.5, -0.4],
      [dx + 1.5, 0.4, dx + 1.5, 1.5],
      [dx - 0.6, 0.6, dx + 0.2, 0.6],
      [dx + 0.7, -1.0, dx + 0.7, -0.3],
    ];
    const walls: Wall[] = [...roomAt(0), ...roomAt(6), [1.5, -0.4, 4.5, -0.4], [1.5, 0.4, 4.5, 0.4]];
    const path: Pose2[] = [];
    for (let k = 0; k <= 150; k++) path.push({ x: -0.8 + k * 0.05, y: -0.1, theta: 0.002 * k });
    const { slam } = drive(walls, path, { options: { closureEveryNodes: 1 } });
    const traj = slam.trajectory();
    // A false closure would pull B onto A: the trajectory would jump by metres and the map would smear.
    expect(ate(traj, path)).toBeLessThan(0.05);
    const g = slam.map.grid();
    expect(strayOccupied(g, walls, path[0]!, 0.15)).toBeLessThan(0.02 * g.data.filter((v) => v >= 65).length);
  });
});
