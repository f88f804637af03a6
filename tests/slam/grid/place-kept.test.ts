/**
 * Scans kept off the map are placed by it once the engine matches clearly again (place-kept.ts):
 * only the reported trajectory moves, only onto a clear match, and only within reach (of its
 * chain, or of a wide search's place that the scan which matched agrees with).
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
    traj.recordScan(reported, 1, false, { points: points(seen) });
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

  it('a kept scan off by more than the search reaches is placed at its wide-search place when the scan that matched agrees', () => {
    // Kept 100° and 1.2 m off (the chain through a stall over a turn), while a verified wide
    // search had found it 0.15 m and 6° from its place (Intel real seed 1, scan 339).
    const reported = compose(truth, { x: -1, y: 0.7, theta: 1.75 });
    const found = compose(truth, { x: 0.1, y: -0.1, theta: 0.1 });
    const next = { x: 1.1, y: 0.1, theta: 0.1 };
    const keptFound = (): { traj: Trajectory; scan: number } => {
      const traj = new Trajectory(P);
      traj.addNode({ local: { x: 0, y: 0, theta: 0 }, stamp: 0, path: 0, segment: 0, points: new Float64Array(0) });
      traj.recordScan(reported, 1, false, { points: points(truth), found });
      return { traj, scan: traj.scanCount - 1 };
    };
    const a = keptFound();
    expect(placeKeptScans(a.traj, submap, P, { pose: next, points: points(next) })).toBe(1);
    const p = a.traj.scanLocal(a.scan);
    expect(Math.hypot(p.x - truth.x, p.y - truth.y)).toBeLessThan(0.03);
    expect(angleErr(p.theta, truth.theta)).toBeLessThan(0.02);
    // The scan that matched saw it otherwise (the same scan, matched 0.6 m and 50° elsewhere):
    // the wide search's place stays unproven, and the kept scan where its chain put it.
    const b = keptFound();
    expect(placeKeptScans(b.traj, submap, P, { pose: compose(next, { x: 0.4, y: -0.45, theta: 0.9 }), points: points(next) })).toBe(0);
    expect(b.traj.scanLocal(b.scan)).toEqual(reported);
    // No witness at all: the chain's search alone, which does not reach.
    const c = keptFound();
    expect(placeKeptScans(c.traj, submap, P)).toBe(0);
    expect(c.traj.scanLocal(c.scan)).toEqual(reported);
  });

  it('a scan kept without its points (a repeat, too few returns) is not searched, and the count stays bounded', () => {
    const traj = new Trajectory(P);
    traj.addNode({ local: { x: 0, y: 0, theta: 0 }, stamp: 0, path: 0, segment: 0, points: new Float64Array(0) });
    traj.recordScan(compose(truth, { x: 0, y: 0, theta: 0.5 }), 1, false);
    expect(placeKeptScans(traj, submap, P)).toBe(0);
    for (let i = 0; i < 40; i++) traj.recordScan(compose(truth, { x: 0, y: 0, theta: 0.5 }), 2 + i, false, { points: points(truth) });
    expect(placeKeptScans(traj, submap, P)).toBe(12); // the 12 most recent of 40
  });
});
