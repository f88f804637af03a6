import { describe, expect, it } from 'vitest';
import { createSlam, type SlamName } from '../../src/slam/index.js';
import { absoluteTrajectoryError } from '../../src/eval/index.js';
import { getPreset } from '../../src/scene/presets.js';
import { SimRobot } from '../../src/sim/sim-robot.js';
import type { Pose2 } from '../../src/core/pose.js';
import type { DriveCommand, Odometry, Scan } from '../../src/core/types.js';

type Run = { scans: Scan[]; odometry: Odometry[]; truth: Pose2[] };

/** `n` scans in the office, the wheels commanded by `drive(k)` before scan k. */
function officeRun(seed: number, distortion: boolean, n: number, drive: (k: number) => DriveCommand): Run {
  const robot = new SimRobot(getPreset('office')!, { seed, motionDistortion: distortion });
  const out: Run = { scans: [], odometry: [], truth: [] };
  for (let k = 0; k < n; k++) {
    robot.drive(drive(k));
    const s = robot.nextSync();
    if (s.kind !== 'scan') throw new Error(s.reason);
    out.scans.push(s.scan);
    out.odometry.push(s.odometry);
    out.truth.push(s.truth!.pose);
  }
  return out;
}

/** Issue 16's drive, shortened: 4 × (2 s at 0.25 m/s, 2.5 s turning in place at 1.5 rad/s) in the office, then a stop. */
function sweptRun(distortion: boolean): Run {
  return officeRun(1, distortion, 4 * 22 + 5, (k) => (k >= 88 ? { left: 0, right: 0 } : k % 22 < 10 ? { left: 0.25, right: 0.25 } : { left: -0.15, right: 0.15 }));
}

function ate(engine: SlamName, run: Run, params: Record<string, unknown> = {}): number {
  const slam = createSlam(engine, params);
  run.scans.forEach((s, i) => slam.update(s, run.odometry[i]!));
  return absoluteTrajectoryError(slam.trajectory(), run.truth).rmse;
}

describe('SLAM on swept scans (a 5 Hz LDS on a robot turning at 1.5 rad/s)', () => {
  const swept = sweptRun(true);
  const instant = sweptRun(false);
  for (const engine of ['seed', 'grid'] as const) {
    it(`${engine}: deskewed, as good as on instantaneous scans; raw, torn`, () => {
      const reference = ate(engine, instant);
      const deskewed = ate(engine, swept);
      const raw = ate(engine, swept, { deskew: false });
      expect(deskewed).toBeLessThan(Math.max(1.5 * reference, reference + 0.005));
      // Four turns are enough to tear the raw map (the full run of `rumbo bench deskew` is 30× worse).
      expect(raw).toBeGreaterThan(2 * deskewed);
    });
  }

  it('a robot that stops right after turning is not taken for a stalled odometry', () => {
    // The last swept scans of the turn differ from the still ones after them; the odometry stops
    // with the robot. The stall smoother must not hold the still scans (holding delays SLAM's
    // pose by up to 8 scans and extrapolates a motion the robot no longer makes). Two stops:
    // braking during the last revolution (the drive above), and early in it (turn, then stop).
    const turnThenStop = (distortion: boolean): Run => officeRun(2, distortion, 30, (k) => (k < 12 ? { left: -0.15, right: 0.15 } : { left: 0, right: 0 }));
    for (const run of [swept, instant, turnThenStop(true), turnThenStop(false)]) {
      const slam = createSlam('grid');
      const held = run.scans.map((s, i) => slam.update(s, run.odometry[i]!).info.held).filter((h) => h !== undefined);
      expect(held).toEqual([]);
    }
  });
});
