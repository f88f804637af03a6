/**
 * Scans kept off the map are placed by it once the engine matches clearly again (place-kept.ts):
 * only the reported trajectory moves, only onto a clear match, and only within reach.
 */
import { describe, expect, it } from 'vitest';
import { compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { placeKeptScans } from '../../../src/slam/grid/place-kept.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import { Trajectory } from '../../../src/slam/grid/trajectory.js';
import { castScan, clutteredRoom } from './synthetic.js';
import { angleErr } from './helpers.js';

const walls = clutteredRoom();
const rng = new Rng(5);
const points = (p: Pose2): Float64Array => prepareScan(castScan(walls, p, { sigma: 0.005, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;

function mapped(poses: Pose2[]): Submap {
  const s = new Submap(0, P.resolution, 0);
  for (const p of poses) {
    const prep = prepareScan(castScan(walls, p, { sigma: 0.005, rng }), P.maxRange, P.clearDistance, P.matchPoints);
    insertScan(s.grid!, p, prep.hits, prep.clears, ++s.insertions, P);
  }
  return s;
}

describe('kept scans placed by the map', () => {
  const submap = mapped([{ x: 0, y: 0, theta: 0 }, { x: 0.6, y: 0.3, theta: 0.6 }, { x: 1.2, y: 0, theta: -0.4 }]);
  const truth = { x: 0.8, y: 0.2, theta: 0.3 };

  function keptAt(reported: Pose2, seen: Pose2 = truth): { traj: Trajectory; scan: number } {
    const traj = new Trajectory(P);
    traj.addNode({ local: { x: 0, y: 0, theta: 0 }, stamp: 0, path: 0, segment: 0, points: new Float64Array(0) });
    traj.recordScan(reported, 1, false, points(seen));
    return { traj, scan: traj.scanCount - 1 };
  }

  it('a kept scan reported 45° and 0.4 m off its place is moved there', () => {
    const { traj, scan } = keptAt(compose(truth, { x: -0.3, y: 0.25, theta: -0.78 }));
    expect(placeKeptScans(traj, submap, P)).toBe(1);
    const p = traj.scanLocal(scan);
    expect(Math.hypot(p.x - truth.x, p.y - truth.y)).toBeLessThan(0.03);
    expect(angleErr(p.theta, truth.theta)).toBeLessThan(0.02);
    // Asked once: the next clear match does not search it again.
    expect(placeKeptScans(traj, submap, P)).toBe(0);
  });

  it('stays where it was when the map cannot place it clearly, or its place is out of reach', () => {
    // Seen somewhere the map has never been (outside the room, looking at nothing it holds).
    const elsewhere = compose(truth, { x: -0.3, y: 0.25, theta: -0.78 });
    const lost = keptAt(elsewhere, { x: 30, y: 30, theta: 0 });
    expect(placeKeptScans(lost.traj, submap, P)).toBe(0);
    expect(lost.traj.scanLocal(lost.scan)).toEqual(elsewhere);
    // Closer than the map's own scatter (a few centimetres, a degree): the chain stands.
    const near = compose(truth, { x: 0.02, y: -0.01, theta: 0.015 });
    const close = keptAt(near);
    expect(placeKeptScans(close.traj, submap, P)).toBe(0);
    expect(close.traj.scanLocal(close.scan)).toEqual(near);
    // Turned round: beyond a quarter turn the search does not reach (symmetric rooms alias there).
    const turned = compose(truth, { x: 0, y: 0, theta: Math.PI });
    const far = keptAt(turned);
    placeKeptScans(far.traj, submap, P);
    expect(angleErr(far.traj.scanLocal(far.scan).theta, truth.theta)).toBeGreaterThan(1);
  });

  it('a scan kept without its points (a repeat, too few returns) is not searched, and the count stays bounded', () => {
    const traj = new Trajectory(P);
    traj.addNode({ local: { x: 0, y: 0, theta: 0 }, stamp: 0, path: 0, segment: 0, points: new Float64Array(0) });
    traj.recordScan(compose(truth, { x: 0, y: 0, theta: 0.5 }), 1, false);
    expect(placeKeptScans(traj, submap, P)).toBe(0);
    for (let i = 0; i < 40; i++) traj.recordScan(compose(truth, { x: 0, y: 0, theta: 0.5 }), 2 + i, false, points(truth));
    expect(placeKeptScans(traj, submap, P)).toBe(12); // the 12 most recent of 40
  });
});
