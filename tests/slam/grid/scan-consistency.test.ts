/**
 * The previous scan as a witness (src/slam/grid/scan-consistency.ts and the match stage's use of
 * it): two scans joined by the wrong motion look through each other's surfaces; by the right one
 * they do not. When hypotheses at different places match the submap alike, the one the previous
 * scan agrees with wins.
 */
import { describe, expect, it } from 'vitest';
import { between, compose, inverse, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { matchScan, priorWeights } from '../../../src/slam/grid/match.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import type { Hypothesis, OdometryStep } from '../../../src/slam/grid/predict.js';
import { seeThroughShare, witnessed } from '../../../src/slam/grid/scan-consistency.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import { castScan, corridorWithDoors, type Wall } from './synthetic.js';

/** A 20 m corridor 2.4 m wide, door recesses at irregular places on both sides. */
const corridor = (): Wall[] => corridorWithDoors(20, [2.1, 6.4, 9.9, 15.2], [3.7, 8.8, 12.1, 17.6]);

const walls = corridor();
/** A 180° front laser, 1° beams, 8 m: the shared logs' kind. */
const points = (p: Pose2, rng: Rng): Float64Array => prepareScan(castScan(walls, p, { beams: 181, fov: Math.PI, rangeMax: 8, sigma: 0.01, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;

describe('seeThroughShare', () => {
  const rng = new Rng(5);
  const a = { x: 4, y: 0.1, theta: 0.02 };
  const b = { x: 6, y: -0.1, theta: -0.03 };
  const pa = points(a, rng);
  const pb = points(b, rng);
  const truth = between(a, b);

  it('joined by the motion between them, two scans 2 m apart agree: next to nothing seen through', () => {
    expect(seeThroughShare(pa, pb, truth)).toBeLessThan(0.02);
  });

  it.each([
    ['standing still', { x: 0, y: 0, theta: 0 }],
    ['half the way', { x: 1, y: -0.1, theta: -0.05 }],
    ['a metre too far', { x: 3, y: -0.2, theta: -0.05 }],
    ['turned 10°', { ...truth, theta: truth.theta + 0.17 }],
  ])('joined by a wrong motion (%s), one looks through the other’s surfaces', (_, wrong) => {
    expect(seeThroughShare(pa, pb, wrong)).toBeGreaterThan(seeThroughShare(pa, pb, truth) + 0.03);
  });

  it('is the same driving backward: the scans swapped, the motion inverted', () => {
    for (const m of [truth, { x: 0, y: 0, theta: 0 }]) expect(seeThroughShare(pb, pa, inverse(m))).toBeCloseTo(seeThroughShare(pa, pb, m), 9);
  });

  it('says nothing (NaN) when the scans share no view: facing away from each other', () => {
    const back = points({ x: 4, y: 0, theta: Math.PI }, rng);
    const ahead = points({ x: 12, y: 0, theta: 0 }, rng);
    expect(seeThroughShare(back, ahead, between({ x: 4, y: 0, theta: Math.PI }, { x: 12, y: 0, theta: 0 }))).toBeNaN();
  });
});

describe('the match stage asks the previous scan when hypotheses compete', () => {
  it('carried 2 m on with the odometry frozen: the hypothesis the previous scan agrees with wins', () => {
    const rng = new Rng(9);
    // The submap saw the corridor from 0.5 m to 4 m along it, many times: the first stretch is well known.
    const s = new Submap(0, P.resolution, 0);
    const taken: Pose2[] = [];
    for (let k = 0; k < 15; k++) taken.push({ x: 0.5 + 0.25 * k, y: 0.05 * Math.sin(k), theta: 0.02 * Math.cos(k) });
    for (const p of taken) {
      const prep = prepareScan(castScan(walls, p, { beams: 181, fov: Math.PI, rangeMax: 8, sigma: 0.01, rng }), P.maxRange, P.clearDistance, P.matchPoints);
      insertScan(s.grid!, p, prep.hits, prep.clears, ++s.insertions, P);
    }
    const last = taken[taken.length - 1]!;
    const truth = compose(last, { x: 2, y: -0.05, theta: -0.02 });
    const pts = points(truth, rng);
    const frozen: OdometryStep = { useOdom: true, delta: { x: 0, y: 0, theta: 0 }, jumped: false, frozen: true, dt: 0.4, odom: { x: 0, y: 0, theta: 0 }, gap: false, estimated: false, estimatedPose: false };
    const weak = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
    const hypotheses: Hypothesis[] = [
      // The frozen odometry's "it stood still", searched as widely as no odometry, with its prior.
      { kind: 'odometry', pose: { ...last }, window: { linear: P.searchLinearNoOdom, angular: P.searchAngularNoOdom }, prior: priorWeights(frozen, P), tryQuick: false },
      { kind: 'constant-velocity', pose: compose(last, { x: 1.9, y: 0, theta: 0 }), window: { linear: 0.5, angular: P.searchAngularNoOdom }, prior: weak, tryQuick: false },
    ];
    const req = { hypotheses, local: last, lost: false, implausible: false };
    const previous = { pose: last, points: points(last, rng) };
    const withWitness = matchScan(s, pts, { ...req, previous }, P).result!;
    expect(Math.hypot(withWitness.pose.x - truth.x, withWitness.pose.y - truth.y)).toBeLessThan(0.1);
    expect(withWitness.from).toBe('constant-velocity');
  });
});

describe('witnessed: which good match the previous scan picks over the best score', () => {
  const rng = new Rng(11);
  const a = { x: 4, y: 0.1, theta: 0.02 };
  const b = { x: 6, y: -0.1, theta: -0.03 };
  const previous = { pose: a, points: points(a, rng) };
  const current = points(b, rng);
  const still = { name: 'still', pose: { ...a } };
  const truth = { name: 'truth', pose: b };

  it('the best stood still, the truth 2 m on agrees with the previous scan: the truth', () => {
    expect(witnessed([still, truth], still.pose, current, previous)?.name).toBe('truth');
  });

  it('the best is the truth: kept (null), whatever else matched', () => {
    expect(witnessed([still, truth], truth.pose, current, previous)).toBeNull();
  });

  it('one good match only, or the others at the same place (< 0.2 m): nothing to pick', () => {
    expect(witnessed([still], still.pose, current, previous)).toBeNull();
    expect(witnessed([still, { name: 'near', pose: { ...a, x: a.x + 0.1 } }], still.pose, current, previous)).toBeNull();
  });

  it('when the previous scan agrees with neither, it does not judge', () => {
    const halfway = { name: 'halfway', pose: compose(a, { x: 1, y: -0.1, theta: -0.05 }) };
    expect(seeThroughShare(previous.points, current, between(a, halfway.pose))).toBeGreaterThan(0.05);
    expect(witnessed([still, halfway], still.pose, current, previous)).toBeNull();
  });

  it('of two agreeing, the one seen through least', () => {
    const off = { name: 'off', pose: compose(b, { x: 0.25, y: 0, theta: 0 }) };
    const offShare = seeThroughShare(previous.points, current, between(a, off.pose));
    const truthShare = seeThroughShare(previous.points, current, between(a, b));
    const pick = witnessed([still, off, truth], still.pose, current, previous);
    expect(pick?.name).toBe(offShare < truthShare ? 'off' : 'truth');
  });
});
