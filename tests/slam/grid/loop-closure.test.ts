import { describe, expect, it } from 'vitest';
import type { Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { Precomputation } from '../../../src/slam/grid/branch-and-bound.js';
import { verifyClosure } from '../../../src/slam/grid/loop-closure.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { prepareScan, subsample } from '../../../src/slam/grid/scan-points.js';
import { frozenField, Submap } from '../../../src/slam/grid/submap.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { box, castScan, clutteredRoom, corridorWithDoors, type Wall } from './synthetic.js';
import { angleErr } from './helpers.js';

/** A finished submap built from scans of `walls` at `poses`. */
function submapOf(walls: Wall[], poses: Pose2[], rng: Rng): Submap {
  const s = new Submap(0, P.resolution, 0);
  for (const p of poses) {
    const prep = prepareScan(castScan(walls, p, { sigma: 0.005, rng, rangeMax: 8 }), P.maxRange, P.clearDistance, P.matchPoints);
    insertScan(s.grid!, p, prep.hits, prep.clears, ++s.insertions, P);
  }
  s.finish();
  return s;
}

function verify(s: Submap, walls: Wall[], truth: Pose2, guess: Pose2, rng: Rng, window = 2) {
  const prep = prepareScan(castScan(walls, truth, { sigma: 0.005, rng, rangeMax: 8 }), P.maxRange, P.clearDistance, P.matchPoints);
  const pts = subsample(prep.match, 80);
  const matcher = { precomp: new Precomputation(s.frozen!), field: frozenField(s.frozen!) };
  return verifyClosure(matcher, pts, guess, { linear: window, angular: (20 * Math.PI) / 180 }, P);
}

/** A 1.6 m corridor with 0.8 m door niches, 0.5 m deep, every 2.5 m on both sides. */
function periodicDoors(): Wall[] {
  const walls: Wall[] = [];
  for (let k = -6; k <= 8; k++) {
    const x = k * 2.5;
    for (const side of [-1, 1]) {
      const y = 0.8 * side;
      const yd = 1.3 * side;
      walls.push([x, y, x + 1.7, y], [x + 1.7, y, x + 1.7, yd], [x + 1.7, yd, x + 2.5, yd], [x + 2.5, yd, x + 2.5, y]);
    }
  }
  return walls;
}

describe('loop closure verification', () => {
  it('accepts a true closure in a distinctive room and finds the pose from a 1 m / 10° error', () => {
    const rng = new Rng(3);
    const walls = clutteredRoom();
    const s = submapOf(walls, [{ x: 0, y: 0, theta: 0 }, { x: 1, y: 0.5, theta: 1 }, { x: 2, y: 1, theta: 2.5 }], rng);
    const truth = { x: 1.5, y: 0.2, theta: 0.4 };
    const v = verify(s, walls, truth, { x: 2.3, y: -0.4, theta: 0.4 + 0.17 }, rng);
    expect(v.accepted).toBe(true);
    if (v.accepted) {
      expect(Math.hypot(v.pose.x - truth.x, v.pose.y - truth.y)).toBeLessThan(0.03);
      expect(angleErr(v.pose.theta, truth.theta)).toBeLessThan(0.01);
    }
  });

  it("rejects a best match in the search square's corner, beyond the window's radius (the drift the graph allows)", () => {
    const rng = new Rng(3);
    const walls = clutteredRoom();
    const s = submapOf(walls, [{ x: 0, y: 0, theta: 0 }, { x: 1, y: 0.5, theta: 1 }, { x: 2, y: 1, theta: 2.5 }], rng);
    const truth = { x: 1.5, y: 0.2, theta: 0.4 };
    // 0.8 m and 0.6 m off: inside a ±0.9 m square, 1.0 m away.
    const guess = { x: 2.3, y: -0.4, theta: 0.4 };
    const far = verify(s, walls, truth, guess, rng, 0.9);
    expect(far.accepted).toBe(false);
    if (!far.accepted) expect(far.reason).toBe('too-far');
    // Control: the same search with a radius that reaches it accepts the pose.
    const near = verify(s, walls, truth, guess, rng, 1.05);
    expect(near.accepted).toBe(true);
    // At the cap the half-width bounds the work, not the drift: the whole square counts.
    const prep = prepareScan(castScan(walls, truth, { sigma: 0.005, rng, rangeMax: 8 }), P.maxRange, P.clearDistance, P.matchPoints);
    const matcher = { precomp: new Precomputation(s.frozen!), field: frozenField(s.frozen!) };
    const capped = verifyClosure(matcher, subsample(prep.match, 80), guess, { linear: 0.9, angular: (20 * Math.PI) / 180 }, { ...P, closureWindowMax: 0.9 });
    expect(capped.accepted).toBe(true);
  });

  it('rejects a candidate in a corridor with identical doors every 2.5 m as ambiguous', () => {
    const rng = new Rng(4);
    const walls = periodicDoors();
    const s = submapOf(walls, [-5, -2.5, 0, 2.5, 5, 7.5].map((x) => ({ x, y: 0, theta: 0 })), rng);
    // True pose at x = 0.3; the guess sits halfway to the next period: both fit in the window.
    const v = verify(s, walls, { x: 0.3, y: 0, theta: 0 }, { x: 1.55, y: 0.05, theta: 0.02 }, rng, 2);
    expect(v.accepted).toBe(false);
    if (!v.accepted) expect(v.reason).toBe('ambiguous');
  });

  it('rejects a closure in a featureless corridor (it could slide along it)', () => {
    const rng = new Rng(5);
    const walls: Wall[] = [
      [-20, -0.8, 20, -0.8],
      [-20, 0.8, 20, 0.8],
    ];
    const s = submapOf(walls, [{ x: -1, y: 0, theta: 0 }, { x: 0, y: 0, theta: 0 }, { x: 1, y: 0, theta: 0 }], rng);
    const v = verify(s, walls, { x: 0.3, y: 0, theta: 0 }, { x: 0.5, y: 0.1, theta: 0.02 }, rng, 1.5);
    expect(v.accepted).toBe(false);
    if (!v.accepted) expect(['degenerate', 'ambiguous']).toContain(v.reason);
  });

  it('a room with structure on every side is not mistaken for ambiguous (control for the test above)', () => {
    const rng = new Rng(6);
    const walls = [...box(0, 0, 4, 3), [1, 1, 1.8, 1] as Wall];
    const s = submapOf(walls, [{ x: 2, y: 2, theta: 0 }, { x: 3, y: 1.5, theta: 2 }], rng);
    const v = verify(s, walls, { x: 2.5, y: 2.1, theta: 0.2 }, { x: 2.7, y: 2.0, theta: 0.25 }, rng, 1);
    expect(v.accepted).toBe(true);
  });

  it('the flank of the right peak is no rival when a rival must match too; a twin still is', () => {
    // A corridor with doors at irregular places, seen by a 180° laser turned 28° off its axis:
    // branch and bound's best pose outside the exclusion disc scores within 85 % of the best,
    // but refined it is no place the scan could be.
    const rng = new Rng(7);
    const walls = corridorWithDoors(12, [1.5, 5, 8.2], [3, 6.5, 10]);
    const s = submapOf(walls, [0, 2, 4, 6, 8, 10].map((x) => ({ x, y: 0, theta: 0 })), rng);
    const truth = { x: 2.136, y: -0.124, theta: 0.496 };
    const guess = { x: 2.369, y: -0.231, theta: 0.434 };
    const scan = castScan(walls, truth, { sigma: 0.005, rng: new Rng(11), rangeMax: 8, fov: Math.PI, beams: 181 });
    const pts = subsample(prepareScan(scan, P.maxRange, P.clearDistance, P.matchPoints).match, 80);
    const matcher = { precomp: new Precomputation(s.frozen!), field: frozenField(s.frozen!) };
    const window = { linear: 2, angular: (30 * Math.PI) / 180 };
    const byScore = verifyClosure(matcher, pts, guess, window, P);
    expect(byScore.accepted).toBe(false);
    if (!byScore.accepted) expect(byScore.reason).toBe('ambiguous');
    const byMatch = verifyClosure(matcher, pts, guess, window, { ...P, closureRivalMustMatch: true });
    expect(byMatch.accepted).toBe(true);
    if (byMatch.accepted) expect(Math.hypot(byMatch.pose.x - truth.x, byMatch.pose.y - truth.y)).toBeLessThan(0.05);
  });

  it('identical doors every 2.5 m stay ambiguous when a rival must match too', () => {
    const rng = new Rng(4);
    const walls = periodicDoors();
    const s = submapOf(walls, [-5, -2.5, 0, 2.5, 5, 7.5].map((x) => ({ x, y: 0, theta: 0 })), rng);
    const prep = prepareScan(castScan(walls, { x: 0.3, y: 0, theta: 0 }, { sigma: 0.005, rng, rangeMax: 8 }), P.maxRange, P.clearDistance, P.matchPoints);
    const matcher = { precomp: new Precomputation(s.frozen!), field: frozenField(s.frozen!) };
    const v = verifyClosure(matcher, subsample(prep.match, 80), { x: 1.55, y: 0.05, theta: 0.02 }, { linear: 2, angular: (20 * Math.PI) / 180 }, { ...P, closureRivalMustMatch: true });
    expect(v.accepted).toBe(false);
    if (!v.accepted) expect(v.reason).toBe('ambiguous');
  });
});
