import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { ClosureScheduler, closureCandidates, closureHorizon, closureWindow, partWindow } from '../../../src/slam/grid/closures.js';
import { FarClosures } from '../../../src/slam/grid/far-closures.js';
import { SegmentJoins } from '../../../src/slam/grid/segment-joins.js';
import { between, compose, type Pose2 } from '../../../src/core/pose.js';
import { GraphDistances } from '../../../src/slam/grid/graph-distance.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import type { TrajectoryNode } from '../../../src/slam/grid/trajectory.js';
import { box, castScan } from './synthetic.js';

/** All-pairs shortest paths by Floyd–Warshall: the brute-force reference. */
function floyd(n: number, edges: [number, number, number][]): number[][] {
  const d = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? 0 : Infinity)));
  for (const [a, b, w] of edges) {
    d[a]![b] = Math.min(d[a]![b]!, w);
    d[b]![a] = Math.min(d[b]![a]!, w);
  }
  for (let k = 0; k < n; k++) for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) if (d[i]![k]! + d[k]![j]! < d[i]![j]!) d[i]![j] = d[i]![k]! + d[k]![j]!;
  return d;
}

/** The submap a closure matched in: FarClosures only hands it back. */
const sm = new Submap(3, P.resolution, 0);

describe('GridSlam graph distances', () => {
  it('match a brute-force shortest path on random graphs (chains with shortcuts, gaps, cut-offs)', () => {
    const rng = new Rng(9);
    const gd = new GraphDistances(); // reused: scratch must not leak between searches
    for (let t = 0; t < 60; t++) {
      const n = 5 + rng.int(0, 60);
      const edges: [number, number, number][] = [];
      // A chain (odometry edges), broken here and there (separate segments), plus loop shortcuts.
      for (let i = 1; i < n; i++) if (!rng.chance(0.05)) edges.push([i - 1, i, rng.uniform(0.05, 1)]);
      for (let k = rng.int(0, n); k > 0; k--) edges.push([rng.int(0, n - 1), rng.int(0, n - 1), rng.uniform(0.05, 3)]);
      const adjacency: [number, number][][] = [];
      for (const [a, b, w] of edges) {
        (adjacency[a] ??= []).push([b, w]);
        (adjacency[b] ??= []).push([a, w]);
      }
      const targets = Array.from({ length: rng.int(1, 4) }, (_, index) => ({ index, nodes: Array.from({ length: rng.int(1, 5) }, () => rng.int(0, n - 1)) }));
      const source = rng.int(0, n - 1);
      const maxDist = rng.chance(0.5) ? Infinity : rng.uniform(0.5, 6);
      const ref = floyd(n, edges)[source]!;
      const got = gd.compute(adjacency, n, source, maxDist, targets);
      for (const tg of targets) {
        const want = Math.min(...tg.nodes.map((m) => ref[m]!));
        if (want <= maxDist && want < Infinity) expect(got.get(tg.index)).toBeCloseTo(want, 9);
        else expect(got.has(tg.index)).toBe(false);
      }
    }
  });
});

