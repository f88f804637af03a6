import { describe, expect, it } from 'vitest';
import { between } from '../../src/core/pose.js';
import { runMission } from '../../src/pilot/mission.js';
import { getPreset } from '../../src/scene/presets.js';

const presetScene = (name: string) => getPreset(name)!;
import { FAULT_PROFILES } from '../../src/sim/odometry-faults.js';
import { SimRobot } from '../../src/sim/sim-robot.js';

async function samples(faults: Record<string, number>, seed: number, n: number) {
  const robot = new SimRobot(presetScene('office'), { seed, faults });
  robot.drive({ left: 0.2, right: 0.25 });
  const out = [];
  for (let i = 0; i < n; i++) {
    const s = await robot.next();
    if (s.kind !== 'scan') throw new Error(s.reason);
    out.push(s);
  }
  return { robot, out };
}

describe('simulator odometry faults (closed-loop runs see what real hardware does)', () => {
  it('a stall freezes the reported odometry while the robot moves, then reports the whole motion at once', async () => {
    const { robot, out } = await samples({ stallRate: 0.1 }, 3, 200);
    expect(robot.faultCounts!.stall).toBeGreaterThan(5);
    let frozenWhileMoving = 0;
    for (let i = 1; i < out.length; i++) {
      const odo = between(out[i - 1]!.odometry.pose, out[i]!.odometry.pose);
      const truth = between(out[i - 1]!.truth!.pose, out[i]!.truth!.pose);
      if (odo.x === 0 && odo.y === 0 && odo.theta === 0 && Math.hypot(truth.x, truth.y) > 0.02) frozenWhileMoving++;
    }
    expect(frozenWhileMoving).toBeGreaterThan(5);
    // The odometry ends where the unfaulted odometry is: a stall delays motion, it does not lose it.
    const plain = await samples({}, 3, 200);
    const last = out.at(-1)!.odometry.pose;
    const ref = plain.out.at(-1)!.odometry.pose;
    if (robot.faultCounts!.stall === robot.faultCounts!['catch-up']) expect(Math.hypot(last.x - ref.x, last.y - ref.y)).toBeLessThan(1e-9);
  });

  it('dropped revolutions skip a scan period; the same seed replays exactly', async () => {
    const a = await samples({ dropRate: 0.2, repeatRate: 0.1 }, 5, 60);
    const b = await samples({ dropRate: 0.2, repeatRate: 0.1 }, 5, 60);
    expect(a.robot.faultCounts!.drop).toBeGreaterThan(3);
    expect(a.out.map((s) => s.scan.stamp)).toEqual(b.out.map((s) => s.scan.stamp));
    expect(a.out.map((s) => Array.from(s.scan.ranges.slice(0, 20)))).toEqual(b.out.map((s) => Array.from(s.scan.ranges.slice(0, 20))));
    const gaps = a.out.slice(1).map((s, i) => s.scan.stamp - a.out[i]!.scan.stamp);
    expect(Math.max(...gaps)).toBeGreaterThan(0.35);
  });

  it("a mission on the 'real' fault mix reaches the goal with GridSlam well below the odometry's error", async () => {
    const r = await runMission(presetScene('office'), { planner: 'grid', slam: 'grid', seed: 1, faults: FAULT_PROFILES.real.faults, maxSeconds: 120, skipShortest: true });
    expect(r.outcome).toBe('reached');
    expect(r.collisions).toBe(0);
    const c = r.faultCounts!;
    expect(c.stall + c['slip-spin'] + c['slip-push'] + c.repeat + c.drop).toBeGreaterThan(0);
    expect(r.ateRmseM).toBeLessThan(0.05);
    expect(r.ateRmseM).toBeLessThan(r.odometryAteRmseM / 3);
  }, 120_000);
});
