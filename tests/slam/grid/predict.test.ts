import { describe, expect, it } from 'vitest';
import { compose, type Pose2 } from '../../../src/core/pose.js';
import { DEFAULT_GRID_SLAM_PARAMS, type GridSlamParams } from '../../../src/slam/grid/params.js';
import { MotionPredictor, OdometryCalibration } from '../../../src/slam/grid/predict.js';

const P = DEFAULT_GRID_SLAM_PARAMS;
const odom = (stamp: number, x: number, y = 0, theta = 0) => ({ stamp, pose: { x, y, theta } });

/** Feeds (stamp, odometry) pairs, closing every scan; returns the last step. */
function feed(pred: MotionPredictor, steps: { stamp: number; pose: Pose2 }[]) {
  let last = pred.observe(steps[0]!, steps[0]!.stamp);
  pred.endScan(steps[0]!.stamp);
  for (const s of steps.slice(1)) {
    last = pred.observe(s, s.stamp);
    pred.endScan(s.stamp);
  }
  return last;
}

/**
 * Odometry reports 0.2 s apart, each 0.1 m further on, scans 0..last, each step confirmed by the
 * scans (trusted); returns the last pose and the next scan's stamp.
 */
function confirmedSteps(pred: MotionPredictor, last: number): { local: Pose2; t: number } {
  let local: Pose2 = { x: 0, y: 0, theta: 0 };
  for (let k = 0; k <= last; k++) {
    const step = pred.observe(odom(0.2 * k, 0.1 * k), 0.2 * k);
    if (k > 0) {
      const to = compose(local, step.delta!);
      pred.trusted(local, to, step, null);
      local = to;
    }
    pred.endScan(0.2 * k);
  }
  return { local, t: 0.2 * (last + 1) };
}

function expectPose(p: Pose2, q: Pose2): void {
  expect(p.x).toBeCloseTo(q.x, 12);
  expect(p.y).toBeCloseTo(q.y, 12);
  expect(p.theta).toBeCloseTo(q.theta, 12);
}

