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
import { seeThroughShare, witness, witnessed } from '../../../src/slam/grid/scan-consistency.js';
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
  // On a synthetic submap the truth also scores best (the real logs' maps are what make
  // standing still score higher: kidnap-real.test.ts); here the previous scan must not spoil it.
  it('carried 2 m on with the odometry frozen: the match the previous scan agrees with, the truth, is kept', () => {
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
    const frozen: OdometryStep = { useOdom: true, delta: { x: 0, y: 0, theta: 0 }, jumped: false, frozen: true, dt: 0.4, odom: { x: 0, y: 0, theta: 0 }, gap: false, estimated: false, estimatedPose: false, unmeasured: false };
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

/** The previous scan at a, this one 2 m on at b (noise from `seed`). */
function twoScans(seed: number): { a: Pose2; b: Pose2; previous: { pose: Pose2; points: Float64Array }; current: Float64Array } {
  const rng = new Rng(seed);
  const a = { x: 4, y: 0.1, theta: 0.02 };
  const b = { x: 6, y: -0.1, theta: -0.03 };
  return { a, b, previous: { pose: a, points: points(a, rng) }, current: points(b, rng) };
}

describe('witnessed: which good match the previous scan picks over the best score', () => {
  const { a, b, previous, current } = twoScans(11);
  const still = { name: 'still', pose: { ...a } };
  const truth = { name: 'truth', pose: b };

  it('the best stood still, the truth 2 m on agrees with the previous scan: the truth', () => {
    expect(witnessed([still, truth], still.pose, witness(previous, current))?.name).toBe('truth');
  });

  it('the best is the truth: kept (null), whatever else matched', () => {
    expect(witnessed([still, truth], truth.pose, witness(previous, current))).toBeNull();
  });

  it('one good match only, or the others at the same place (< 0.2 m): nothing to pick', () => {
    expect(witnessed([still], still.pose, witness(previous, current))).toBeNull();
    expect(witnessed([still, { name: 'near', pose: { ...a, x: a.x + 0.1 } }], still.pose, witness(previous, current))).toBeNull();
  });

  it('when the previous scan agrees with neither, it does not judge', () => {
    const halfway = { name: 'halfway', pose: compose(a, { x: 1, y: -0.1, theta: -0.05 }) };
    expect(seeThroughShare(previous.points, current, between(a, halfway.pose))).toBeGreaterThan(0.05);
    expect(witnessed([still, halfway], still.pose, witness(previous, current))).toBeNull();
  });

  it('of two agreeing, the one seen through least', () => {
    const off = { name: 'off', pose: compose(b, { x: 0.25, y: 0, theta: 0 }) };
    const offShare = seeThroughShare(previous.points, current, between(a, off.pose));
    const truthShare = seeThroughShare(previous.points, current, between(a, b));
    const pick = witnessed([still, off, truth], still.pose, witness(previous, current));
    expect(pick?.name).toBe(offShare < truthShare ? 'off' : 'truth');
  });
});

describe('seeThroughShare on points laid out by hand', () => {
  /** Points at bearings `from`, `from + step`, … [°], at the given ranges [m]. */
  const fan = (from: number, step: number, ranges: number[]): Float64Array => {
    const out = new Float64Array(2 * ranges.length);
    ranges.forEach((r, k) => {
      const a = ((from + k * step) * Math.PI) / 180;
      out[2 * k] = r * Math.cos(a);
      out[2 * k + 1] = r * Math.sin(a);
    });
    return out;
  };
  const still = { x: 0, y: 0, theta: 0 };

  it('a scan that sees 1 m further everywhere looks through every point of one that saw 2 m: half of all compared', () => {
    const near = fan(-30, 1, Array(61).fill(2));
    const far = fan(-30, 1, Array(61).fill(3));
    // Each way, the first bearing has no return on its near side: 60 compared each way; only the far scan looks through.
    expect(seeThroughShare(near, far, still)).toBeCloseTo(0.5, 12);
    expect(seeThroughShare(far, near, still)).toBeCloseTo(0.5, 12);
    // Within the tolerance (5 cm + 3 % of the range) nothing is seen through.
    expect(seeThroughShare(near, fan(-30, 1, Array(61).fill(2.1)), still)).toBe(0);
  });

  it('a full turn of returns (bearings across ±180°) is compared all round, in any order given', () => {
    const ring = (r: number): Float64Array => fan(0, 2, Array(180).fill(r));
    expect(seeThroughShare(ring(2), ring(3), still)).toBeCloseTo(0.5, 12);
    // The same points given in another order (the second half first) compare the same.
    const shuffled = (p: Float64Array): Float64Array => Float64Array.from([...p.slice(180), ...p.slice(0, 180)]);
    expect(seeThroughShare(shuffled(ring(2)), shuffled(ring(3)), still)).toBeCloseTo(0.5, 12);
  });

  it('the motion turns the points: a scan turned 10° back is the same scan turned', () => {
    const ranges = Array.from({ length: 61 }, (_, k) => 2 + 0.5 * Math.sin(k / 5));
    const a = fan(-30, 1, ranges);
    const b = fan(-40, 1, ranges);
    // b is a seen from a robot turned 10° to the left: joined by that turn, the two agree.
    expect(seeThroughShare(a, b, { x: 0.5, y: 0, theta: 0 })).toBeGreaterThan(0.05);
    expect(seeThroughShare(a, b, { x: 0, y: 0, theta: (10 * Math.PI) / 180 })).toBe(0);
    expect(seeThroughShare(a, b, still)).toBeGreaterThan(0.1);
  });

  it('returns more than 3° apart bracket nothing: a sparse scan says nothing (NaN)', () => {
    const dense = fan(-30, 1, Array(61).fill(2));
    const sparse = fan(-30, 5, Array(13).fill(3));
    // Dense points fall between sparse returns 5° apart: none compared; sparse ones in the dense scan: 12.
    expect(seeThroughShare(dense, sparse, still)).toBeNaN();
  });

  it('twenty points compared are enough to judge, nineteen are not', () => {
    // n points 1° apart both ways: each way the first has no near-side neighbour, so 2 (n − 1) compared.
    const judge = (n: number): number => seeThroughShare(fan(0, 1, Array(n).fill(2)), fan(0, 1, Array(n).fill(3)), still);
    expect(judge(11)).toBeCloseTo(0.5, 12); // 20 compared
    expect(judge(10)).toBeNaN(); // 18 compared
  });
});

describe('witnessed: edges', () => {
  const { a, b, previous, current } = twoScans(13);

  it('one good match, at another place, agreeing: still nothing to choose between (null)', () => {
    expect(witnessed([{ pose: b }], a, witness(previous, current))).toBeNull();
  });

  it('the best seen through more than twice as often as another that disagrees too: no choice (null)', () => {
    const sideways = { ...b, y: b.y + 0.3 };
    const ahead = { ...b, x: b.x + 0.5 };
    const own = seeThroughShare(previous.points, current, between(a, sideways));
    const other = seeThroughShare(previous.points, current, between(a, ahead));
    expect(other).toBeGreaterThan(0.05);
    expect(own).toBeGreaterThan(2 * other);
    expect(witnessed([{ pose: sideways }, { pose: ahead }], sideways, witness(previous, current))).toBeNull();
  });

  it.each([
    ['along x', { x: 0.19, y: 0 }, { x: 0.21, y: 0 }],
    ['along y', { x: 0, y: -0.19 }, { x: 0, y: -0.21 }],
  ])('a match 0.19 m from the best is the same place, 0.21 m another (%s)', (_, near, far) => {
    // The best is the truth moved off; the other candidate is the truth, which the previous scan agrees with.
    const off = (d: { x: number; y: number }): Pose2 => ({ x: b.x + d.x, y: b.y + d.y, theta: b.theta });
    const truth = { pose: b };
    expect(seeThroughShare(previous.points, current, between(a, off(far)))).toBeGreaterThan(0.05);
    expect(witnessed([{ pose: off(near) }, truth], off(near), witness(previous, current))).toBeNull();
    expect(witnessed([{ pose: off(far) }, truth], off(far), witness(previous, current))).toBe(truth);
  });
});

describe('witnessed: the rule, on shares given', () => {
  const at = (x: number, y = 0): Pose2 => ({ x, y, theta: 0 });
  /** Candidates at x = 1, 2, 3 … with the shares given; the best at x = 0. */
  const pick = (own: number, ...shares: number[]): number | null => {
    const table = new Map<number, number>([[0, own], ...shares.map((s, k) => [k + 1, s] as [number, number])]);
    const cands = shares.map((_, k) => ({ k: k + 1, pose: at(k + 1) }));
    return witnessed([{ k: 0, pose: at(0) }, ...cands], at(0), (p) => table.get(p.x)!)?.k ?? null;
  };

  it.each([
    ['agrees, the best twice as seen through and 1.5 points more', 0.1, [0.02], 1],
    ['agrees at exactly 5 %', 0.2, [0.05], 1],
    ['seen through 5.1 %: does not agree', 0.2, [0.051], null],
    ['only 1 point less seen through (0.02 against 0.01)', 0.02, [0.01], null],
    ['exactly 1.5 points less and twice (0.03 against 0.015)', 0.03, [0.015], 1],
    ['1.5 points less but not twice (0.045 against 0.03)', 0.045, [0.03], null],
    ['exactly twice (0.08 against 0.04)', 0.08, [0.04], 1],
    ['of two that agree, the one seen through least, wherever it stands', 0.3, [0.04, 0.01, 0.03], 2],
    ['of two that agree equally, the first', 0.3, [0.02, 0.02], 1],
  ] as const)('%s', (_, own, shares, expected) => {
    expect(pick(own, ...shares)).toBe(expected);
  });

  it('the best itself, or one within 0.2 m of it, is never the other place', () => {
    const shares = new Map([[0, 0.5], [0.15, 0]]);
    const near = [{ pose: at(0) }, { pose: at(0.15) }];
    expect(witnessed(near, at(0), (p) => shares.get(p.x)!)).toBeNull();
    const diag = [{ pose: at(0) }, { pose: { x: 0.15, y: 0.15, theta: 0 } }];
    expect(witnessed(diag, at(0), (p) => (p.x === 0 ? 0.5 : 0))).toBe(diag[1]);
  });
});

describe('seeThroughShare against a brute-force reference', () => {
  /** The share by definition: for each point, the other scan's nearest returns on either side in bearing (≤ 3° apart). */
  function reference(previous: Float64Array, current: Float64Array, m: Pose2): number {
    const inv = inverse(m);
    let compared = 0;
    let through = 0;
    const oneWay = (from: Float64Array, pose: Pose2, other: Float64Array): void => {
      const bearings: { b: number; r: number }[] = [];
      for (let k = 0; k < other.length; k += 2) bearings.push({ b: Math.atan2(other[k + 1]!, other[k]!), r: Math.hypot(other[k]!, other[k + 1]!) });
      for (let k = 0; k < from.length; k += 2) {
        const p = compose(inverse(pose), { x: from[k]!, y: from[k + 1]!, theta: 0 });
        const b = Math.atan2(p.y, p.x);
        const r = Math.hypot(p.x, p.y);
        // Nearest at or after the bearing, and nearest strictly before it.
        const after = bearings.filter((q) => q.b >= b).sort((u, v) => u.b - v.b)[0];
        const before = bearings.filter((q) => q.b < b).sort((u, v) => v.b - u.b)[0];
        if (!after || !before || after.b - before.b > (3 * Math.PI) / 180) continue;
        compared++;
        if (Math.min(after.r, before.r) > r + 0.05 + 0.03 * r) through++;
      }
    };
    oneWay(previous, m, current);
    oneWay(current, inv, previous);
    return compared < 20 ? NaN : through / compared;
  }

  it.each([1, 2, 3])('an LDS all round (bearings 0–359°, as such a laser reports them), in a furnished room, seed %i', (seed) => {
    const rng = new Rng(seed);
    const room: Wall[] = [[-3, -2, 3, -2], [3, -2, 3, 2], [3, 2, -3, 2], [-3, 2, -3, -2], [0.5, -0.5, 1.2, -0.5], [1.2, -0.5, 1.2, 0.4], [-1.5, 0.8, -0.7, 1.4]];
    const lds = (p: Pose2): Float64Array => prepareScan(castScan(room, p, { beams: 360, rangeMax: 6, sigma: 0.01, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;
    const a = { x: -1, y: -0.5, theta: 0.3 };
    const b = { x: -0.4, y: -0.3, theta: 0.6 };
    const pa = lds(a);
    const pb = lds(b);
    for (const m of [between(a, b), { x: 0, y: 0, theta: 0 }, { x: 0.3, y: -0.2, theta: 0.1 }]) expect(seeThroughShare(pa, pb, m)).toBeCloseTo(reference(pa, pb, m), 12);
  });
});
