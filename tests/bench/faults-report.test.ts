import { describe, expect, it } from 'vitest';
import { misses, seedMean, type Row } from '../../bench/faults.js';
import type { TrajectoryScore } from '../../src/eval/index.js';

const stat = (mean: number) => ({ mean, median: mean, p90: mean, max: mean, rmse: mean, n: Number.isFinite(mean) ? 10 : 0 });
const score = (local: number, revisit: number, ate: number): TrajectoryScore =>
  ({ local: { trans: stat(local), rot: stat(0.3) }, revisit: { trans: stat(revisit), rot: stat(Number.isFinite(revisit) ? 0.5 : NaN) }, ate: { rmse: ate } }) as unknown as TrajectoryScore;
const row = (s: TrajectoryScore): Row => ({ dataset: 'sim-long', profile: 'none', seed: 1, who: 'GridSlam', s, msPerScan: 1, realTime: 60 });

describe('bench faults: the report', () => {
  it('a seed with no revisit pair leaves the mean over the others, and says over how many', () => {
    expect(seedMean([0.1, 0.2, NaN], 4)).toBe('0.1500 (2 of 3 seeds)');
    expect(seedMean([0.1, 0.2, 0.3], 3)).toBe('0.200');
    expect(seedMean([NaN, NaN], 3)).toBe('NaN');
  });

  it('judges revisits where there are some: worse than odometry is a miss, no revisit pair is none', () => {
    expect(misses(row(score(0.01, 0.12, 0.05)), score(0.02, 0.064, 0.8))).toEqual(['revisit 0.1200 m', 'revisit 0.120 m worse than odometry\'s 0.064']);
    expect(misses(row(score(0.01, NaN, 0.05)), score(0.02, NaN, 0.8))).toEqual([]);
    expect(misses(row(score(0.04, NaN, 0.9)), score(0.02, NaN, 0.8))).toEqual(['local 0.0400 m', "ATE 0.900 worse than odometry's 0.800"]);
  });
});
