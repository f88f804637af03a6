import { describe, expect, it } from 'vitest';
import { compose } from '../../../src/core/pose.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { nodeDue, Trajectory, type NewNode } from '../../../src/slam/grid/trajectory.js';

const node = (x: number, theta = 0, segment = 0, path = x): NewNode => ({ local: { x, y: 0, theta }, stamp: x, path, segment, points: new Float64Array(0) });

describe('GridSlam trajectory (insert stage: nodes)', () => {
  it('makes a node after nodeDistance, nodeAngle or nodeTime, not before', () => {
    const t = new Trajectory(P);
    t.addNode(node(0));
    const last = t.lastNode!;
    expect(nodeDue(last, { x: P.nodeDistance * 0.9, y: 0, theta: 0 }, 0.2, P)).toBe(false);
    expect(nodeDue(last, { x: P.nodeDistance, y: 0, theta: 0 }, 0.2, P)).toBe(true);
    expect(nodeDue(last, { x: 0, y: 0, theta: P.nodeAngle }, 0.2, P)).toBe(true);
    expect(nodeDue(last, { x: 0, y: 0, theta: 0 }, P.nodeTime, P)).toBe(true);
  });

  it('chains nodes by odometry edges within a segment, weakly across, and links only the former for distances', () => {
    const t = new Trajectory(P);
    t.addNode(node(0));
    t.addNode(node(1));
    t.addNode(node(2, 0, 1)); // a new segment
    const [e01, e12] = t.graph.edges;
    expect(e01!.kind).toBe('odom');
    expect(e12!.kind).toBe('weak');
    expect(e12!.infoXY).toBeLessThan(1e-3);
    expect(t.adjacency[0]).toEqual([[1, 1]]);
    expect(t.adjacency[2]).toBeUndefined(); // no graph path across segments
    t.addLoopEdge({ from: 0, to: 2, z: { x: 2, y: 0, theta: 0 }, infoXY: 1, infoTheta: 1, huber: 3 });
    expect(t.adjacency[2]).toEqual([[0, 2]]);
  });

  it('keeps every scan relative to its node: when the graph moves, the scans move with it', () => {
    const t = new Trajectory(P);
    t.addNode(node(0));
    t.recordScan({ x: 0.05, y: 0.01, theta: 0.02 });
    t.addNode(node(0.1));
    t.recordScan({ x: 0.13, y: 0, theta: 0 });
    expect(t.scanCount).toBe(4);
    expect(t.scanPose(1)).toEqual({ x: 0.05, y: 0.01, theta: 0.02 });
    // The optimiser moves node 1 by 1 m sideways and turns it: its scan follows rigidly.
    t.graph.poses[1] = { x: 0.1, y: 1, theta: 0.5 };
    const p = t.scanPose(3);
    const want = compose({ x: 0.1, y: 1, theta: 0.5 }, { x: 0.03, y: 0, theta: 0 });
    expect(p.x).toBeCloseTo(want.x, 12);
    expect(p.y).toBeCloseTo(want.y, 12);
    expect(p.theta).toBeCloseTo(want.theta, 12);
    expect(t.scanPose(-1)).toEqual({ x: 0, y: 0, theta: 0 });
  });
});
