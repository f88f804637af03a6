import { describe, expect, it } from 'vitest';
import { absoluteTrajectoryError, alignRigid2D, localError, relativeError, revisitError, revisitPairs, scoreTrajectory } from '../../src/eval/index.js';
import { parsePosesTsv, formatPosesTsv } from '../../src/eval/poses-tsv.js';
import { compose, type Pose2 } from '../../src/core/pose.js';

const line = (n: number, step = 1): Pose2[] => Array.from({ length: n }, (_, i) => ({ x: i * step, y: 0, theta: 0 }));

describe('relative-motion error (Kümmerle et al. 2009)', () => {
  it('is zero for the truth and for any rigidly moved copy of it', () => {
    const truth = line(10).map((p, i) => ({ ...p, theta: i * 0.1 }));
    const moved = truth.map((p) => compose({ x: 5, y: -3, theta: 1.2 }, p));
    for (const est of [truth, moved]) {
      const e = localError(est, truth);
      expect(e.trans.mean).toBeCloseTo(0, 12);
      expect(e.rot.mean).toBeCloseTo(0, 10);
      expect(e.count).toBe(9);
    }
  });

  it('measures a step that is 10 cm too long and a 2° heading slip', () => {
    const truth = line(4);
    // Step 1→2 is 1.1 m instead of 1 m; after it everything shifts, so only that relation is wrong.
    const est = [{ x: 0, y: 0, theta: 0 }, { x: 1, y: 0, theta: 0 }, { x: 2.1, y: 0, theta: 0 }, { x: 3.1, y: 0, theta: 0 }];
    const e = localError(est, truth);
    expect(e.trans.mean).toBeCloseTo(0.1 / 3, 12);
    expect(e.trans.std).toBeCloseTo(Math.sqrt((0.1 * 0.1) / 3 - (0.1 / 3) ** 2), 12);
    const slip = truth.map((p, i) => ({ ...p, theta: i >= 2 ? (2 * Math.PI) / 180 : 0 }));
    const r = localError(slip, truth);
    expect(r.rot.mean).toBeCloseTo(2 / 3, 10); // degrees
    // The slip also swings the next step: seen from the slipped pose, 1 m ahead is off by 2·sin 1°.
    expect(r.trans.mean).toBeCloseTo((2 * Math.sin(Math.PI / 180)) / 3, 12);
  });

  it('wraps angles: +179° vs −179° is 2° apart', () => {
    const truth = [{ x: 0, y: 0, theta: 0 }, { x: 0, y: 0, theta: (179 * Math.PI) / 180 }];
    const est = [{ x: 0, y: 0, theta: 0 }, { x: 0, y: 0, theta: (-179 * Math.PI) / 180 }];
    expect(relativeError(est, truth, [[0, 1]]).rot.mean).toBeCloseTo(2, 10);
  });

  it('revisit pairs: ≥ 100 scans apart with true poses within 2 m', () => {
    // Out along x for 150 scans at 0.1 m, then straight back.
    const truth: Pose2[] = [];
    for (let i = 0; i < 150; i++) truth.push({ x: i * 0.1, y: 0, theta: 0 });
    for (let i = 149; i >= 0; i--) truth.push({ x: i * 0.1, y: 0.5, theta: Math.PI });
    const pairs = [...revisitPairs(truth)];
    expect(pairs.length).toBeGreaterThan(0);
    for (const [i, j] of pairs) {
      expect(j - i).toBeGreaterThanOrEqual(100);
      expect(Math.hypot(truth[i]!.x - truth[j]!.x, truth[i]!.y - truth[j]!.y)).toBeLessThanOrEqual(2);
    }
    // Scan 0 (x = 0) meets the way back only within 2 m: x ≤ 1.94 → 19 scans of the return leg.
    expect(pairs.filter(([i]) => i === 0).length).toBe(Math.floor(Math.sqrt(4 - 0.25) / 0.1) + 1);
    // A drift on the way back shows in revisit, hardly in local.
    const est = truth.map((p, i) => (i >= 150 ? { ...p, x: p.x + 0.5 } : p));
    expect(revisitError(est, truth).trans.mean).toBeCloseTo(0.5, 9);
    expect(localError(est, truth).trans.mean).toBeLessThan(0.01);
    expect(revisitError(est, truth, { maxDistanceM: 0.1 }).count).toBe(0);
  });
});

describe('ATE after rigid alignment', () => {
  it('is zero for a rotated and shifted copy and recovers the transform', () => {
    const truth = line(20, 0.3).map((p, i) => ({ ...p, y: Math.sin(i / 3) }));
    const T = { x: 2, y: -1, theta: 0.7 };
    const est = truth.map((p) => compose(T, p));
    const a = alignRigid2D(est, truth);
    expect(a.theta).toBeCloseTo(-0.7, 9);
    expect(absoluteTrajectoryError(est, truth).rmse).toBeCloseTo(0, 9);
  });

  it('equals the residual of a known non-rigid error', () => {
    // Truth on a line; the estimate 0.1 m off it, left at the ends and right in the middle,
    // symmetric so that no rotation or shift helps.
    const truth = [-2, -1, 1, 2].map((x) => ({ x, y: 0, theta: 0 }));
    const est = truth.map((p, i) => ({ ...p, y: i === 0 || i === 3 ? 0.1 : -0.1 }));
    expect(absoluteTrajectoryError(est, truth).rmse).toBeCloseTo(0.1, 6);
    expect(absoluteTrajectoryError(est, truth).max).toBeCloseTo(0.1, 6);
  });

  it('scoreTrajectory bundles local, revisit and ATE and checks lengths', () => {
    const t = line(5);
    const s = scoreTrajectory(t, t);
    expect(s.poses).toBe(5);
    expect(s.revisit.count).toBe(0);
    expect(Number.isNaN(s.revisit.trans.mean)).toBe(true);
    expect(() => scoreTrajectory(t.slice(1), t)).toThrow(/4 poses, truth has 5/);
  });
});

describe('poses TSV', () => {
  it('round-trips and names bad fields by line', () => {
    const poses = [{ index: 0, stamp: 1.5, pose: { x: 1, y: 2, theta: 0.5 } }];
    expect(parsePosesTsv(formatPosesTsv(poses))).toEqual(poses);
    expect(() => parsePosesTsv('# h\n0 1 2 3\n')).toThrow(/^line 2: expected 5 fields/);
    expect(() => parsePosesTsv('0 1 2 y 4\n')).toThrow(/^line 1: field 'y': expected a number, got 'y'/);
  });
});
