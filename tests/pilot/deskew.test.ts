import { describe, expect, it } from 'vitest';
import type { Planner, PlannerInput, PlannerOutput } from '../../src/core/contracts.js';
import { compose, transformPointsInPlace } from '../../src/core/pose.js';
import { pointSegmentDistance, segment } from '../../src/core/segment.js';
import { scanToPoints, type Scan } from '../../src/core/types.js';
import { runMission } from '../../src/pilot/mission.js';
import type { PilotFrame } from '../../src/pilot/frame.js';
import { makeScene } from '../../src/scene/defaults.js';
import { box } from '../../src/scene/walls.js';

/** Turns on the spot at 1.5 rad/s whatever it sees, and keeps what it was given. */
class Spinner implements Planner {
  readonly name = 'spinner';
  readonly seen: Scan[] = [];
  step(input: PlannerInput): PlannerOutput {
    this.seen.push({ ...input.scan, ranges: input.scan.ranges.slice() });
    return { kind: 'drive', cmd: { left: -0.15, right: 0.15 } };
  }
  reset(): void {}
}

describe('the Pilot deskews what the planner and the safety layer read', () => {
  it('a robot turning at 1.5 rad/s: the planner\'s scan lies on the walls, the raw one does not', async () => {
    const scene = makeScene({
      name: 'room',
      walls: box(-2, -1.5, 2.5, 2),
      start: { x: 0, y: 0, theta: 0 },
      goal: { x: 2, y: 1.5 },
      noise: { lidar: { model: 'none' }, odometry: { model: 'none' } },
    });
    const walls = scene.walls.map((w) => segment(...w));
    const spinner = new Spinner();
    const frames: PilotFrame[] = [];
    await runMission(scene, { planner: spinner, slam: 'oracle', motionDistortion: true, maxSeconds: 6, skipShortest: true, onStep: (f) => frames.push(f) });
    /** 90th percentile distance of a scan's points from the walls, placed by the frame's true pose [m]. */
    const p90 = (scan: Scan, f: PilotFrame): number => {
      const pts = transformPointsInPlace(compose(f.worldFromMap!, f.truth!), scanToPoints(scan));
      const d: number[] = [];
      for (let k = 0; k < pts.length; k += 2) d.push(Math.min(...walls.map((w) => pointSegmentDistance(w, { x: pts[k]!, y: pts[k + 1]! }))));
      d.sort((a, b) => a - b);
      return d[Math.floor(0.9 * d.length)]!;
    };
    // Once turning steadily (the wheels ramp up in 0.3 s).
    const steady = frames.slice(5, spinner.seen.length);
    expect(steady.length).toBeGreaterThan(20);
    for (const f of steady) {
      const planned = spinner.seen[f.step - 1]!;
      expect(planned.timeIncrement).toBe(0);
      expect(f.scan.timeIncrement).toBeCloseTo(0.2 / 360, 12);
      expect(f.deskew?.twist.w).toBeCloseTo(1.5, 2);
      // Half a beam of direction (0.5°) at ≤ 3 m is the deskewed scan's resolution; the raw one is off by the 17° turn.
      expect(p90(planned, f)).toBeLessThan(0.02);
      expect(p90(f.scan, f)).toBeGreaterThan(0.2);
    }
  });
});
