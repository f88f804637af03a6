import { beforeAll, describe, expect, it } from 'vitest';
import { gridSlamOnCorrupted, type EvalScore } from './rumbo-cli.js';

/**
 * A carry whose time is no gap (`rumbo log corrupt --faults kidnap --seed 3` on Intel): at scan
 * 813 the robot was carried 1.9 m and turned 47° in 9.0 s, on a log whose scans come every 3.1 s
 * or so (a gap is three periods, 9.4 s there), and the odometry froze, then reported ordinary
 * steps. The stall smoother held scan 813 and found no catch-up; the engine matched it from
 * constant velocity at 0.51 near the pick-up place, and the next scans followed it there
 * (revisits 0.389 m, 3.0°). Now the smoother says the motion to that scan went unmeasured, and a
 * fit short of clear competes with the verified wide search: 0.96, where the robot was put
 * down, and the next scan confirms it.
 */
let score: EvalScore;
let odometry: EvalScore;

beforeAll(async () => {
  ({ score, odometry } = await gridSlamOnCorrupted('intel', 'kidnap', 3));
}, 180_000);

describe('rumbo slam --engine grid on Intel with carries (kidnap seed 3)', () => {
  it('finds the robot where a carry with no stamp gap put it: revisits within 0.1 m and 1°', () => {
    expect(score.revisit.count).toBeGreaterThan(500);
    expect(odometry.revisit.trans.mean).toBeGreaterThan(10);
    expect(score.revisit.trans.mean).toBeLessThan(0.1);
    expect(score.revisit.rot.mean).toBeLessThan(1);
    expect(score.local.rot.mean).toBeLessThan(0.5);
  });
});
