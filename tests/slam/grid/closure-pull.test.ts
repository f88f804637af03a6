import { beforeAll, describe, expect, it } from 'vitest';
import { gridSlamOnCorrupted, type EvalScore } from './rumbo-cli.js';

/**
 * Loop closures that are right must win over a scan-matching chain that went wrong. On ACES with
 * rotation that lies (`rumbo log corrupt --faults turn --seed 3`) one tracking step into half-seen
 * map (scan 251, 56 % of its points on seen cells) came out 0.47 m off. The closure from the
 * start's submap to scan 251 was within 4 cm of the truth, yet with loop edges yielding beyond
 * 3σ (9 cm) the chain's many small residuals outweighed it: 0.27 m stayed between the start and
 * the return, and the run's revisits were 0.174 m, 1.6°.
 *
 * The same log's steps: ACES's scans come ~1 m apart, and a base whose turns are off by σ ≈ 0.25
 * rad per step sends each step's travel out half that error sideways. With the odometry prior
 * holding the travel where the reported turn sent it, the local error was 0.035 m (0.029 m on the
 * log without faults); turned about the step's start by half the heading the scan found, 0.028 m.
 */
let score: EvalScore;
let odometry: EvalScore;

beforeAll(async () => {
  ({ score, odometry } = await gridSlamOnCorrupted('aces', 'turn', 3));
}, 180_000);

describe('rumbo slam --engine grid on ACES whose base turns 10 % wrong (seed 3)', () => {
  it('closes the loop back to the start: revisits within 0.12 m and 1.2°, where the odometry is off by tens of metres', () => {
    expect(score.revisit.count).toBeGreaterThan(500);
    expect(odometry.revisit.trans.mean).toBeGreaterThan(10);
    expect(score.revisit.trans.mean).toBeLessThan(0.12);
    expect(score.revisit.rot.mean).toBeLessThan(1.2);
    expect(score.ate.rmse).toBeLessThan(0.2);
  });

  it('gets each step right: local errors within 0.03 m and 0.5°, as on the log without faults', () => {
    expect(odometry.local.rot.mean).toBeGreaterThan(5);
    expect(score.local.trans.mean).toBeLessThan(0.03);
    expect(score.local.rot.mean).toBeLessThan(0.5);
  });
});
