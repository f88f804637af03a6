import { describe, expect, it } from 'vitest';
import { RunState } from '../../src/ui/run/run-state.js';
import { featureData, FrameBuilder, scanFeatures } from '../../src/ui/run/frame-builder.js';
import { SeedSlam, type SeedSlamInfo } from '../../src/slam/seed/index.js';
import { createSlam } from '../../src/slam/index.js';
import { extractFeatures } from '../../src/slam/features/extract.js';
import type { Scan } from '../../src/core/types.js';
import { castScan, ROOM } from '../slam/seed/room.js';
import { trajectoryTsv } from '../../src/ui/share/exports.js';
import type { FrameMsg } from '../../src/ui/run/protocol.js';

const metrics = { time: 0, scans: 0, collisions: 0, slamMs: 0, slamMeanMs: 0, pathLengthM: 0 };
const base = { mode: 'sim' as const, running: true, estPose: { x: 0, y: 0, theta: 0 }, odomPose: { x: 0, y: 0, theta: 0 } };

describe('worker frames → page state', () => {
  it('the page rebuilds the full trajectory from throttled deltas, and restarts on reset', () => {
    const fb = new FrameBuilder();
    const run = new RunState();
    for (let i = 0; i < 5; i++) fb.add(i * 0.2, { x: i, y: 0, theta: 0 }, { x: i, y: 0.1, theta: 0 }, { x: i, y: -0.1, theta: 0 }, 0.1 * i);
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    for (let i = 5; i < 8; i++) fb.add(i * 0.2, { x: i, y: 0, theta: 0 }, { x: i, y: 0.1, theta: 0 }, { x: i, y: -0.1, theta: 0 }, 0.1 * i);
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    expect(run.times.length).toBe(8);
    expect(Array.from(run.est.view().filter((_, k) => k % 3 === 0))).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
    expect(fb.ateM).toBeCloseTo(Math.sqrt([0, 1, 2, 3, 4, 5, 6, 7].reduce((s, e) => s + (0.1 * e) ** 2, 0) / 8), 12);
    fb.reset();
    fb.add(0, { x: 9, y: 9, theta: 1 }, { x: 9, y: 9, theta: 1 }, undefined, undefined);
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    expect(run.times.length).toBe(1);
    expect(Array.from(run.est.view())).toEqual([9, 9, 1]);
  });

  it('keeps the last map when a frame carries none', () => {
    const run = new RunState();
    const grid = { resolution: 0.05, originX: 0, originY: 0, width: 1, height: 1, data: Int8Array.from([100]) };
    const empty = { from: 0, est: new Float64Array(), odom: new Float64Array(), truth: new Float64Array(), t: new Float64Array(), err: new Float64Array() };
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
    fb.add(0, { x: 0, y: 0, theta: 0 }, { x: 0, y: 0, theta: 0 }, { x: 1, y: 1, theta: 0 }, 0);
    fb.add(0.2, { x: 0.05, y: 0.01, theta: 0.1 }, { x: 0.06, y: 0, theta: 0.1 }, { x: 1.05, y: 1, theta: 0.1 }, 0.01);
    run.apply(fb.build(base, null, metrics, { kind: 'running' }, false).msg);
    const lines = trajectoryTsv(run).trim().split('\n');
    expect(lines[0]!.startsWith('# index\tstamp\tx\ty\ttheta')).toBe(true);
    expect(lines).toHaveLength(3);
    expect(lines[2]!.split('\t').slice(0, 5)).toEqual(['1', '0.2000', '0.0500', '0.0100', '0.1000']);
    expect(lines[2]!.split('\t')).toHaveLength(11);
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
