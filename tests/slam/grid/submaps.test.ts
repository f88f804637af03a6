import { describe, expect, it } from 'vitest';
import type { Pose2 } from '../../../src/core/pose.js';
import { DEFAULT_GRID_SLAM_PARAMS } from '../../../src/slam/grid/params.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { SubmapManager } from '../../../src/slam/grid/submaps.js';
import { Precomputation } from '../../../src/slam/grid/branch-and-bound.js';
import { box, castScan } from './synthetic.js';

const P = { ...DEFAULT_GRID_SLAM_PARAMS, submapScans: 6, submapPathLength: 100 };
const room = box(-3, -3, 3, 3);

/** Nodes every 10 cm along x, each with a scan of the room; returns the manager and the node poses. */
function drive(nodes: number, params = P, step = 0.1) {
  const locals: Pose2[] = [];
  const m = new SubmapManager(params, (id) => locals[id]!);
  const into: number[][] = [];
  for (let id = 0; id < nodes; id++) {
    const local = { x: -1 + id * step, y: 0, theta: 0 };
    locals.push(local);
    const scan = prepareScan(castScan(room, local), params.maxRange, params.clearDistance, params.matchPoints);
    into.push(m.insert(id, local, scan, id * step));
  }
  return { m, into, locals };
}

describe('GridSlam submap life cycle', () => {
  it('two overlapping submaps: a new one starts half-way, the old one finishes when full', () => {
    const { m, into } = drive(11);
    // 6 insertions per submap, a new one every 3 nodes.
    expect(into.slice(0, 4)).toEqual([[0], [0], [0], [0, 1]]);
    expect(into[5]).toEqual([0, 1]);
    expect(into[6]).toEqual([1, 2]);
    for (const list of into.slice(3)) expect(list.length).toBe(2);
    const [s0, s1, s2, s3] = m.all;
    expect(s0!.finished).toBe(true);
    expect(s0!.nodes).toEqual([0, 1, 2, 3, 4, 5]);
    expect(s1!.finished).toBe(true); // full after node 8
    expect(s2!.finished).toBe(false); // 5 of 6
    expect(s2!.insertions).toBe(5);
    expect(s3!.finished).toBe(false);
    expect(m.matchTarget).toBe(s2); // scans match against the older active submap
    expect(s0!.frozen!.width).toBeGreaterThan(0);
    expect(s0!.grid).toBeNull();
  });

  it('a finished submap is anchored at its middle node', () => {
    const { m, locals } = drive(7);
    const s0 = m.all[0]!;
    expect(s0.anchorNode).toBe(3);
    expect(s0.anchorLocal).toEqual(locals[3]);
    expect(s0.anchorLocal).not.toBe(locals[3]); // a copy: the node's pose may not move it
    // The active one is anchored at its first node until finished.
    expect(m.all[1]!.anchorNode).toBe(3);
  });

  it('also finishes by path length, so sparse logs keep submaps local', () => {
    // 1 m between nodes, 4 m per submap: the scan count (60) never comes into it.
    const { m, into } = drive(6, { ...DEFAULT_GRID_SLAM_PARAMS, submapPathLength: 4 }, 1);
    expect(into).toEqual([[0], [0], [0, 1], [0, 1], [0, 1], [1, 2]]);
    expect(m.all[0]!.finished).toBe(true);
    expect(m.all[0]!.pathStart).toBe(0);
    expect(m.all[0]!.pathEnd).toBe(4);
  });

  it('a new segment finishes the active submaps and starts afresh', () => {
    const { m } = drive(4);
    m.startSegment();
    expect(m.segment).toBe(1);
    expect(m.matchTarget).toBeUndefined();
    expect(m.all.every((s) => s.finished)).toBe(true);
    const scan = prepareScan(castScan(room, { x: 0, y: 0, theta: 0 }), P.maxRange, P.clearDistance, P.matchPoints);
    expect(m.insert(4, { x: 0, y: 0, theta: 0 }, scan, 1)).toEqual([2]);
    expect(m.all[2]!.segment).toBe(1);
  });

  it('keeps the matchers of at most 24 finished submaps, evicting the least recently used', () => {
    const { m } = drive(90); // 28 finished
    const finished = m.all.filter((s) => s.finished);
    expect(finished.length).toBeGreaterThan(24);
    for (const s of finished) m.matcher(s);
    m.matcher(finished[finished.length - 24]!); // touch the oldest kept: it survives the next one
    m.matcher(finished[0]!);
    expect(finished.filter((s) => s.cache).length).toBe(24);
    expect(finished[finished.length - 24]!.cache).not.toBeNull();
    expect(finished[finished.length - 23]!.cache).toBeNull();
  });
});

describe('GridSlam live submap search grids', () => {
  it('are built once while nothing is inserted (a lost engine searches the same submap scan after scan), again after an insertion, and dropped when it finishes', () => {
    const { m, locals } = drive(4);
    const live = m.matchTarget!;
    let built = 0;
    const make = (g: Parameters<Parameters<typeof live.livePrecomputation>[0]>[0]) => (built++, new Precomputation(g));
    const a = live.livePrecomputation(make);
    expect(live.livePrecomputation(make)).toBe(a);
    expect(built).toBe(1);
    // Its grids are the submap as it is now: the same levels as built from scratch.
    expect(a.levels[0]).toEqual(new Precomputation(live.bytes()).levels[0]);
    const before = live.memoryBytes();
    const local = { x: -0.6, y: 0.1, theta: 0.2 };
    locals.push(local);
    m.insert(4, local, prepareScan(castScan(room, local), P.maxRange, P.clearDistance, P.matchPoints), 0.4);
    const b = live.livePrecomputation(make);
    expect(built).toBe(2);
    expect(b).not.toBe(a);
    expect(b.levels[0]).toEqual(new Precomputation(live.bytes()).levels[0]);
    expect(before).toBeGreaterThan(0);
    live.finish();
    expect(live.memoryBytes()).toBeLessThan(b.memoryBytes());
  });
});
