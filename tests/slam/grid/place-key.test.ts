// Place keys choose which far submap a global loop-closure search looks in: scans taken at one
// place must have close keys however the robot was turned, and other places keys farther off.
import { describe, expect, it } from 'vitest';
import { mostAlike, scanProfile, viewDistance, viewProfile } from '../../../src/slam/grid/place-key.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import { SubmapManager } from '../../../src/slam/grid/submaps.js';
import { box, castScan, clutteredRoom, type Wall } from './synthetic.js';
import type { Pose2 } from '../../../src/core/pose.js';

/** A scan's returns in the robot frame, packed x, y (as GridSlam's nodes keep them). */
function points(walls: Wall[], pose: Pose2, rangeMax = 8, fov = 2 * Math.PI): Float64Array {
  const scan = castScan(walls, pose, { rangeMax, fov, beams: 360 });
  const out: number[] = [];
  scan.ranges.forEach((r, i) => {
    if (!Number.isFinite(r)) return;
    const a = scan.angleMin + i * scan.angleIncrement;
    out.push(r * Math.cos(a), r * Math.sin(a));
  });
  return new Float64Array(out);
}

describe('GridSlam place recognition: view profiles', () => {
  it('the view from a place in a submap: the range to each wall, unknown where the submap saw nothing', () => {
    // A 4 × 4 m room with a 1 m gap in its east wall, seen once from its centre.
    const room: Wall[] = [[-2, -2, 2, -2], [2, -2, 2, -0.5], [2, 0.5, 2, 2], [2, 2, -2, 2], [-2, 2, -2, -2]];
    const s = submapOf(room, [{ x: 0, y: 0, theta: 0 }], 8);
    const view = viewProfile(s.frozen!, 0, 0);
    const at = (deg: number) => view[Math.floor(((deg + 180) / 360) * 72)]!; // sector holding that direction
    expect(at(92)).toBeCloseTo(2 / Math.cos((2 * Math.PI) / 180), 0); // north wall, 2 m
    expect(Math.abs(at(-178) - 2)).toBeLessThan(0.1); // west wall
    expect(Math.abs(at(40) - 2 / Math.cos((42.5 * Math.PI) / 180))).toBeLessThan(0.15);
    // Through the gap: cells the scan never reached (its rays ended at 8 m, short of nothing).
    expect(Number.isNaN(at(2))).toBe(true);
    // The scan's own profile there matches at the heading it was turned by.
    const turned = scanProfile(points(room, { x: 0, y: 0, theta: 0.8 }));
    const { cost, heading } = viewDistance(turned, view);
    expect(cost).toBeLessThan(0.15);
    expect(Math.abs(Math.atan2(Math.sin(heading - 0.8), Math.cos(heading - 0.8)))).toBeLessThan((6 * Math.PI) / 180);
  });

  it('a 180° laser back on a loop it drove the other way: the view from the map finds the place', () => {
    const room = clutteredRoom();
    // Once round a circle in the room, counter-clockwise, a node every 15°, into submaps as GridSlam makes them.
    const poses: Pose2[] = [];
    for (let k = 0; k < 24; k++) {
      const a = (k * Math.PI) / 12;
      poses.push({ x: 1 + Math.cos(a), y: 0.3 + Math.sin(a), theta: a + Math.PI / 2 });
    }
    const manager = new SubmapManager({ ...P, submapScans: 30 }, (n) => poses[n]!);
    poses.forEach((p, n) => manager.insert(n, p, prepareScan(castScan(room, p, { rangeMax: 8, fov: Math.PI, beams: 360 }), P.maxRange, P.clearDistance, P.matchPoints), n * 0.26));
    manager.startSegment();
    // And a long room elsewhere, driven along (nodes 24–53).
    const long = box(20, 0, 30, 1.5);
    for (let n = 24; n < 54; n++) poses.push({ x: 20.5 + 0.3 * (n - 24), y: 0.75, theta: n % 2 ? 0 : Math.PI });
    for (let n = 24; n < 54; n++) manager.insert(n, poses[n]!, prepareScan(castScan(long, poses[n]!, { rangeMax: 8, fov: Math.PI, beams: 360 }), P.maxRange, P.clearDistance, P.matchPoints), 0.3 * n);
    manager.startSegment();
    expect(mostAlike([], () => 0)).toBeNull();
    let scanMissed = 0;
    for (const k of [0, 5, 11, 18]) {
      // Back at node k's place, driving clockwise: facing the other way.
      const here = { ...poses[k]!, theta: poses[k]!.theta + Math.PI + 0.05 };
      const profile = scanProfile(points(room, here, 8, Math.PI));
      const found = mostAlike(manager.all, (s, n) => viewDistance(profile, viewProfile(s.frozen!, poses[n]!.x, poses[n]!.y)).cost);
      // The nodes' own scans, compared the same way, mostly point elsewhere (they hold the other half of the place): the reason views are cast in the map.
      const byScan = mostAlike(manager.all, (_, n) => viewDistance(profile, scanProfile(points(n < 24 ? room : long, poses[n]!, 8, Math.PI))).cost)!;
      if (Math.hypot(poses[byScan.node]!.x - here.x, poses[byScan.node]!.y - here.y) > 0.5) scanMissed++;
      expect(Math.hypot(poses[found!.node]!.x - here.x, poses[found!.node]!.y - here.y)).toBeLessThan(0.3);
      const { heading } = viewDistance(profile, viewProfile(found!.submap.frozen!, poses[found!.node]!.x, poses[found!.node]!.y));
      expect(Math.abs(Math.atan2(Math.sin(heading - here.theta), Math.cos(heading - here.theta)))).toBeLessThan((8 * Math.PI) / 180);
    }
    expect(scanMissed).toBeGreaterThanOrEqual(2);
  });
});

/** A finished submap of scans of `walls` from `poses` (fov rad). */
function submapOf(walls: Wall[], poses: Pose2[], rangeMax: number, fov = 2 * Math.PI): Submap {
  const s = new Submap(0, P.resolution, 0);
  for (const p of poses) {
    const prep = prepareScan(castScan(walls, p, { rangeMax, fov, beams: 360 }), P.maxRange, P.clearDistance, P.matchPoints);
    insertScan(s.grid!, p, prep.hits, prep.clears, ++s.insertions, P);
  }
  s.finish();
  return s;
}
