import { describe, expect, it } from 'vitest';
import { compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { judgeMatch, LostDetector, matchLocal, matchScan, priorWeights, type MatchResult } from '../../../src/slam/grid/match.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import type { Hypothesis, OdometryStep } from '../../../src/slam/grid/predict.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import { castScan, clutteredRoom, type Wall } from './synthetic.js';
import { angleErr } from './helpers.js';

const walls = clutteredRoom();

/** A live (active) submap built from scans of `walls` at `poses`. */
function liveSubmap(w: Wall[], poses: Pose2[], rng: Rng): Submap {
  const s = new Submap(0, P.resolution, 0);
  for (const p of poses) {
    const prep = prepareScan(castScan(w, p, { sigma: 0.005, rng }), P.maxRange, P.clearDistance, P.matchPoints);
    insertScan(s.grid!, p, prep.hits, prep.clears, ++s.insertions, P);
  }
  return s;
}

function scanPoints(truth: Pose2, rng: Rng): Float64Array {
  return prepareScan(castScan(walls, truth, { sigma: 0.005, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;
}

function expectNear(p: Pose2, q: Pose2, metres: number, radians: number): void {
  expect(Math.hypot(p.x - q.x, p.y - q.y)).toBeLessThan(metres);
  expect(angleErr(p.theta, q.theta)).toBeLessThan(radians);
}

const out = (o: { result: MatchResult | null }): string | undefined => o.result?.from;
const odomStep = (delta: Pose2 | null, jumped = false): OdometryStep => ({ useOdom: delta !== null, delta, jumped, frozen: false, dt: 0.2, odom: delta, gap: false, estimated: false, estimatedPose: false, unmeasured: false });
const hyp = (pose: Pose2, kind: Hypothesis['kind'] = 'odometry', prior = priorWeights(odomStep({ x: 1, y: 0, theta: 0.5 }), P)): Hypothesis => ({
  kind,
  pose,
  window: { linear: P.searchLinear, angular: P.searchAngular },
  prior,
  tryQuick: kind === 'odometry',
});

describe('GridSlam match stage', () => {
  const rng = new Rng(21);
  const submap = liveSubmap(walls, [{ x: 0, y: 0, theta: 0 }, { x: 0.5, y: 0.4, theta: 0.5 }, { x: 1.2, y: 0, theta: -0.3 }], rng);
  const truth = { x: 0.8, y: 0.3, theta: 0.2 };
  const pts = scanPoints(truth, rng);
  const weak = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
  const window = { linear: P.searchLinear, angular: P.searchAngular };

  it('recovers a known 18 cm / 6° offset on a synthetic submap (correlative search, then Gauss-Newton)', () => {
    const predicted = { x: truth.x + 0.15, y: truth.y - 0.1, theta: truth.theta + 0.1 };
    const r = matchLocal(submap.grid!, pts, { predicted, window, prior: weak, tryQuick: true }, P)!;
    expect(r.quick).toBe(false); // too far off for the quick path
    expectNear(r.pose, truth, 0.01, (0.5 * Math.PI) / 180);
    expect(r.score).toBeGreaterThan(P.quickMatchScore);
    expect(r.overlap).toBeGreaterThan(0.9);
  });

  it('takes the quick path when the prediction is already in the basin', () => {
    const predicted = { x: truth.x + 0.01, y: truth.y, theta: truth.theta - 0.005 };
    const r = matchLocal(submap.grid!, pts, { predicted, window, prior: weak, tryQuick: true }, P)!;
    expect(r.quick).toBe(true);
    expectNear(r.pose, truth, 0.01, (0.5 * Math.PI) / 180);
    // Asked not to, it searches anyway and lands on the same pose.
    const full = matchLocal(submap.grid!, pts, { predicted, window, prior: weak, tryQuick: false }, P)!;
    expect(full.quick).toBe(false);
    expectNear(full.pose, r.pose, 0.01, 0.01);
  });

  it('after an implausible step that no hypothesis explains, a wide search finds the place, for the next scan to confirm', () => {
    const local = { x: truth.x - 0.9, y: truth.y + 0.7, theta: truth.theta + 1.5 }; // far outside any tracking window
    const out = matchScan(submap, pts, { hypotheses: [hyp(local, 'odometry', weak)], local, lost: false, implausible: true }, P);
    expect(out.result?.from).toBe('wide-search');
    expect(out.note).toMatch(/wide search found a verified place .*next scan must confirm/);
    expectNear(out.result!.pose, truth, 0.02, 0.02);
    // A plausible step that fails is only rejected: the next scans decide.
    const plain = matchScan(submap, pts, { hypotheses: [hyp(local, 'odometry', weak)], local, lost: false, implausible: false }, P);
    expect(plain.result?.from).not.toBe('wide-search');
    expect(judgeMatch(plain.result, P).accepted).toBe(false);
  });

  it('after motion the odometry did not measure (frozen, no catch-up), a fit short of clear competes with the verified wide search', () => {
    // Intel kidnap seed 3, scan 813: carried 1.9 m with no stamp gap, tracked near the pick-up place at 0.51.
    const local = { x: truth.x - 0.9, y: truth.y + 0.7, theta: truth.theta + 1.5 };
    const req = { hypotheses: [hyp(local, 'constant-velocity', weak)], local, lost: false, implausible: false };
    const unmeasured = matchScan(submap, pts, { ...req, unmeasured: true }, P);
    expect(out(unmeasured)).toBe('wide-search');
    expectNear(unmeasured.result!.pose, truth, 0.02, 0.02);
    expect(out(matchScan(submap, pts, req, P))).not.toBe('wide-search');
    // A clear fit where the hypothesis is stands: the wide search is not even asked.
    const near = { x: truth.x + 0.03, y: truth.y - 0.02, theta: truth.theta + 0.02 };
    const clear = matchScan(submap, pts, { ...req, hypotheses: [hyp(near, 'constant-velocity', weak)], local: near, unmeasured: true }, P);
    expect(out(clear)).toBe('constant-velocity');
    expect(clear.result!.score).toBeGreaterThanOrEqual(P.quickMatchScore);
  });

  it('lets the scan decide between hypotheses: the one in the right basin wins, a near tie goes to the first', () => {
    const stayed = compose(truth, { x: -0.6, y: 0.4, theta: -0.4 }); // frozen odometry: where the robot was
    const moving = compose(truth, { x: 0.04, y: -0.03, theta: 0.02 }); // constant velocity: about right
    const out = matchScan(submap, pts, { hypotheses: [hyp(stayed), hyp(moving, 'constant-velocity', weak)], local: stayed, lost: false, implausible: false }, P);
    expect(out.result?.from).toBe('constant-velocity');
    expect(out.note).toMatch(/constant-velocity hypothesis/);
    expectNear(out.result!.pose, truth, 0.01, 0.01);
    // Both in the basin: the same pose, credited to the first.
    const both = matchScan(submap, pts, { hypotheses: [hyp(moving), hyp(compose(moving, { x: 0.01, y: 0, theta: 0 }), 'constant-velocity', weak)], local: moving, lost: false, implausible: false }, P);
    expect(both.result?.from).toBe('odometry');
  });

  it('a frozen report\'s place searched without its pull: a turn the odometry never reported is found, but only a clear fit counts', () => {
    // The odometry repeated itself while the robot turned 25°: its prior is that of a standstill.
    const frozenAt = compose(truth, { x: 0, y: 0, theta: -0.44 });
    const stillPrior = priorWeights(odomStep({ x: 0, y: 0, theta: 0 }), P);
    const wide = { linear: P.searchLinearNoOdom, angular: P.searchAngularNoOdom };
    const pinned: Hypothesis = { kind: 'odometry', pose: frozenAt, window: wide, prior: stillPrior, tryQuick: false };
    const free: Hypothesis = { kind: 'moved-while-frozen', pose: frozenAt, window: wide, prior: weak, tryQuick: false, needs: P.quickMatchScore };
    const alone = matchScan(submap, pts, { hypotheses: [pinned], local: frozenAt, lost: false, implausible: false }, P);
    expect(angleErr(alone.result!.pose.theta, truth.theta)).toBeGreaterThan(0.3); // held at "it stood still"
    const out = matchScan(submap, pts, { hypotheses: [pinned, free], local: frozenAt, lost: false, implausible: false }, P);
    expect(out.result?.from).toBe('moved-while-frozen');
    expect(out.result!.score).toBeGreaterThanOrEqual(P.quickMatchScore);
    expectNear(out.result!.pose, truth, 0.02, 0.01);
    // A fit short of what it needs does not count (a carry explains a frozen report as well).
    const strict = matchScan(submap, pts, { hypotheses: [pinned, { ...free, needs: 1.01 }], local: frozenAt, lost: false, implausible: false }, P);
    expect(strict.result?.from).toBe('odometry');
    // Nor is it looked for when the pinned place already fits that well (a robot standing still).
    const still = matchScan(submap, pts, { hypotheses: [{ ...pinned, pose: truth }, { ...free, pose: truth }], local: truth, lost: false, implausible: false }, P);
    expect(still.result?.from).toBe('odometry');
  });

  it('when lost, tracks only a wide search\'s place moved by odometry (the confirmation), else searches wide again', () => {
    const predicted = compose(truth, { x: 0.05, y: 0.05, theta: 0.05 });
    const tracked = matchScan(submap, pts, { hypotheses: [hyp(predicted)], local: truth, lost: false, implausible: false }, P);
    expect(tracked.note).toBeUndefined();
    expectNear(tracked.result!.pose, truth, 0.01, 0.01);
    const lost = matchScan(submap, pts, { hypotheses: [hyp(predicted)], local: truth, lost: true, implausible: false }, P);
    expect(lost.result?.from).toBe('wide-search');
    const confirmed = matchScan(submap, pts, { hypotheses: [hyp(predicted), hyp(predicted, 'relocalised')], local: truth, lost: true, implausible: false }, P);
    expect(confirmed.result?.from).toBe('relocalised');
    expect(confirmed.note).toMatch(/re-localised in the map .*confirmed by a second scan/);
    expectNear(confirmed.result!.pose, truth, 0.01, 0.01);
  });

  it('retries over a wider window, trusting odometry less, when the prediction is off by more than the window', () => {
    // 54 cm off: outside the 30 cm tracking window.
    const predicted = { x: truth.x + 0.45, y: truth.y + 0.3, theta: truth.theta };
    const long = odomStep({ x: 1, y: 0, theta: 0.5 });
    const first = matchLocal(submap.grid!, pts, { predicted, window, prior: priorWeights(long, P), tryQuick: true }, P)!;
    expect(judgeMatch(first, P).accepted).toBe(false);
    const out = matchScan(submap, pts, { hypotheses: [hyp(predicted)], local: truth, lost: false, implausible: false }, P);
    expect(out.note).toMatch(/wider search/);
    expect(judgeMatch(out.result, P).accepted).toBe(true);
    expectNear(out.result!.pose, truth, 0.03, 0.02);
  });

  it('weights the odometry prior by the step: strong after a standstill, weak after a long step, fixed without', () => {
    const still = priorWeights(odomStep({ x: 0, y: 0, theta: 0 }), P);
    const long = priorWeights(odomStep({ x: 1, y: 0, theta: 0.5 }), P);
    expect(still.translation).toBe(P.odomPriorMaxWeight);
    expect(long.translation).toBeLessThan(still.translation);
    expect(long.translation).toBeGreaterThanOrEqual(P.priorTranslationWeight);
    expect(priorWeights(odomStep(null), P)).toEqual({ translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom });
  });

  it('judges matches: a bad score is rejected unless the scan barely overlaps the map', () => {
    const m = (score: number, overlap: number): MatchResult => ({ pose: truth, score, overlap, quick: false });
    expect(judgeMatch(null, P)).toEqual({ accepted: false, littleOverlap: false });
    expect(judgeMatch(m(0.9, 0.9), P)).toEqual({ accepted: true, littleOverlap: false });
    expect(judgeMatch(m(0.3, 0.9), P)).toEqual({ accepted: false, littleOverlap: false });
    expect(judgeMatch(m(0.3, 0.1), P)).toEqual({ accepted: true, littleOverlap: true });
  });

  it('gets lost after lostAfter rejections (at once after a jump), and gives up after as many again', () => {
    const h = new LostDetector();
    const states = Array.from({ length: 2 * P.lostAfter }, () => h.rejected(false, P.lostAfter));
    expect(states).toEqual([null, null, 'lost', null, null, 'new-segment']);
    h.matched();
    expect(h.lost).toBe(false);
    expect(h.rejected(true, P.lostAfter)).toBe('lost');
    expect(h.failures).toBe(1);
  });
});
