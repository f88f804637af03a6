import { describe, expect, it } from 'vitest';
import { RunState } from '../../src/ui/run/run-state.js';
import { featureData, FrameBuilder, scanFeatures } from '../../src/ui/run/frame-builder.js';
import { SeedSlam, type SeedSlamInfo } from '../../src/slam/seed/index.js';
import { createSlam } from '../../src/slam/index.js';
import { extractFeatures } from '../../src/slam/features/extract.js';
import type { Scan } from '../../src/core/types.js';
import { castScan, ROOM } from '../slam/seed/room.js';
import { trajectoryTsv, trajectoryTum } from '../../src/ui/share/exports.js';
import { parseTum } from '../../src/io/tum/index.js';
import { compose } from '../../src/core/pose.js';
import { evoAccepts } from '../io/tum/evo-grammar.js';
import type { FrameMsg } from '../../src/ui/run/protocol.js';

const metrics = { time: 0, scans: 0, collisions: 0, slamMs: 0, slamMeanMs: 0, pathLengthM: 0 };
const base = { mode: 'sim' as const, running: true, estPose: { x: 0, y: 0, theta: 0 }, odomPose: { x: 0, y: 0, theta: 0 } };

describe('worker frames → page state', () => {
  it('the page rebuilds the full trajectory from throttled deltas, and restarts on reset', () => {
    const fb = new FrameBuilder();
    const run = new RunState();
    for (let i = 0; i < 5; i++) fb.add({ time: i * 0.2, stamp: i * 0.2, est: { x: i, y: 0, theta: 0 }, odom: { x: i, y: 0.1, theta: 0 }, truthWorld: { x: i, y: -0.1, theta: 0 }, poseErrorM: 0.1 * i });
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    for (let i = 5; i < 8; i++) fb.add({ time: i * 0.2, stamp: i * 0.2, est: { x: i, y: 0, theta: 0 }, odom: { x: i, y: 0.1, theta: 0 }, truthWorld: { x: i, y: -0.1, theta: 0 }, poseErrorM: 0.1 * i });
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    expect(run.times.length).toBe(8);
    expect(Array.from(run.est.view().filter((_, k) => k % 3 === 0))).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
    expect(fb.ateM).toBeCloseTo(Math.sqrt([0, 1, 2, 3, 4, 5, 6, 7].reduce((s, e) => s + (0.1 * e) ** 2, 0) / 8), 12);
    fb.reset();
    fb.add({ time: 0, stamp: 0, est: { x: 9, y: 9, theta: 1 }, odom: { x: 9, y: 9, theta: 1 } });
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    expect(run.times.length).toBe(1);
    expect(Array.from(run.est.view())).toEqual([9, 9, 1]);
  });

  it('keeps the last map when a frame carries none', () => {
    const run = new RunState();
    const grid = { resolution: 0.05, originX: 0, originY: 0, width: 1, height: 1, data: Int8Array.from([100]) };
    const empty = { from: 0, est: new Float64Array(), odom: new Float64Array(), truth: new Float64Array(), t: new Float64Array(), stamp: new Float64Array(), err: new Float64Array() };
    const f: FrameMsg = { type: 'frame', ...base, traj: empty, metrics, outcome: { kind: 'running' }, grid, lines: Float64Array.from([0, 0, 1, 1]) };
    run.apply(f);
    const v = run.gridVersion;
    run.apply({ ...f, grid: undefined, lines: undefined });
    expect(run.grid).toBe(grid);
    expect(run.gridVersion).toBe(v);
    expect(Array.from(run.lines)).toEqual([0, 0, 1, 1]);
  });

  it('exports the trajectory as TSV: index stamp x y theta first', () => {
    const fb = new FrameBuilder();
    const run = new RunState();
    fb.add({ time: 0, stamp: 0, est: { x: 0, y: 0, theta: 0 }, odom: { x: 0, y: 0, theta: 0 }, truthWorld: { x: 1, y: 1, theta: 0 }, poseErrorM: 0 });
    fb.add({ time: 0.2, stamp: 0.2, est: { x: 0.05, y: 0.01, theta: 0.1 }, odom: { x: 0.06, y: 0, theta: 0.1 }, truthWorld: { x: 1.05, y: 1, theta: 0.1 }, poseErrorM: 0.01 });
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    const lines = trajectoryTsv(run).trim().split('\n');
    expect(lines[0]!.startsWith('# index\tstamp\tx\ty\ttheta')).toBe(true);
    expect(lines).toHaveLength(3);
    expect(lines[2]!.split('\t').slice(0, 5)).toEqual(['1', '0.2000', '0.0500', '0.0100', '0.1000']);
    expect(lines[2]!.split('\t')).toHaveLength(11);
  });

  it('exports TUM for evo with the scans\' stamps: the estimate and, in simulation, the truth in the same map frame', () => {
    const fb = new FrameBuilder();
    const run = new RunState();
    // The map frame sits at the scene's start (2, 1, 90°) in the world.
    const start = { x: 2, y: 1, theta: Math.PI / 2 };
    const truthMap = [
      { x: 0, y: 0, theta: 0 },
      { x: 0.1, y: 0.02, theta: 0.05 },
      { x: 0.2, y: 0.05, theta: -3.1 },
    ];
    truthMap.forEach((t, i) => {
      const est = { x: t.x + 0.01, y: t.y, theta: t.theta };
      // A log's stamps are Unix times; the time since the start is a separate column.
      fb.add({ time: 0.2 * i, stamp: 1_700_000_000.2 + 0.2 * i, est, odom: est, truthWorld: compose(start, t), poseErrorM: 0.01 });
    });
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    const { estimate, truth } = trajectoryTum(run, start);
    for (const text of [estimate, truth!]) {
      const r = evoAccepts(text);
      expect(r.ok, r.ok ? '' : r.why).toBe(true);
    }
    const e = parseTum(estimate);
    const t = parseTum(truth!);
    [1_700_000_000.2, 1_700_000_000.4, 1_700_000_000.6].forEach((stamp, i) => expect(e[i]!.stamp).toBeCloseTo(stamp, 6));
    expect(t.map((p) => p.stamp)).toEqual(e.map((p) => p.stamp));
    expect(e[2]!.pose.x).toBeCloseTo(0.21, 6);
    truthMap.forEach((p, i) => {
      expect(t[i]!.pose.x).toBeCloseTo(p.x, 6);
      expect(t[i]!.pose.y).toBeCloseTo(p.y, 6);
      expect(Math.cos(t[i]!.pose.theta - p.theta)).toBeCloseTo(1, 9);
    });

    // A replayed log has no truth: the estimate only.
    const log = new RunState();
    const fl = new FrameBuilder();
    fl.add({ time: 0, stamp: 12.5, est: { x: 1, y: 2, theta: 0 }, odom: { x: 1, y: 2, theta: 0 } });
    log.apply(fl.build({ ...base, mode: 'replay' }, null, metrics, { kind: 'running' }, false).msg);
    const only = trajectoryTum(log, { x: 0, y: 0, theta: 0 });
    expect(only.truth).toBeNull();
    expect(parseTum(only.estimate)).toEqual([{ stamp: 12.5, pose: { x: 1, y: 2, theta: 0 } }]);
  });
});

