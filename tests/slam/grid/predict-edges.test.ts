/**
 * GridSlam's predict stage at its edges (what mutation testing found unguarded, docs/testing.md):
 * the learnt calibration applied to the prediction, constant velocity without odometry, which
 * hypotheses may take the quick path, and when a confirmed catch-up moves the anchor.
 */
import { describe, expect, it } from 'vitest';
import { compose, type Pose2 } from '../../../src/core/pose.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { MotionPredictor, OdometryCalibration } from '../../../src/slam/grid/predict.js';

const O = (stamp: number, x: number, y = 0, theta = 0, estimated = false) => ({ stamp, pose: { x, y, theta }, ...(estimated ? { estimated } : {}) });

function expectPose(p: Pose2, q: Pose2, digits = 9): void {
  expect(p.x).toBeCloseTo(q.x, digits);
  expect(p.y).toBeCloseTo(q.y, digits);
  expect(p.theta).toBeCloseTo(q.theta, digits);
}

/** A predictor that saw `n` measured steps of `step`, each confirmed by the scans; returns it, the pose and the time. */
function driven(n: number, step: Pose2, params = P) {
  const pred = new MotionPredictor(params);
  let local: Pose2 = { x: 0, y: 0, theta: 0 };
  let odom: Pose2 = { x: 0, y: 0, theta: 0 };
  let t = 0;
  pred.observe({ stamp: t, pose: odom }, t);
  pred.endScan(t);
  for (let k = 0; k < n; k++) {
    t += 0.2;
    odom = compose(odom, step);
    const s = pred.observe({ stamp: t, pose: odom }, t);
    const to = compose(local, step);
    pred.trusted(local, to, s, null, 'odometry');
    local = to;
    pred.endScan(t);
  }
  return { pred, local, odom, t };
}

