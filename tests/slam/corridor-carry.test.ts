/**
 * A robot carried along a corridor with its wheels off the ground (issue 10, `kidnap`): one scan
 * is lost, the odometry reports no motion across the carry, and the robot is put down where it
 * would have driven to. The scan comes two periods after the last: "the robot kept doing what it
 * did" may mean the same step (1 m) or the same speed over that time (2 m, the truth). Offered
 * only the first, the corridor matched it 1 m short and every scan after stayed 1 m behind.
 */
import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../src/core/pose.js';
import { Rng } from '../../src/core/rng.js';
import { createSlam } from '../../src/slam/index.js';
import { castScan, corridorWithDoors, type Wall } from './grid/synthetic.js';

/** A 40 m corridor 2.4 m wide with door recesses at irregular places on both sides. */
const corridor = (): Wall[] => corridorWithDoors(40, [3.1, 7.4, 12.9, 16.2, 22.8, 27.5, 33.3], [5.2, 9.8, 14.1, 19.6, 25.0, 30.7, 36.2]);

describe('carried along a corridor, odometry blind to the carry', () => {
  it.each([1, 2, 3])('the put-down scan is placed where the robot was put down, not where it was picked up (seed %i)', (seed) => {
    const walls = corridor();
    const rng = new Rng(seed);
    const period = 2.6;
    const slam = createSlam('grid', {});
    // 1 m per scan along the corridor (a sparse log, like ACES's); scan 12 is lost while carried.
    const truth: Pose2[] = [];
    for (let k = 0; k < 26; k++) truth.push({ x: 2 + k + rng.gaussian(0, 0.02), y: rng.gaussian(0, 0.05), theta: rng.gaussian(0, 0.02) });
    let odom: Pose2 = { x: 0, y: 0, theta: 0 };
    const est: Pose2[] = [];
    const seen: Pose2[] = [];
    for (let k = 0; k < truth.length; k++) {
      if (k > 0 && k !== 12 && k !== 13) {
        const s = between(truth[k - 1]!, truth[k]!);
        // Wheel odometry: 3 % of the distance, 0.01 rad of turn, and the travel half that turn
        // error aside (it turned while it drove), as `rumbo log corrupt` and the simulator do.
        const d = 1 + rng.gaussian(0, 0.03);
        const e = rng.gaussian(0, 0.01);
        const c = Math.cos(e / 2);
        const sn = Math.sin(e / 2);
        odom = compose(odom, { x: (c * s.x - sn * s.y) * d, y: (sn * s.x + c * s.y) * d, theta: s.theta + e });
      }
      if (k === 12) continue;
      const scan = castScan(walls, truth[k]!, { beams: 181, fov: Math.PI, rangeMax: 8, sigma: 0.01, rng, stamp: k * period });
      slam.update(scan, { stamp: k * period, pose: odom });
      seen.push(truth[k]!);
    }
    for (const p of slam.trajectory()) est.push(p);
    // Scans 11 and 13 (indices 11, 12 of those delivered): 2 m apart.
    const dEst = between(est[11]!, est[12]!);
    const dTrue = between(seen[11]!, seen[12]!);
    expect(Math.hypot(dEst.x - dTrue.x, dEst.y - dTrue.y)).toBeLessThan(0.15);
    // …and the scans after it stay where they were taken, relative to the first.
    const last = between(est[0]!, est[est.length - 1]!);
    const lastTrue = between(seen[0]!, seen[seen.length - 1]!);
    expect(Math.hypot(last.x - lastTrue.x, last.y - lastTrue.y)).toBeLessThan(0.3);
  });
});
