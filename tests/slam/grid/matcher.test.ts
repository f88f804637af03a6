import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { compose, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { parseCarmenLine } from '../../../src/io/carmen/parse.js';
import { laserRecordToScan } from '../../../src/io/carmen/scan.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';
import { correlativeSearch } from '../../../src/slam/grid/correlative-search.js';
import { gaussNewtonMatch } from '../../../src/slam/grid/gauss-newton-matcher.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { castScan, clutteredRoom } from './synthetic.js';
import { angleErr, coarseField, fineField, gridFrom } from './helpers.js';

/** The engine's per-scan matcher: coarse correlative search, then Gauss-Newton coarse and fine. */
function match(g: ReturnType<typeof gridFrom>, pts: Float64Array, guess: Pose2): Pose2 {
  const cs = correlativeSearch(coarseField(g), pts, guess, { window: { linear: 0.3, angular: (25 * Math.PI) / 180 }, linearStep: 0.1, angularStep: Math.PI / 180 });
  const prior = { prior: guess, translationWeight: 0.5, rotationWeight: 0.5, iterations: 8 };
  const gc = gaussNewtonMatch(coarseField(g), pts, cs.pose, prior);
  return gaussNewtonMatch(fineField(g), pts, gc.pose, prior).pose;
}

describe('scan matcher', () => {
  const walls = clutteredRoom();
  const rng = new Rng(7);
  const mapPoses = [
    { x: 0, y: 0, theta: 0 },
    { x: 0.4, y: 0.3, theta: 0.3 },
    { x: 1.2, y: 0.1, theta: -0.4 },
  ];
  const grid = gridFrom(mapPoses.map((p) => ({ scan: castScan(walls, p, { sigma: 0.005, rng }), pose: p })));

  it('recovers known offsets of a synthetic scan (up to 0.25 m and 20°)', () => {
    const truth = { x: 0.7, y: 0.4, theta: 0.15 };
    const scan = castScan(walls, truth, { sigma: 0.005, rng });
    const pts = prepareScan(scan, P.maxRange, P.clearDistance, P.matchPoints).match;
    for (const off of [
      { x: 0.2, y: -0.15, theta: (8 * Math.PI) / 180 },
      { x: -0.25, y: 0.1, theta: (-20 * Math.PI) / 180 },
      { x: 0.05, y: 0.2, theta: (15 * Math.PI) / 180 },
      { x: 0, y: 0, theta: 0 },
    ]) {
      const guess = { x: truth.x + off.x, y: truth.y + off.y, theta: truth.theta + off.theta };
      const got = match(grid, pts, guess);
      // The odometry prior (weight 0.5) biases the result by about a centimetre at 0.25 m off.
      expect(Math.hypot(got.x - truth.x, got.y - truth.y)).toBeLessThan(0.02);
      expect(angleErr(got.theta, truth.theta)).toBeLessThan((0.5 * Math.PI) / 180);
    }
  });

  it('Gauss-Newton alone converges from a few centimetres and degrees, and scores the match', () => {
    const truth = { x: 0.9, y: -0.2, theta: -0.2 };
    const pts = prepareScan(castScan(walls, truth, { sigma: 0.005, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;
    const r = gaussNewtonMatch(fineField(grid), pts, { x: truth.x + 0.03, y: truth.y - 0.03, theta: truth.theta + 0.03 }, { prior: truth, translationWeight: 0, rotationWeight: 0, iterations: 20 });
    expect(Math.hypot(r.pose.x - truth.x, r.pose.y - truth.y)).toBeLessThan(0.01);
    expect(angleErr(r.pose.theta, truth.theta)).toBeLessThan((0.3 * Math.PI) / 180);
    expect(r.knownScore).toBeGreaterThan(0.9);
    // The same scan 0.5 m off lands in free space: the score says the match failed.
    const bad = gaussNewtonMatch(fineField(grid), pts, { x: truth.x + 0.5, y: truth.y, theta: truth.theta + 0.6 }, { prior: truth, translationWeight: 0, rotationWeight: 0, iterations: 0 });
    expect(bad.knownScore).toBeLessThan(P.minMatchScore);
    expect(r.knownScore).toBeGreaterThan(P.minMatchScore);
  });

  it('recovers known offsets on real scans (Intel lab, first scans, reference poses)', () => {
    const text = readFileSync(join(import.meta.dirname, 'fixtures', 'intel-first-6-scans.log'), 'utf8');
    const recs = text
      .split('\n')
      .map((l, i) => parseCarmenLine(l, i + 1))
      .filter((r): r is Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }> => r !== null && r.type === 'FLASER');
    expect(recs.length).toBe(6);
    const items = recs.map((r) => ({ scan: laserRecordToScan(r).scan, pose: r.laserPose }));
    // Map from scans 0..2 and 4..5, match scan 3 from offset guesses.
    const g = gridFrom([...items.slice(0, 3), ...items.slice(4)]);
    const truth = items[3]!.pose;
    const pts = prepareScan(items[3]!.scan, P.maxRange, P.clearDistance, P.matchPoints).match;
    for (const off of [
      { x: 0.15, y: -0.1, theta: 0.08 },
      { x: -0.1, y: 0.2, theta: -0.12 },
    ]) {
      const got = match(g, pts, compose(truth, off));
      // The reference itself came out of a SLAM system: a few centimetres is agreement.
      expect(Math.hypot(got.x - truth.x, got.y - truth.y)).toBeLessThan(0.04);
      expect(angleErr(got.theta, truth.theta)).toBeLessThan((1 * Math.PI) / 180);
    }
  });

  it('a step whose turn the odometry misjudged: the travel of the prior turns with the matched heading about where the step began', () => {
    // The robot drove 1.2 m while turning 0.4 rad; its base reported 0.6 rad, and (turning while
    // it drove) sent the travel out half that error, 0.1 rad, to the left: the prediction is
    // 0.12 m beside the truth and 0.2 rad off. The map decides the heading (weak rotation prior),
    // and a firm translation prior (σ ≈ 4 cm) then holds the travel where the misjudged turn put
    // it, unless it turns with the heading the scan found.
    const from = { x: -0.5, y: -0.6, theta: 0.2 };
    const step = { x: 1.2 * Math.cos(0.2), y: 1.2 * Math.sin(0.2), theta: 0.4 };
    const truth = compose(from, step);
    const tilt = 0.1;
    const reported = { x: Math.cos(tilt) * step.x - Math.sin(tilt) * step.y, y: Math.sin(tilt) * step.x + Math.cos(tilt) * step.y, theta: step.theta + 2 * tilt };
    const predicted = compose(from, reported);
    expect(Math.hypot(predicted.x - truth.x, predicted.y - truth.y)).toBeGreaterThan(0.1);
    const seen = [from, { x: 0.2, y: -0.3, theta: 0.4 }, { x: 0.8, y: 0.2, theta: 0.7 }, { x: 1.5, y: -0.5, theta: -0.3 }];
    const map = fineField(gridFrom(seen.map((p) => ({ scan: castScan(walls, p, { sigma: 0.002, rng }), pose: p }))));
    const pts = prepareScan(castScan(walls, truth, { sigma: 0.002, rng }), P.maxRange, P.clearDistance, P.matchPoints).match;
    const weights = { prior: predicted, translationWeight: 4, rotationWeight: 0.05, iterations: 20 };
    const init = { x: truth.x + 0.03, y: truth.y - 0.02, theta: truth.theta + 0.02 };
    const plain = gaussNewtonMatch(map, pts, init, weights).pose;
    const turned = gaussNewtonMatch(map, pts, init, { ...weights, pivot: { x: from.x, y: from.y } }).pose;
    // Held by the prior where the reported turn sent it: 3 cm off (the map alone ends 1 cm off).
    expect(Math.hypot(plain.x - truth.x, plain.y - truth.y)).toBeGreaterThan(0.02);
    expect(Math.hypot(turned.x - truth.x, turned.y - truth.y)).toBeLessThan(0.01);
    expect(angleErr(turned.theta, truth.theta)).toBeLessThan((0.5 * Math.PI) / 180);
    // A motion expected to misjudge its turn by σ = 0.01 rad turns its travel by at most 1.5σ:
    // a heading 0.2 rad off is not its error, and the travel stays about where it said.
    const capped = gaussNewtonMatch(map, pts, init, { ...weights, pivot: { x: from.x, y: from.y, sigma: 0.01 } }).pose;
    expect(Math.hypot(capped.x - truth.x, capped.y - truth.y)).toBeGreaterThan(0.02);
  });
});