describe('GridSlam predict stage', () => {
  it('with odometry: the prediction is the odometry increment applied to the last pose', () => {
    const pred = new MotionPredictor(P);
    const step = feed(pred, [odom(0, 1, 2, 0.5), odom(0.2, 1.1, 2.05, 0.55)]);
    expect(step.useOdom).toBe(true);
    expect(step.jumped).toBe(false);
    expect(step.dt).toBeCloseTo(0.2, 12);
    const local = { x: -3, y: 4, theta: 1 };
    const p = pred.predict(local, step);
    expectPose(p.pose, compose(local, step.delta!));
    expect(p.scale).toBe(1);
  });

  it('an odometry jump (too far, or too fast for any wheel) is flagged and not used', () => {
    const far = new MotionPredictor(P);
    const stepFar = feed(far, [odom(0, 0), odom(5, P.jumpDistance + 0.5)]);
    expect(stepFar.jumped).toBe(true);
    expect(stepFar.warning).toMatch(/odometry step of 2\.50 m, 0° in 5\.00 s is not plausible/);
    const local = { x: 1, y: 1, theta: 0.3 };
    // A jump predicts no motion: relocalisation searches around the odometry and the last pose.
    expectPose(far.predict(local, stepFar).pose, local);

    // 0.8 m in 0.1 s: speed is judged over at least 0.2 s, 4 m/s > jumpSpeed.
    const fast = new MotionPredictor(P);
    expect(feed(fast, [odom(0, 0), odom(0.1, 0.8)]).jumped).toBe(true);
    // A 180° turn in 0.2 s is 15.7 rad/s > jumpAngularSpeed.
    const spin = new MotionPredictor(P);
    expect(feed(spin, [odom(0, 0), odom(0.2, 0, 0, Math.PI - 0.01)]).jumped).toBe(true);
    // 0.5 m in 0.2 s (2.5 m/s) is fast but a wheel can do it.
    const ok = new MotionPredictor(P);
    const stepOk = feed(ok, [odom(0, 0), odom(0.2, 0.5)]);
    expect(stepOk.jumped).toBe(false);
    expect(stepOk.warning).toBeUndefined();
  });

  it('without odometry: constant velocity from the last trusted step, none after an untrusted one', () => {
    const pred = new MotionPredictor(P);
    // 'auto' ignores odometry that never moved (an LDS without wheels reports the origin).
    const step = feed(pred, [odom(0, 0), odom(0.2, 0)]);
    expect(step.useOdom).toBe(false);
    expect(step.delta).toBeNull();
    const local = { x: 2, y: 0, theta: Math.PI / 2 };
    // No motion seen yet: stays put.
    expectPose(pred.predict(local, step).pose, local);
    // A matched step of 6 cm and 0.02 rad over 0.2 s: 0.3 m/s, 0.1 rad/s.
    pred.trusted({ x: 0, y: 0, theta: 0 }, { x: 0.06, y: 0, theta: 0.02 }, { ...step, dt: 0.2 }, null);
    const next = feed(pred, [odom(0.5, 0)]);
    expect(next.dt).toBeCloseTo(0.3, 12);
    expectPose(pred.predict(local, next).pose, compose(local, { x: 0.09, y: 0, theta: 0.03 }));
    // Without odometry the hypotheses are constant velocity (per second first: the stamps are sane;
    // then per scan, the step 1.5 times as long as the last), then standing still.
    const hyps = pred.hypotheses(local, next);
    expect(hyps.map((h) => h.kind)).toEqual(['constant-velocity', 'constant-velocity', 'stationary']);
    expectPose(hyps[0]!.pose, compose(local, { x: 0.09, y: 0, theta: 0.03 }));
    expectPose(hyps[1]!.pose, compose(local, { x: 0.06, y: 0, theta: 0.02 }));
    // A kept prediction (untrusted) stops the constant-velocity guess.
    pred.untrusted();
    expectPose(pred.predict(local, next).pose, local);
  });

  it.each([
    ['a step as long as the last: one reading', 0.2, [0.06]],
    ['one scan lost (2.0 periods): the same step, and the same speed over twice the time', 0.4, [0.06, 0.12]],
    ['a stamp that jitters (2.2 periods): the same step first, then the same speed', 0.44, [0.06, 0.132]],
    ['three periods or more (a gap): the same step only', 0.6, [0.06]],
  ] as const)('constant velocity without odometry, %s', (_, dt, expected) => {
    const pred = new MotionPredictor(P);
    const step = feed(pred, [odom(0, 0), odom(0.2, 0)]);
    pred.trusted({ x: 0, y: 0, theta: 0 }, { x: 0.06, y: 0, theta: 0 }, { ...step, dt: 0.2 }, null);
    const next = feed(pred, [odom(0.2 + dt, 0)]);
    const local = { x: 1, y: 2, theta: 0 };
    const cv = pred.hypotheses(local, next).filter((h) => h.kind === 'constant-velocity');
    expect(cv.map((h) => h.pose.x - local.x).map((x) => +x.toFixed(6))).toEqual(expected);
  });

  it("'ignore' never uses odometry, 'use' trusts it even before it moves; broken poses count as none", () => {
    const ignore = new MotionPredictor({ ...P, odometry: 'ignore' } as GridSlamParams);
    expect(feed(ignore, [odom(0, 0), odom(0.2, 0.1)]).useOdom).toBe(false);
    const use = new MotionPredictor({ ...P, odometry: 'use' } as GridSlamParams);
    expect(feed(use, [odom(0, 0), odom(0.2, 0)]).useOdom).toBe(true);
    const auto = new MotionPredictor(P);
    const step = feed(auto, [odom(0, 0.1), { stamp: 0.2, pose: { x: NaN, y: 0, theta: 0 } }]);
    expect(step.useOdom).toBe(false);
  });

  it('the calibration learns distance and turn factors once it has enough information, clamped', () => {
    const cal = new OdometryCalibration();
    // Odometry reports 2 % too far and turns 3 % too much: matched = odometry / 1.02, / 1.03.
    const odomStep = { x: 0.1, y: 0.01, theta: 0.05 };
    const matched = { x: 0.1 / 1.02, y: 0.01 / 1.02, theta: 0.05 / 1.03 };
    cal.learn(matched, odomStep, 0.999);
    expect(cal.scales(0.1)).toEqual({ scale: 1, turnScale: 1 }); // too little information yet
    for (let k = 0; k < 2000; k++) cal.learn(matched, odomStep, 0.999);
    const s = cal.scales(0.1);
    expect(s.scale).toBeCloseTo(1 / 1.02, 9);
    expect(s.turnScale).toBeCloseTo(1 / 1.03, 9);
    expect(cal.scales(0.01)).toEqual({ scale: 0.99, turnScale: 0.99 }); // clamped to 1 ± max
    expect(cal.scales(0)).toEqual({ scale: 1, turnScale: 1 }); // max 0 = off
  });

  it('a stall: frozen odometry offers constant velocity next to it; the catch-up offers the motion since odometry last agreed', () => {
    const pred = new MotionPredictor(P);
    // The robot drives 8 cm per scan; odometry agrees for 10 scans...
    let local: Pose2 = { x: 0, y: 0, theta: 0 };
    let o: Pose2 = { x: 0, y: 0, theta: 0 };
    const stepOf = { x: 0.08, y: 0, theta: 0.05 };
    let t = 0;
    pred.endScan(pred.observe({ stamp: t, pose: o }, t).dt);
    for (let k = 1; k <= 10; k++) {
      t += 0.2;
      o = compose(o, stepOf);
      const st = pred.observe({ stamp: t, pose: o }, t);
      const next = compose(local, stepOf);
      pred.trusted(local, next, st, { translation: 0.002, rotation: 0.002 });
      local = next;
      pred.endScan(t);
    }
    const anchorPose = local;
    // ...then freezes for 4 scans while the robot keeps going (tracked by constant velocity).
    for (let k = 0; k < 4; k++) {
      t += 0.2;
      const st = pred.observe({ stamp: t, pose: o }, t);
      expect(st.frozen).toBe(true);
      const h = pred.hypotheses(local, st);
      expect(h.map((x) => x.kind)).toEqual(k === 0 ? ['odometry', 'constant-velocity', 'moved-while-frozen'] : ['odometry', 'since-anchor', 'constant-velocity', 'moved-while-frozen']);
      expectPose(h.find((x) => x.kind === 'constant-velocity')!.pose, compose(local, stepOf));
      const next = compose(local, stepOf);
      pred.trusted(local, next, st, null);
      local = next;
      pred.endScan(t);
    }
    // The catch-up: 5 steps in one (0.4 m, 14°) in 0.2 s, far beyond the steps of late: implausible.
    t += 0.2;
    for (let k = 0; k < 5; k++) o = compose(o, stepOf);
    const st = pred.observe({ stamp: t, pose: o }, t);
    expect(st.jumped).toBe(true);
    expect(st.warning).toMatch(/not plausible .*the scan decides/);
    const h = pred.hypotheses(local, st);
    expect(h[0]!.kind).toBe('since-anchor');
    // Since the anchor: 5 steps from where odometry last agreed = where the robot really is.
    let truth = anchorPose;
    for (let k = 0; k < 5; k++) truth = compose(truth, stepOf);
    expectPose(h[0]!.pose, truth);
    // The raw catch-up applied to the tracked pose would count the stall's motion twice.
    const odo = h.find((x) => x.kind === 'odometry')!;
    expect(Math.hypot(odo.pose.x - truth.x, odo.pose.y - truth.y)).toBeGreaterThan(0.25);
    expect(odo.prior.translation).toBe(P.priorTranslationWeightNoOdom);
  });

  it('learns a base that turns badly: the rotation prior weakens and the window widens; good odometry is never believed better than configured', () => {
    const bad = new MotionPredictor(P);
    const good = new MotionPredictor(P);
    const step = { x: 0.5, y: 0, theta: 0.3 };
    const base = bad.error.prior(step);
    for (let k = 0; k < 300; k++) {
      // Rotation errs by ~0.2 rad per unit of motion (0.8 m + rad here), alternating in sign; translation is fine.
      bad.error.learn(step, { translation: 0.01, rotation: (k % 2 ? 1 : -1) * 0.16 });
      good.error.learn(step, { translation: 0.0005, rotation: 0.0005 });
    }
    expect(bad.error.rateR).toBeGreaterThan(0.15);
    expect(bad.error.rateT).toBe(P.odomPriorSigmaPerMetre);
    expect(bad.error.prior(step).rotation).toBeLessThan(base.rotation / 5);
    expect(bad.error.prior(step).translation).toBe(base.translation);
    expect(bad.error.window(step).angular).toBeGreaterThan(P.searchAngular);
    expect(good.error.rateR).toBe(P.odomPriorSigmaPerMetre);
    expect(good.error.prior(step)).toEqual(base);
  });
  it('after odometry the stall smoother spread (estimated), the catch-up scan searches the measured motion since the last measured agreement first', () => {
    const pred = new MotionPredictor(P);
    // Measured steps of 0.1 m that the scans confirm: the anchor follows them up to x = 0.5.
    let { local, t } = confirmedSteps(pred, 5);
    // Two held scans with spread guesses (0.6, 0.7); the scans put the robot at 0.65 and 0.8.
    for (const [guess, matched] of [[0.6, 0.65], [0.7, 0.8]] as const) {
      const step = pred.observe({ ...odom(t, guess), estimated: true }, t);
      expect(step.estimated && step.estimatedPose).toBe(true);
      const hyps = pred.hypotheses(local, step);
      // A guess: searched with the no-odometry prior, constant velocity next to it.
      expect(hyps[0]!.prior.translation).toBe(P.priorTranslationWeightNoOdom);
      expect(hyps.map((h) => h.kind)).toContain('constant-velocity');
      const to = { x: matched, y: 0, theta: 0 };
      pred.trusted(local, to, step, { translation: 0.1, rotation: 0 });
      local = to;
      pred.endScan(t);
      t += 0.2;
    }
    // The catch-up: measured again at 0.9. Its increment starts from a guess (0.7), so the
    // odometry's own motion since the anchor (0.5 → 0.9, applied at 0.5) comes first.
    const step = pred.observe(odom(t, 0.9), t);
    expect(step.estimated).toBe(true);
    expect(step.estimatedPose).toBe(false);
    const hyps = pred.hypotheses(local, step);
    expect(hyps[0]!.kind).toBe('since-anchor');
    expectPose(hyps[0]!.pose, { x: 0.9, y: 0, theta: 0 });
  });
  it('a frozen report (the odometry repeated itself while the robot had been moving) is searched as widely as no odometry', () => {
    const pred = new MotionPredictor(P);
    const { local } = confirmedSteps(pred, 3);
    // The very same report again (a stall).
    const step = pred.observe(odom(0.8, 0.1 * 3), 0.8);
    expect(step.frozen).toBe(true);
    const still = pred.hypotheses(local, step).find((h) => h.kind === 'odometry')!;
    expect(still.window.linear).toBeGreaterThanOrEqual(P.searchLinearNoOdom);
    expect(still.window.angular).toBeGreaterThanOrEqual(P.searchAngularNoOdom);
    expect(still.tryQuick).toBe(false);
    // The frozen report pulls as "it barely moved" does; the same place is also searched without
    // that pull, and a match from there must fit clearly (a carry explains a frozen report too).
    const free = pred.hypotheses(local, step).find((h) => h.kind === 'moved-while-frozen')!;
    expectPose(free.pose, still.pose);
    expect(free.window).toEqual(still.window);
    expect(free.prior.rotation).toBeLessThan(still.prior.rotation / 10);
    expect(free.needs).toBe(P.quickMatchScore);
  });

  it('a frozen report after a gap in the scans (a possible carry) is not searched without its pull', () => {
    const pred = new MotionPredictor(P);
    const { local } = confirmedSteps(pred, 3);
    // The same report 2 s later (ten scan periods lost): the verified wide search decides, not a free one.
    const step = pred.observe(odom(0.8, 0.1 * 3), 2.6);
    expect(step.frozen).toBe(true);
    expect(step.gap).toBe(true);
    expect(pred.hypotheses(local, step).map((h) => h.kind)).not.toContain('moved-while-frozen');
  });
});