describe('GridSlam predict stage at its edges', () => {
  it('applies the learnt calibration to the prediction and the odometry hypothesis (distance × scale, turn × turn scale)', () => {
    const on = { ...P, odomCalibrationMax: 0.2 };
    const { pred, local, odom, t } = driven(3, { x: 0.1, y: 0, theta: 0 }, on);
    // The scans say the base drives 10 % farther and turns 10 % more than it reports.
    for (let k = 0; k < 40; k++) pred.calibrate({ x: 0, y: 0, theta: 0 }, { x: 0.55, y: 0.11, theta: 0.33 }, { x: 0.5, y: 0.1, theta: 0.3 });
    expect(pred.calibration.scales(on.odomCalibrationMax).scale).toBeCloseTo(1.1, 9);
    const step = pred.observe({ stamp: t + 0.2, pose: compose(odom, { x: 0.2, y: 0.05, theta: 0.1 }) }, t + 0.2);
    const want = compose(local, { x: 0.22, y: 0.055, theta: 0.11 });
    const p = pred.predict(local, step);
    expect(p.scale).toBeCloseTo(1.1, 9);
    expect(p.turnScale).toBeCloseTo(1.1, 9);
    expectPose(p.pose, want);
    expectPose(pred.hypotheses(local, step).find((h) => h.kind === 'odometry')!.pose, want);
  });

  it('the calibration waits for enough information: one matched step changes nothing', () => {
    const c = new OdometryCalibration();
    c.learn({ x: 0.55, y: 0, theta: 0.33 }, { x: 0.5, y: 0, theta: 0.3 }, 0.999);
    expect(c.scales(0.2)).toEqual({ scale: 1, turnScale: 1 });
  });

  it('without odometry the prediction is constant velocity per second; an implausible step predicts no motion', () => {
    const blind = driven(3, { x: 0.1, y: 0.02, theta: 0.05 }, { ...P, odometry: 'ignore' });
    const s = blind.pred.observe({ stamp: blind.t + 0.3, pose: blind.odom }, blind.t + 0.3);
    expect(s.useOdom).toBe(false);
    // 0.3 s at the last trusted step's velocity (it took 0.2 s): 1.5 steps.
    expectPose(blind.pred.predict(blind.local, s).pose, compose(blind.local, { x: 0.15, y: 0.03, theta: 0.075 }));
    // A stamp 50 ms back (a jittering driver): no motion, not a step backwards.
    const back = blind.pred.observe({ stamp: blind.t - 0.05, pose: blind.odom }, blind.t - 0.05);
    expect(back.dt).toBeLessThan(0);
    expectPose(blind.pred.predict(blind.local, back).pose, blind.local);

    const moving = driven(3, { x: 0.1, y: 0.02, theta: 0.05 });
    const jump = moving.pred.observe({ stamp: moving.t + 0.2, pose: compose(moving.odom, { x: 3, y: 0, theta: 0 }) }, moving.t + 0.2);
    expect(jump.jumped).toBe(true);
    expectPose(moving.pred.predict(moving.local, jump).pose, moving.local);
  });

  it('only a plausible measured odometry step is tried on the quick path, and only it carries its expected error', () => {
    const { pred, local, odom, t } = driven(10, { x: 0.08, y: 0, theta: 0.05 });
    // An ordinary step: the odometry alone, quick path allowed, with its sigma.
    const plain = pred.hypotheses(local, pred.observe({ stamp: t + 0.2, pose: compose(odom, { x: 0.08, y: 0, theta: 0.05 }) }, t + 0.2));
    expect(plain.map((h) => h.kind)).toEqual(['odometry']);
    expect(plain[0]!.tryQuick).toBe(true);
    expect(plain[0]!.sigma).toBeDefined();
    // Frozen (the same report again, later): nothing tries quick.
    const frozenStep = pred.observe({ stamp: t + 0.4, pose: compose(odom, { x: 0.08, y: 0, theta: 0.05 }) }, t + 0.4);
    expect(frozenStep.frozen).toBe(true);
    for (const h of pred.hypotheses(local, frozenStep)) expect(h.tryQuick, h.kind).toBe(false);
    pred.endScan(t + 0.4);
    // Implausible (a catch-up far beyond the steps of late): nothing tries quick, no sigma on it.
    const jump = pred.observe({ stamp: t + 0.6, pose: compose(odom, { x: 1.5, y: 0, theta: 0.9 }) }, t + 0.6);
    expect(jump.jumped).toBe(true);
    const hs = pred.hypotheses(local, jump);
    expect(hs.map((h) => h.kind)).toContain('since-anchor');
    for (const h of hs) expect(h.tryQuick, h.kind).toBe(false);
    for (const h of hs.filter((x) => x.kind === 'odometry')) expect(h.sigma).toBeUndefined();
    // A relocalised place offered by a wide search is no quick path either.
    pred.relocalised({ x: 5, y: 5, theta: 1 }, jump);
    pred.endScan(t + 0.6);
    const after = pred.hypotheses(local, pred.observe({ stamp: t + 0.8, pose: compose(odom, { x: 1.6, y: 0, theta: 0.9 }) }, t + 0.8));
    expect(after[0]!.kind).toBe('relocalised');
    expect(after[0]!.tryQuick).toBe(false);
  });

  it('a spread guess is no quick path; constant velocity stands next to it, and nothing else but at the catch-up', () => {
    const { pred, local, t } = driven(5, { x: 0.1, y: 0, theta: 0 });
    const guess = pred.hypotheses(local, pred.observe(O(t + 0.2, 0.6, 0, 0, true), t + 0.2));
    expect(guess.map((h) => h.kind)).toEqual(['odometry', 'constant-velocity']);
    for (const h of guess) expect(h.tryQuick, h.kind).toBe(false);
  });

  it('constant velocity without odometry searches at least the no-odometry window, and half the last step beyond it', () => {
    const small = driven(3, { x: 0.1, y: 0, theta: 0.05 }, { ...P, odometry: 'ignore' });
    const cv = (d: ReturnType<typeof driven>) => d.pred.hypotheses(d.local, d.pred.observe({ stamp: d.t + 0.2, pose: d.odom }, d.t + 0.2)).find((h) => h.kind === 'constant-velocity')!;
    expect(cv(small).window).toEqual({ linear: P.searchLinearNoOdom, angular: P.searchAngularNoOdom });
    const big = driven(3, { x: 1.2, y: 0, theta: 2 }, { ...P, odometry: 'ignore' });
    expect(cv(big).window.linear).toBeCloseTo(0.6, 9);
    expect(cv(big).window.angular).toBeCloseTo(1, 9);
  });

  describe('the anchor after a catch-up', () => {
    /**
     * Measured steps to x = 0.5, a stall of two spread guesses, the catch-up at x = 1.0 placed by
     * the scans at `placed` from hypothesis `kind`, then eight guesses (each 2 cm short of the
     * guessed 0.1 m: the scans disagree with the guess) and a measured report at 1.9.
     */
    function secondCatchUp(placed: Pose2, kind: string, catchUpEstimated = false) {
      const pred = new MotionPredictor(P);
      let local: Pose2 = { x: 0, y: 0, theta: 0 };
      let t = 0;
      const scan = (o: ReturnType<typeof O>, to: Pose2 | null, k = 'odometry') => {
        const step = pred.observe(o, t);
        const hyps = pred.hypotheses(local, step);
        if (to) {
          pred.trusted(local, to, step, null, k);
          local = to;
        }
        pred.endScan(t);
        t += 0.2;
        return hyps;
      };
      for (let k = 0; k <= 5; k++) scan(O(t, 0.1 * k), k > 0 ? { x: 0.1 * k, y: 0, theta: 0 } : null);
      scan(O(t, 0.6, 0, 0, true), { x: 0.6, y: 0, theta: 0 });
      scan(O(t, 0.7, 0, 0, true), { x: 0.7, y: 0, theta: 0 });
      scan(O(t, 1.0, 0, 0, catchUpEstimated), placed, kind);
      for (let k = 1; k <= 8; k++) scan(O(t, 1.0 + 0.1 * k, 0, 0, true), { x: placed.x + 0.08 * k, y: placed.y, theta: placed.theta });
      return scan(O(t, 1.9), null)[0]!;
    }

    it('moves to a catch-up the scans confirmed from the motion since the anchor', () => {
      // ACES, stall seed 2: two stalls a scan apart, the first caught up by an implausible step.
      // Anchored still before the first, the second catch-up was too old to be offered, and the
      // chained guesses of the held scans put the robot 110° wrong for the rest of the run.
      const h = secondCatchUp({ x: 1.0, y: 0, theta: 0 }, 'since-anchor');
      expect(h.kind).toBe('since-anchor');
      expectPose(h.pose, { x: 1.9, y: 0, theta: 0 });
    });

    it('stays when the catch-up was placed from another hypothesis, when the scans put it elsewhere, or when its report was itself a guess', () => {
      for (const [placed, kind, estimated] of [
        [{ x: 1.0, y: 0, theta: 0 }, 'odometry', false],
        [{ x: 1.6, y: 0.4, theta: 0.5 }, 'since-anchor', false],
        [{ x: 1.0, y: 0, theta: 0 }, 'since-anchor', true],
      ] as const) {
        const h = secondCatchUp(placed, kind, estimated);
        // Not anchored at the catch-up: the anchor (x = 0.5) is too old to offer by now.
        expect(h.kind, `${kind} at ${placed.x}, estimated ${estimated}`).not.toBe('since-anchor');
      }
    });
  });
});
