import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../../src/core/pose.js';
import { OptimizeSchedule, optimizeAndPrune } from '../../../src/slam/grid/optimize.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { PoseGraph } from '../../../src/slam/grid/pose-graph.js';

const odomInfo = { infoXY: 1 / (P.odomSigmaXY * P.odomSigmaXY), infoTheta: 1 / (P.odomSigmaTheta * P.odomSigmaTheta), huber: 0, kind: 'odom' as const };
const loopInfo = { infoXY: 1 / (P.loopSigmaXY * P.loopSigmaXY), infoTheta: 1 / (P.loopSigmaTheta * P.loopSigmaTheta), huber: P.huberDelta, kind: 'loop' as const };

/** True poses around a square of 1 m sides, 4 nodes per side (node 16 is back at the start). */
const truth: Pose2[] = [];
for (let k = 0, p = { x: 0, y: 0, theta: 0 }; k <= 16; k++) {
  truth.push(p);
  const turn = (k + 1) % 4 === 0 ? Math.PI / 2 : 0;
  p = compose(p, { x: 0.25, y: 0, theta: turn });
}

/** The square as odometry sees it: every step turns 0.01 rad too much, so the loop does not close. */
function squareLoop(): PoseGraph {
  const g = new PoseGraph();
  g.addNode(truth[0]!);
  for (let k = 1; k <= 16; k++) {
    const step = between(truth[k - 1]!, truth[k]!);
    const z = { ...step, theta: step.theta + 0.01 };
    g.addNode(compose(g.poses[k - 1]!, z));
    g.addEdge({ from: k - 1, to: k, z, ...odomInfo });
  }
  return g;
}

const loop = (from: number, to: number, off = { x: 0, y: 0, theta: 0 }) => ({ from, to, z: compose(between(truth[from]!, truth[to]!), off), ...loopInfo });

describe('GridSlam optimise stage', () => {
  it('closes a true loop, and drops a contradicting loop edge that still disagrees afterwards', () => {
    const g = squareLoop();
    // True: node 16 is back at node 0. False: node 8 said to be 1.5 m from where the loop puts it.
    const right = g.addEdge(loop(0, 16));
    const wrong = g.addEdge(loop(0, 8, { x: 1, y: -1, theta: 0 }));
    const before = Math.hypot(g.poses[16]!.x, g.poses[16]!.y);
    expect(optimizeAndPrune(g, P)).toBe(1);
    expect(wrong.enabled).toBe(false);
    expect(right.enabled).toBe(true);
    const after = Math.hypot(g.poses[16]!.x, g.poses[16]!.y);
    expect(before).toBeGreaterThan(0.1);
    expect(after).toBeLessThan(0.02);
    // The wrong edge no longer acts: node 8 sits where odometry and the true loop put it.
    expect(Math.hypot(g.poses[8]!.x - truth[8]!.x, g.poses[8]!.y - truth[8]!.y)).toBeLessThan(0.05);
  });

  it('keeps consistent loop edges (nothing dropped)', () => {
    const g = squareLoop();
    g.addEdge(loop(0, 16));
    g.addEdge(loop(4, 12));
    expect(optimizeAndPrune(g, P)).toBe(0);
    expect(g.edges.every((e) => e.enabled)).toBe(true);
  });

  it('runs only with closures pending, after enough nodes or travel since the last run', () => {
    const s = new OptimizeSchedule(P);
    for (let k = 0; k < P.optimizeEveryNodes; k++) s.nodeAdded();
    expect(s.due(0, 0)).toBe(false); // nothing to optimise
    expect(s.due(1, 0)).toBe(true);
    s.done(0);
    expect(s.due(1, P.optimizeEveryMetres - 0.01)).toBe(false);
    expect(s.due(1, P.optimizeEveryMetres)).toBe(true);
    s.done(P.optimizeEveryMetres);
    s.nodeAdded();
    expect(s.due(3, P.optimizeEveryMetres + 1)).toBe(false);
  });
});
