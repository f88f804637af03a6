// The match stage at its edges: the gates of the quick path, which result wins, which
// hypotheses are searched, when a carried or lost robot's match is refused, and the flags the
// engine reads. Mutation testing (docs/testing.md) found these unchecked by match-stage.test.ts.
import { describe, expect, it } from 'vitest';
import { compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { better, distinctCentres, judgeMatch, LostDetector, matchLocal, matchScan, priorWeights, relocalize, type MatchResult } from '../../../src/slam/grid/match.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import type { Hypothesis, OdometryStep } from '../../../src/slam/grid/predict.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import { castScan, clutteredRoom, type CastOptions, type Wall } from './synthetic.js';

const walls = clutteredRoom();
const truth: Pose2 = { x: 0.8, y: 0.3, theta: 0.2 };
const odomStep = (delta: Pose2 | null): OdometryStep => ({ useOdom: delta !== null, delta, jumped: false, frozen: false, dt: 0.2, odom: delta, gap: false, estimated: false, estimatedPose: false, unmeasured: false });
const longPrior = priorWeights(odomStep({ x: 1, y: 0, theta: 0.5 }), P);
const weak = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
const window = { linear: P.searchLinear, angular: P.searchAngular };
const hyp = (pose: Pose2, kind: Hypothesis['kind'] = 'odometry', tryQuick = kind === 'odometry', prior = longPrior): Hypothesis => ({ kind, pose, window, prior, tryQuick });

function submapOf(w: Wall[], poses: Pose2[], rng: Rng, cast: CastOptions = {}): Submap {
  const s = new Submap(0, P.resolution, 0);
  for (const p of poses) {
    const prep = prepareScan(castScan(w, p, { sigma: 0.005, rng, ...cast }), P.maxRange, P.clearDistance, P.matchPoints);
    insertScan(s.grid!, p, prep.hits, prep.clears, ++s.insertions, P);
  }
  return s;
}

const points = (w: Wall[], at: Pose2, rng: Rng): Float64Array => prepareScan(castScan(w, at, { sigma: 0.005, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;
const dist = (p: Pose2, q: Pose2): number => Math.hypot(p.x - q.x, p.y - q.y);

describe('GridSlam match stage at its edges', () => {
  const rng = new Rng(33);
  const submap = submapOf(walls, [{ x: 0, y: 0, theta: 0 }, { x: 0.5, y: 0.4, theta: 0.5 }, { x: 1.2, y: 0, theta: -0.3 }], rng);
  const grid = submap.grid!;
  const pts = points(walls, truth, rng);

  it('the odometry prior holds rotation as firmly as translation after a standstill, and never below the floor', () => {
    const still = priorWeights(odomStep({ x: 0, y: 0, theta: 0 }), P);
    expect(still.rotation).toBe(P.odomPriorMaxWeight);
    expect(longPrior.rotation).toBeGreaterThanOrEqual(P.priorRotationWeight);
    expect(longPrior.rotation).toBeLessThan(still.rotation);
  });

  it('matches from three points, not from two', () => {
    const few = (n: number) => pts.slice(0, 2 * n);
    expect(matchLocal(grid, few(2), { predicted: truth, window, prior: weak, tryQuick: true }, P)).toBeNull();
    expect(matchLocal(grid, few(3), { predicted: truth, window, prior: weak, tryQuick: true }, P)).not.toBeNull();
    expect(relocalize(submap, few(2), [truth], P)).toBeNull();
  });

  it('takes the quick path only when score, overlap and the correction are all within their bounds (bounds inclusive for the score)', () => {
    const predicted = compose(truth, { x: 0.01, y: -0.005, theta: 0.004 });
    const o = { predicted, window, prior: weak, tryQuick: true };
    const q = matchLocal(grid, pts, o, P)!;
    expect(q.quick).toBe(true);
    const moved = dist(q.pose, predicted);
    const turned = Math.abs(q.pose.theta - predicted.theta);
    expect(moved).toBeGreaterThan(0);
    expect(turned).toBeGreaterThan(0);
    // The score at the bound passes; a hair above it does not.
    expect(matchLocal(grid, pts, o, { ...P, quickMatchScore: q.score })!.quick).toBe(true);
    expect(matchLocal(grid, pts, o, { ...P, quickMatchScore: q.score + 1e-9 })!.quick).toBe(false);
    // A correction as large as the bound is too large (in translation, in rotation).
    expect(matchLocal(grid, pts, o, { ...P, quickMaxCorrection: moved })!.quick).toBe(false);
    expect(matchLocal(grid, pts, o, { ...P, quickMaxCorrection: moved * 1.001 })!.quick).toBe(true);
    expect(matchLocal(grid, pts, o, { ...P, quickMaxCorrectionAngle: turned })!.quick).toBe(false);
    expect(matchLocal(grid, pts, o, { ...P, quickMaxCorrectionAngle: turned * 1.001 })!.quick).toBe(true);
  });

  it('does not take the quick path for a scan that mostly looks into space the submap has not seen, however well the rest fits', () => {
    // The submap saw a 100° wedge only: the full scan's other points fall on unknown cells.
    const wedge = submapOf(walls, [truth, compose(truth, { x: 0.05, y: 0, theta: 0 })], new Rng(4), { fov: (100 * Math.PI) / 180, beams: 100 });
    const predicted = compose(truth, { x: 0.005, y: 0, theta: 0.002 });
    const r = matchLocal(wedge.grid!, pts, { predicted, window, prior: weak, tryQuick: true }, P)!;
    expect(r.overlap).toBeLessThan(0.5);
    expect(r.score).toBeGreaterThanOrEqual(P.quickMatchScore); // the seen part fits: only the overlap says no
    expect(r.quick).toBe(false);
  });

  it('ranks results: seen map beats new space, then a higher score by more than a tie', () => {
    const m = (score: number, overlap: number): MatchResult => ({ pose: truth, score, overlap, quick: false });
    const seen = P.minOverlap; // exactly at the bound counts as seen
    const unseen = P.minOverlap - 0.01;
    expect(better(m(0.1, unseen), null, P)).toBe(true);
    expect(better(m(0.9, unseen), m(0.6, seen), P)).toBe(false);
    expect(better(m(0.6, seen), m(0.9, unseen), P)).toBe(true);
    expect(better(m(0.62, seen), m(0.6, seen), P)).toBe(false); // a near tie keeps the first
    expect(better(m(0.64, seen), m(0.6, seen), P)).toBe(true);
    expect(better(m(0.9, unseen), m(0.6, unseen), P)).toBe(false); // both in new space: neither says where the scan is
  });

  it('searches wide around a hypothesis only when no earlier one\'s window mostly covers it (heading ignored at a full turn)', () => {
    const w = { linear: 2, angular: 1 };
    const c = { x: 1, y: -1, theta: 0.5 };
    const at = (dx: number, dth: number): Pose2 => ({ x: c.x + dx, y: c.y, theta: c.theta + dth });
    // Within 0.3 of the window: covered; beyond it, searched too.
    expect(distinctCentres([c, at(0.59, 0)], w)).toEqual([c]);
    expect(distinctCentres([c, at(0.61, 0)], w)).toHaveLength(2);
    expect(distinctCentres([c, at(0, 0.29)], w)).toEqual([c]);
    expect(distinctCentres([c, at(0, 0.31)], w)).toHaveLength(2);
    expect(distinctCentres([c, at(0.2, 3)], { linear: 2, angular: Math.PI })).toEqual([c]);
    // The share scales the window: ±0.15 rad of a ±0.5 rad window.
    expect(distinctCentres([c, at(0, 0.14)], { linear: 2, angular: 0.5 })).toEqual([c]);
    expect(distinctCentres([c, at(0, 0.2)], { linear: 2, angular: 0.5 })).toHaveLength(2);
    expect(distinctCentres([c, at(0.2, 3), at(5, 0)], w)).toEqual([c, at(0.2, 3), at(5, 0)]);
  });

  it('only the first hypothesis may take the quick path, and only when it offers to', () => {
    const off = compose(truth, { x: 0.6, y: -0.5, theta: 0.5 }); // far outside the window
    const second = matchScan(submap, pts, { hypotheses: [hyp(off), hyp(compose(truth, { x: 0.005, y: 0, theta: 0 }), 'constant-velocity', true)], local: off, lost: false, implausible: false }, P);
    expect(second.result?.from).toBe('constant-velocity');
    expect(dist(second.result!.pose, truth)).toBeLessThan(0.02);
    expect(second.quick).toBe(false);
    expect(second.result!.quick).toBe(false);
    const declined = matchScan(submap, pts, { hypotheses: [hyp(truth, 'odometry', false)], local: truth, lost: false, implausible: false }, P);
    expect(declined.quick).toBe(false);
    const offered = matchScan(submap, pts, { hypotheses: [hyp(truth)], local: truth, lost: false, implausible: false }, P);
    expect(offered.quick).toBe(true);
  });

  it('a wide search is never a quick match, nor is a lost robot\'s', () => {
    const lost = matchScan(submap, pts, { hypotheses: [hyp(compose(truth, { x: 0.05, y: 0.05, theta: 0.05 }))], local: truth, lost: true, implausible: false }, P);
    expect(lost.result?.from).toBe('wide-search');
    expect(lost.quick).toBe(false);
    expect(lost.result!.quick).toBe(false);
    const direct = relocalize(submap, pts, [compose(truth, { x: 0.5, y: -0.4, theta: 1 })], P)!;
    expect(direct.from).toBe('wide-search');
    expect(direct.quick).toBe(false);
  });

  it('retries over a wider heading window too, and the retry is no quick match', () => {
    // 40° off: beyond the 25° tracking window, within the retry's 62.5°.
    const predicted = compose(truth, { x: 0, y: 0, theta: (40 * Math.PI) / 180 });
    const out = matchScan(submap, pts, { hypotheses: [hyp(predicted)], local: predicted, lost: false, implausible: false }, P);
    expect(out.note).toMatch(/wider search/);
    expect(Math.abs(out.result!.pose.theta - truth.theta)).toBeLessThan(0.02);
    expect(out.result!.quick).toBe(false);
  });

  it('after a possible carry a merely passable match is refused, and no loose retry is tried', () => {
    // Clutter the submap never saw: the scan fits its true place only passably.
    const extra: Wall[] = [[-0.5, -0.5, 1.6, -0.5], [2.0, -0.2, 2.0, 1.2]];
    const cluttered = points([...walls, ...extra], truth, new Rng(5));
    const near = matchScan(submap, cluttered, { hypotheses: [hyp(compose(truth, { x: 0.02, y: 0, theta: 0 }))], local: truth, lost: false, implausible: false }, P);
    expect(judgeMatch(near.result, P).accepted).toBe(true); // tracking takes it
    expect(near.result!.score).toBeLessThan(P.quickMatchScore);
    const carried = matchScan(submap, cluttered, { hypotheses: [hyp(compose(truth, { x: 0.02, y: 0, theta: 0 }))], local: truth, lost: false, implausible: false, carried: true }, P);
    expect(carried.result === null || carried.result.from === 'wide-search').toBe(true);
    const off = compose(truth, { x: 0.45, y: 0.3, theta: 0 });
    const noRetry = matchScan(submap, cluttered, { hypotheses: [hyp(off)], local: off, lost: false, implausible: false, carried: true }, P);
    expect(noRetry.note ?? '').not.toMatch(/wider search/);
  });

  it('after a rejected scan a loosely anchored retry must match clearly well: the next scans decide', () => {
    const extra: Wall[] = [[-0.5, -0.5, 1.6, -0.5], [2.0, -0.2, 2.0, 1.2]];
    const cluttered = points([...walls, ...extra], truth, new Rng(5));
    const off = compose(truth, { x: 0.45, y: 0.3, theta: 0 }); // outside the tracking window
    const plain = matchScan(submap, cluttered, { hypotheses: [hyp(off)], local: off, lost: false, implausible: false }, P);
    expect(plain.note).toMatch(/wider search/);
    expect(plain.result!.score).toBeLessThan(P.quickMatchScore);
    const after = matchScan(submap, cluttered, { hypotheses: [hyp(off)], local: off, lost: false, implausible: false, afterRejected: true }, P);
    expect(after.note ?? '').not.toMatch(/wider search/);
    expect(judgeMatch(after.result, P).accepted).toBe(false);
  });

  it('a retry that lands inside the hypothesis window needs only the usual score, but not right after a rejected scan', () => {
    // Three walls the submap never saw: the right pose scores 0.57, below the 0.7 a wide retry needs elsewhere.
    const extra: Wall[] = [[-0.5, -0.5, 1.6, -0.5], [2.0, -0.2, 2.0, 1.2], [0.2, 1.0, 1.4, 1.3]];
    const cluttered = points([...walls, ...extra], truth, new Rng(5));
    // 0.2 m off (inside the 0.3 m window) under a firm prior: the tracking search stops short of the peak.
    const off = compose(truth, { x: 0.2, y: -0.1, theta: 0.05 });
    const firm = { translation: 5, rotation: 5 };
    const tracking = matchScan(submap, cluttered, { hypotheses: [hyp(off, 'odometry', false, firm)], local: off, lost: false, implausible: false }, P);
    expect(tracking.note).toMatch(/wider search/);
    expect(tracking.result!.score).toBeLessThan(0.7);
    expect(judgeMatch(tracking.result, P).accepted).toBe(true);
    expect(dist(tracking.result!.pose, truth)).toBeLessThan(0.05);
    // After a rejected scan the prediction is chained from a pose no scan confirmed: a passable fit
    // near it (Intel kidnap seed 1: 1.9 m along a corridor from the truth at 0.54) is not taken.
    const afterRejected = matchScan(submap, cluttered, { hypotheses: [hyp(off, 'odometry', false, firm)], local: off, lost: false, implausible: false, afterRejected: true }, P);
    expect(afterRejected.note ?? '').not.toMatch(/wider search/);
    expect(judgeMatch(afterRejected.result, P).accepted).toBe(false);
    // A fit that clears 0.7 is still taken there (one unseen wall, not three).
    const fewer = points([...walls, ...extra.slice(0, 1)], truth, new Rng(5));
    const clear = matchScan(submap, fewer, { hypotheses: [hyp(off, 'odometry', false, firm)], local: off, lost: false, implausible: false, afterRejected: true }, P);
    expect(clear.note).toMatch(/within the first window/);
    expect(clear.result!.score).toBeGreaterThanOrEqual(0.7);
    expect(judgeMatch(clear.result, P).accepted).toBe(true);
    expect(dist(clear.result!.pose, truth)).toBeLessThan(0.05);
    // The same scan found by a retry outside the window (0.45 m off) is not taken at that score.
    const far = compose(truth, { x: 0.45, y: 0.3, theta: 0 });
    const outside = matchScan(submap, cluttered, { hypotheses: [hyp(far, 'odometry', false, firm)], local: far, lost: false, implausible: false }, P);
    expect(outside.note ?? '').not.toMatch(/wider search/);
    expect(judgeMatch(outside.result, P).accepted).toBe(false);
  });

  it('names the hypothesis that matched only when its match is good enough to keep', () => {
    const off = compose(truth, { x: 1.5, y: -1.2, theta: 1.2 }); // beyond the retry's window too
    const out = matchScan(submap, pts, { hypotheses: [hyp(off, 'constant-velocity', false)], local: off, lost: false, implausible: false }, P);
    expect(judgeMatch(out.result, P).accepted).toBe(false);
    expect(out.note ?? '').not.toMatch(/hypothesis/);
    const reloc = matchScan(submap, pts, { hypotheses: [hyp(off, 'relocalised', false)], local: off, lost: false, implausible: false }, P);
    expect(reloc.note ?? '').not.toMatch(/re-localised/);
  });

  it('a match that touches exactly the minimum overlap is judged by its score, and the minimum score is enough', () => {
    expect(judgeMatch({ pose: truth, score: 0.3, overlap: P.minOverlap, quick: false }, P)).toEqual({ accepted: false, littleOverlap: false });
    expect(judgeMatch({ pose: truth, score: P.minMatchScore, overlap: 0.9, quick: false }, P)).toEqual({ accepted: true, littleOverlap: false });
  });

  it('a scan into new space is kept on its prediction while tracking, but says nothing after a possible carry', () => {
    // The submap saw a 30° wedge: most of the scan falls on cells it never saw.
    const wedge = submapOf(walls, [truth], new Rng(6), { fov: (30 * Math.PI) / 180, beams: 31 });
    const predicted = compose(truth, { x: 0.01, y: 0, theta: 0 });
    const tracking = matchScan(wedge, pts, { hypotheses: [hyp(predicted)], local: predicted, lost: false, implausible: true }, P);
    expect(tracking.result!.overlap).toBeLessThan(P.minOverlap);
    expect(judgeMatch(tracking.result, P)).toEqual({ accepted: true, littleOverlap: true });
    expect(tracking.result!.from).toBe('odometry'); // not replaced by a wide search
    const carried = matchScan(wedge, pts, { hypotheses: [hyp(predicted)], local: predicted, lost: false, implausible: false, carried: true }, P);
    expect(carried.result === null || carried.result.from === 'wide-search').toBe(true);
  });

  it('after a rejected scan, little overlap is no reason to trust the prediction: the scan stays out', () => {
    // ACES kidnap seed 3: a freeze hid a 1.1 m, 65° carry; the next scan was rejected, and the one
    // after it, predicted from the wrong pose, fell 92 % on unseen cells and went into the map there.
    const wedge = submapOf(walls, [truth], new Rng(6), { fov: (30 * Math.PI) / 180, beams: 31 });
    const predicted = compose(truth, { x: 0.01, y: 0, theta: 0 });
    const out = matchScan(wedge, pts, { hypotheses: [hyp(predicted)], local: predicted, lost: false, implausible: false, afterRejected: true }, P);
    expect(out.result!.overlap).toBeLessThan(P.minOverlap);
    expect(judgeMatch(out.result, P, true)).toEqual({ accepted: false, littleOverlap: true });
    expect(judgeMatch(out.result, P, false)).toEqual({ accepted: true, littleOverlap: true });
    // On seen map the score decides as always, rejected scan or not.
    expect(judgeMatch({ pose: truth, score: P.minMatchScore, overlap: 0.9, quick: false }, P, true).accepted).toBe(true);
    expect(judgeMatch({ pose: truth, score: 0.3, overlap: 0.9, quick: false }, P, true).accepted).toBe(false);
  });

  it('a lost robot that finds no verified place reports no quick match', () => {
    const elsewhere = points([[-3, -3, 3, -3], [3, -3, 3, 3]], { x: 0, y: 0, theta: 0 }, new Rng(7));
    const out = matchScan(submap, elsewhere, { hypotheses: [hyp(truth)], local: truth, lost: true, implausible: false }, P);
    expect(out.result).toBeNull();
    expect(out.quick).toBe(false);
  });

  it('remembers a possible carry until a scan matches', () => {
    const h = new LostDetector();
    expect(h.carried).toBe(false);
    h.carryRejected();
    expect(h.carried).toBe(true);
    h.rejected(false, P.lostAfter);
    expect(h.carried).toBe(true);
    h.matched();
    expect(h.carried).toBe(false);
  });
});