describe('the clusters and segments the page draws', () => {
  const scan = (x: number, stamp: number): Scan => ({ ...castScan(ROOM, { x, y: 0, theta: 0 }), stamp });
  const odom = (x: number, stamp: number) => ({ stamp, pose: { x, y: 0, theta: 0 } });

  it('are the ones SeedSlam computed for that scan, not a second extraction', () => {
    const slam = new SeedSlam();
    slam.update(scan(0, 0), odom(0, 0));
    const s = scan(0.05, 0.2);
    const u = slam.update(s, odom(0.05, 0.2));
    expect(scanFeatures(s, slam)).toBe((u.info as SeedSlamInfo).features);
    const sent = new FrameBuilder().build({ ...base, scan: { ...s, ranges: s.ranges.slice() } }, slam, metrics, { kind: 'running' }, true).msg.features!;
    expect(sent).toEqual(featureData((u.info as SeedSlamInfo).features));
    // The page gets copies: transferring them leaves the engine's own arrays whole.
    expect(sent.points).not.toBe((u.info as SeedSlamInfo).features.points);
  });

  it('are extracted for engines that keep none, and for a replayed scan older than the engine’s last', () => {
    const grid = createSlam('grid', {});
    const s = scan(0, 0);
    grid.update(s, odom(0, 0));
    expect(scanFeatures(s, grid)).toEqual(extractFeatures(s));
    const seed = new SeedSlam();
    const older = scan(0, 0);
    seed.update(older, odom(0, 0));
    seed.update(scan(0.05, 0.2), odom(0.05, 0.2));
    expect(scanFeatures(older, seed)).toEqual(extractFeatures(older));
    expect(new FrameBuilder().build(base, null, metrics, { kind: 'running' }, true).msg.features).toBeUndefined();
  });
});
