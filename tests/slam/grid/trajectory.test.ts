import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../../src/core/pose.js';
import { alignJoinedPart } from '../../../src/slam/grid/segment-joins.js';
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
    t.recordScan({ x: 0.05, y: 0.01, theta: 0.02 }, 0, true);
    t.addNode(node(0.1));
    t.recordScan({ x: 0.13, y: 0, theta: 0 }, 0, true);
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

  it('re-references the scans kept since the engine began to fail to the new segment\'s first node: a join moves them with it', () => {
    const t = new Trajectory(P);
    t.addNode(node(0));
    t.recordScan({ x: 0.1, y: 0, theta: 0 }, 0, true); // tracked
    t.recordScan({ x: 0.2, y: 0, theta: 0.1 }, 0, true); // the first refused
    t.recordScan({ x: 0.3, y: 0.1, theta: 0.2 }, 0, true);
    const id = t.addNode(node(0.4, 0.2, 1)); // the new segment
    t.rereference(2, id);
    // Nothing moved yet...
    expect(t.scanPose(2).x).toBeCloseTo(0.2, 12);
    expect(t.scanPose(3).theta).toBeCloseTo(0.2, 12);
    // ...but when the new segment moves, the refused scans go with it and the tracked one stays.
    t.graph.poses[id] = { x: 5, y: 5, theta: 1 };
    const want = compose({ x: 5, y: 5, theta: 1 }, between(node(0.4, 0.2).local, { x: 0.3, y: 0.1, theta: 0.2 }));
    expect(t.scanPose(3).x).toBeCloseTo(want.x, 12);
    expect(t.scanPose(3).y).toBeCloseTo(want.y, 12);
    expect(t.scanPose(1)).toEqual({ x: 0.1, y: 0, theta: 0 });
  });

  it('scans kept on predictions between two matches share the chain\'s error by time; a jump leaves them', () => {
    const t = new Trajectory(P);
    t.addNode(node(0));
    t.recordScan({ x: 0.1, y: 0, theta: 0 }, 0.1, true); // matched
    // Two scans kept on an odometry that turns 0.05 rad a scan too far, then a match.
    t.recordScan({ x: 0.2, y: 0, theta: 0.05 }, 0.2, false);
    t.recordScan({ x: 0.3, y: 0.005, theta: 0.1 }, 0.3, false);
    const predicted = { x: 0.4, y: 0.015, theta: 0.15 };
    const matched = { x: 0.4, y: 0, theta: 0 };
    t.bridgeKept(predicted, matched, 0.4);
    t.recordScan(matched, 0.4, true);
    // A third and two thirds of the correction: the headings the chain should have had.
    expect(t.scanPose(2).theta).toBeCloseTo(0.05 - 0.15 / 3, 9);
    expect(t.scanPose(3).theta).toBeCloseTo(0.1 - (2 * 0.15) / 3, 9);
    expect(t.scanPose(1)).toEqual({ x: 0.1, y: 0, theta: 0 });
    // A correction of metres is a relocalisation, not the chain's drift: the kept scan stays.
    t.recordScan({ x: 0.5, y: 0, theta: 0 }, 0.5, false);
    t.bridgeKept({ x: 0.6, y: 0, theta: 0 }, { x: 3, y: 2, theta: 1 }, 0.6);
    expect(t.scanPose(5)).toEqual({ x: 0.5, y: 0, theta: 0 });
  });

  it('a join moves the part that does not hold the gauge rigidly, so that its edge holds exactly', () => {
    const t = new Trajectory(P);
    for (let k = 0; k < 3; k++) t.addNode(node(k));
    for (let k = 3; k < 6; k++) t.addNode(node(k, 0.1 * k, 1));
    const before = t.graph.poses.map((p) => ({ ...p }));
    // The edge says node 4 (segment 1) lies 1 m left of node 1, turned 65°, whatever the graph says.
    const z: Pose2 = { x: 0, y: 1, theta: (65 * Math.PI) / 180 };
    for (const [from, to] of [[1, 4], [4, 1]] as const) {
      t.graph.poses.splice(0, 6, ...before.map((p) => ({ ...p })));
      const edge = from === 1 ? { from, to, z } : { from, to, z: between(z, { x: 0, y: 0, theta: 0 }) };
      alignJoinedPart(edge, t, (seg) => seg === 1);
      const got = between(t.graph.poses[1]!, t.graph.poses[4]!);
      expect(got.x).toBeCloseTo(z.x, 9);
      expect(got.y).toBeCloseTo(z.y, 9);
      expect(got.theta).toBeCloseTo(z.theta, 9);
      for (let k = 0; k < 3; k++) expect(t.graph.poses[k]).toEqual(before[k]); // segment 0 stays
      // Segment 1 kept its shape.
      for (let k = 3; k < 5; k++) {
        const a = between(t.graph.poses[k]!, t.graph.poses[k + 1]!), b = between(before[k]!, before[k + 1]!);
        expect(a.x).toBeCloseTo(b.x, 9);
        expect(a.theta).toBeCloseTo(b.theta, 9);
      }
    }
  });
});
