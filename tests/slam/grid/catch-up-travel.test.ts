import { beforeAll, describe, expect, it } from 'vitest';
import { gridSlamOnCorrupted, type EvalScore } from './rumbo-cli.js';

/**
 * A stall over a turn on a key-framed log, with a base that turns badly (`rumbo log corrupt
 * --faults real --seed 1` on ACES): at scans 230–233 the odometry froze through a turn on the
 * spot and a drive on, and scan 234 brought it back. With the odometry prior's travel held where
 * the misjudged turns sent it, the run ended with a part of the map 85–90° turned at a corridor
 * crossing: 38.5 m of revisit error. Turned about the anchor with the heading the scan finds
 * (within 3σ of that motion's rotation error), the catch-up matches the odometry's motion since
 * the anchor at 0.80, where the robot is.
 */
let score: EvalScore;
let odometry: EvalScore;

beforeAll(async () => {
  ({ score, odometry } = await gridSlamOnCorrupted('aces', 'real', 1));
}, 180_000);

describe('rumbo slam --engine grid on ACES with the real fault mix (seed 1)', () => {
  it('comes out of a stall over a turn where the robot is: revisits within 0.1 m and 1°, where the odometry is off by tens of metres', () => {
    expect(score.revisit.count).toBeGreaterThan(500);
    expect(odometry.revisit.trans.mean).toBeGreaterThan(10);
    expect(score.revisit.trans.mean).toBeLessThan(0.1);
    expect(score.revisit.rot.mean).toBeLessThan(1);
    expect(score.ate.rmse).toBeLessThan(0.4);
  });
});