describe('GridSlam closure scheduling', () => {
  it('searches about once per closureEveryMetres, or every closureEveryNodes nodes when turning in place', () => {
    const s = new ClosureScheduler(P);
    const due: number[] = [];
    for (let k = 1; k <= 20; k++) if (s.nodeAdded(k * 0.1)) due.push(k);
    expect(due).toEqual([8, 16]); // 0.8 m ≥ 0.75 m, then 0.8 m later
    const spin = new ClosureScheduler(P);
    const dueSpin: number[] = [];
    for (let k = 1; k <= 30; k++) if (spin.nodeAdded(0)) dueSpin.push(k);
    expect(dueSpin).toEqual([P.closureEveryNodes, 2 * P.closureEveryNodes]);
  });

  it('tries the nearest candidate every time and rotates through the others', () => {
    const s = new ClosureScheduler({ ...P, closureSubmapsPerSearch: 2 });
    const picks = Array.from({ length: 6 }, () => s.pick(['near', 'b', 'c', 'd']));
    for (const p of picks) expect(p[0]).toBe('near');
    // Every other candidate once per three searches, in turn.
    expect(picks.map((p) => p[1])).toEqual(['c', 'd', 'b', 'c', 'd', 'b']);
    expect(s.pick(['only'])).toEqual(['only']);
    expect(s.pick([])).toEqual([]);
    const three = new ClosureScheduler({ ...P, closureSubmapsPerSearch: 3 });
    const all = new Set(Array.from({ length: 3 }, () => three.pick(['near', 'b', 'c', 'd', 'e'])).flat());
    expect(all).toEqual(new Set(['near', 'b', 'c', 'd', 'e']));
  });

  it('picks finished submaps near the node, nearest first, skipping its own and just-closed ones', () => {
    const room = box(-2, -2, 2, 2);
    const submapAt = (index: number, x: number): Submap => {
      const s = new Submap(index, P.resolution, 0);
      const pose = { x, y: 0, theta: 0 };
      const prep = prepareScan(castScan(room, pose, { rangeMax: 1 }), P.maxRange, 0.5, P.matchPoints);
      insertScan(s.grid!, pose, prep.hits, prep.clears, ++s.insertions, P);
      s.finish();
      return s;
    };
    // Submap frames are the map frame here; centres near x = 0, 1, 3 and 20 m (frozen boxes of the 0.5 m clears).
    const subs = [submapAt(0, 3), submapAt(1, 0), submapAt(2, 1), submapAt(3, 20), new Submap(4, P.resolution, 0)];
    const node: TrajectoryNode = { local: { x: 0, y: 0, theta: 0 }, stamp: 0, path: 10, segment: 0, points: new Float64Array(0), submaps: [1] };
    const ids = (list: ReturnType<typeof closureCandidates>) => list.map((c) => c.submap.index);
    const identity = () => ({ x: 0, y: 0, theta: 0 });
    expect(ids(closureCandidates(node, { x: 0, y: 0, theta: 0 }, subs, identity, P))).toEqual([2, 0]);
    subs[2]!.lastClosurePath = 9.5; // closed into 0.5 m ago (cooldown 1 m)
    expect(ids(closureCandidates(node, { x: 0, y: 0, theta: 0 }, subs, identity, P))).toEqual([0]);
    expect(ids(closureCandidates(node, { x: 19, y: 0, theta: 0 }, subs, identity, P))).toEqual([3]);
  });

  it('sizes the search window by the graph distance, capped; across segments no path joins, any heading', () => {
    const near = closureWindow(0, true, P);
    expect(near).toEqual({ linear: P.closureWindowBase, angular: P.closureAngularBase });
    const mid = closureWindow(10, true, P);
    expect(mid.linear).toBeCloseTo(P.closureWindowBase + 10 * P.closureWindowPerMetre, 12);
    const caps = { linear: P.closureWindowMax, angular: P.closureAngularWindow };
    expect(closureWindow(1000, true, P)).toEqual(caps);
    expect(closureWindow(Infinity, true, P)).toEqual(caps);
    // Segments joined by a closure: the path through it counts as within one segment.
    expect(closureWindow(10, false, P)).toEqual(mid);
    // Not joined yet (a segment starts at a guess of where a carried robot was put down): it may be turned round.
    expect(closureWindow(Infinity, false, P)).toEqual({ linear: P.closureWindowMax, angular: Math.PI });
    // Beyond the horizon both windows are at their caps: no need to search the graph farther.
    expect(closureWindow(closureHorizon(P), true, P)).toEqual(caps);
    expect(closureWindow(closureHorizon(P) * 0.9, true, P)).not.toEqual(caps);
  });

  it('searches segments a chain of joins tied like one segment, beyond the graph horizon too: a heading within the cap, not any', () => {
    const j = new SegmentJoins();
    j.join(1, 0);
    j.join(3, 1);
    const caps = { linear: P.closureWindowMax, angular: P.closureAngularWindow };
    // Segment 3 was put down after a carry and joined to 0 through 1: the graph places it.
    expect(partWindow(Infinity, 0, 3, j, P)).toEqual(caps);
    expect(partWindow(Infinity, 3, 3, j, P)).toEqual(caps);
    expect(partWindow(10, 0, 3, j, P)).toEqual(closureWindow(10, true, P));
    // Segment 2 no join has reached: where the graph put it may be turned round.
    expect(partWindow(Infinity, 0, 2, j, P)).toEqual({ linear: P.closureWindowMax, angular: Math.PI });
    expect(partWindow(Infinity, 2, 3, j, P).angular).toBe(Math.PI);
  });

  it('joins two segments only when a second closure from elsewhere agrees on where the one lies in the other', () => {
    // Node 4 (segment 0) anchors the submap; nodes 40–42 are segment 1's, whose graph frame is
    // off from segment 0's by `truth`: true closures measure that; a corridor's twin (ACES
    // stream seed 3) puts segment 1 5.65 m along the corridor.
    const truth: Pose2 = { x: 1.2, y: -0.8, theta: 0.6 };
    const twin: Pose2 = compose(truth, { x: 5.65, y: 0, theta: 0 });
    const poses: Pose2[] = [];
    poses[4] = { x: 3, y: 1, theta: 0.2 };
    poses[40] = { x: 2, y: 2, theta: 1 };
    poses[41] = { x: 2.8, y: 2.3, theta: 1.1 };
    poses[42] = { x: 3.5, y: 2.5, theta: 1.2 };
    const closure = (shift: Pose2, to: number) => ({ from: 4, to, z: between(poses[4]!, compose(shift, poses[to]!)), infoXY: 1, infoTheta: 1, huber: 1 });
    const joins = new FarClosures();
    // The first closure waits; the second from a node 0.4 m on is not independent of it.
    expect(joins.offer(closure(twin, 40), '0>1', poses, 10, sm)).toBeNull();
    expect(joins.offer(closure(truth, 41), '0>1', poses, 10.4, sm)).toBeNull();
    // A true one a metre on agrees with the true one waiting, not with the twin: that one is returned to be added too.
    expect(joins.offer(closure(truth, 42), '0>1', poses, 11.4, sm)).toEqual(closure(truth, 41));
    // Once joined, the waiting ones of that pair are gone: another twin waits again, in vain.
    expect(joins.offer(closure(twin, 41), '0>1', poses, 13, sm)).toBeNull();
    // Agreement is per pair of segments: a closure between other segments does not confirm.
    const other = new FarClosures();
    expect(other.offer(closure(truth, 40), '0>2', poses, 10, sm)).toBeNull();
    expect(other.offer(closure(truth, 42), '0>1', poses, 12, sm)).toBeNull();
    // Near the tolerance: 0.2 m apart agree, 0.5 m do not.
    const near = new FarClosures();
    near.offer(closure(truth, 40), '0>1', poses, 0, sm);
    expect(near.offer(closure(compose(truth, { x: 0.5, y: 0, theta: 0 }), 42), '0>1', poses, 2, sm)).toBeNull();
    expect(near.offer(closure(compose(truth, { x: 0.2, y: 0, theta: 0 }), 42), '0>1', poses, 2, sm)).not.toBeNull();
  });

  it('two closures agree however far a segment no path joins has drifted whole between them', () => {
    const truth: Pose2 = { x: -0.5, y: 2, theta: -1 };
    const poses: Pose2[] = [];
    poses[7] = { x: 1, y: 0, theta: 0 };
    poses[50] = { x: 0, y: 1, theta: 0.5 };
    poses[53] = { x: 1.5, y: 1.2, theta: 0.7 };
    const closure = (to: number) => ({ from: 7, to, z: between(poses[7]!, compose(truth, poses[to]!)), infoXY: 1, infoTheta: 1, huber: 1 });
    const joins = new FarClosures();
    expect(joins.offer(closure(50), '0>1', poses, 4, sm)).toBeNull();
    // Optimised since: segment 1 (held to segment 0 by a weak edge only) moved 2 m and turned 30° whole.
    const drift: Pose2 = { x: 2, y: -1, theta: Math.PI / 6 };
    const z53 = closure(53);
    poses[50] = compose(drift, poses[50]!);
    poses[53] = compose(drift, poses[53]!);
    expect(joins.offer(z53, '0>1', poses, 6, sm)).not.toBeNull();
  });

  it('a waiting closure is tested at later nodes where it puts them, not where the graph does', () => {
    // Node 4 (segment 0) anchors the submap; segment 1 (nodes 40–44) lies `truth` off in the graph.
    const truth: Pose2 = { x: 1.2, y: -0.8, theta: 0.6 };
    const poses: Pose2[] = [];
    const nodes: TrajectoryNode[] = [];
    const node = (id: number, segment: number, path: number, pose: Pose2) => {
      poses[id] = pose;
      nodes[id] = { local: compose({ x: 0.3, y: -0.2, theta: 0.1 }, pose), stamp: id, path, segment, points: new Float64Array(0), submaps: [] };
    };
    node(4, 0, 2, { x: 3, y: 1, theta: 0.2 });
    node(40, 1, 10, { x: 2, y: 2, theta: 1 });
    node(41, 1, 10.3, { x: 2.2, y: 2.2, theta: 1 });
    node(42, 1, 11.4, { x: 3.5, y: 2.5, theta: 1.2 });
    node(43, 1, 16.5, { x: 7, y: 4, theta: 1.5 });
    node(44, 2, 11.5, { x: 0, y: 0, theta: 0 });
    // The closure measures node 40 in the anchor's local frame, as a true one would.
    const trueLocal = (to: number) => compose(nodes[4]!.local, between(poses[4]!, compose(truth, poses[to]!)));
    const joins = new FarClosures();
    expect(joins.offer({ from: 4, to: 40, z: between(nodes[4]!.local, trueLocal(40)), infoXY: 1, infoTheta: 1, huber: 1 }, '0-1', poses, 10, sm)).toBeNull();
    // Node 42, a metre on in the same segment: predicted where the truth puts it, in the submap's frame.
    const c = joins.toConfirm(42, 1, 11.4, nodes, poses);
    expect(c).toHaveLength(1);
    expect(c[0]!.submap).toBe(sm);
    const d = between(c[0]!.predicted, trueLocal(42));
    expect(Math.hypot(d.x, d.y)).toBeLessThan(1e-9);
    expect(Math.abs(d.theta)).toBeLessThan(1e-9);
    // Not too close to the first (not independent), not long after it, not from another segment.
    expect(joins.toConfirm(41, 1, 10.3, nodes, poses)).toEqual([]);
    expect(joins.toConfirm(43, 1, 16.5, nodes, poses)).toEqual([]);
    expect(joins.toConfirm(44, 2, 11.5, nodes, poses)).toEqual([]);
  });

  it('knows which segments closures have joined, through any chain of joins', () => {
    const j = new SegmentJoins();
    expect(j.joined(2, 2)).toBe(true);
    expect(j.joined(0, 1)).toBe(false);
    j.join(3, 1);
    j.join(5, 4);
    expect(j.joined(1, 3)).toBe(true);
    expect(j.joined(3, 4)).toBe(false);
    j.join(4, 1); // 5–4 and 3–1 now one
    for (const [a, b] of [[5, 3], [1, 5], [4, 3]] as const) expect(j.joined(a, b)).toBe(true);
    expect(j.joined(0, 5)).toBe(false);
    expect(j.joined(2, 4)).toBe(false);
  });
});
