import { describe, expect, it } from 'vitest';
import type { Planner, PlannerInput, PlannerOutput } from '../../src/core/contracts.js';
import { BugPlanner, DEFAULT_BUG } from '../../src/planner/bug.js';
import { GridPlanner } from '../../src/planner/grid.js';
import { DEFAULT_EVIDENCE } from '../../src/planner/evidence.js';
import { Pilot } from '../../src/pilot/pilot.js';
import type { SlamEngine, SlamMap } from '../../src/core/contracts.js';
import type { Odometry, Scan } from '../../src/core/types.js';
import { FakeRobot, OdometryMapper, rect, type Wall } from './doubles.js';

/** A SLAM whose map never shows anything (all free): the wall exists only in the scans. */
class BlindSlam implements SlamEngine {
  readonly name = 'blind';
  private p = { x: 0, y: 0, theta: 0 };
  readonly map: SlamMap = {
    lines: () => [],
    grid: () => ({ resolution: 0.05, originX: -10, originY: -10, width: 400, height: 400, data: new Int8Array(400 * 400) }),
    version: 1,
  };
  update(_scan: Scan, odometry: Odometry) {
    this.p = { ...odometry.pose };
    return { pose: { ...this.p }, map: this.map, info: { corrected: false, elapsedMs: 0 } };
  }
  pose() {
    return { ...this.p };
  }
  trajectory() {
    return [];
  }
}

/** Drives straight ahead at top speed whatever it sees. */
class Reckless implements Planner {
  readonly name = 'reckless';
  step(_i: PlannerInput): PlannerOutput {
    return { kind: 'drive', cmd: { left: 0.3, right: 0.3 } };
  }
  reset(): void {}
}

describe('Pilot closed loop (ground-truth-map SLAM double)', () => {
  it('GridPlanner finds the door between two rooms and reaches the goal without touching a wall', async () => {
    // Room A [0,4]×[0,3], room B [4,8]×[0,3], wall at x = 4 with a door y ∈ [2.1, 2.9].
    const walls: Wall[] = [...rect(0, 0, 8, 3), [4, 0, 4, 2.1], [4, 2.9, 4, 3]];
    const robot = new FakeRobot(walls, { x: 1, y: 0.8, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new GridPlanner(), goal: { x: 6, y: 0 } });
    const f = await pilot.run(undefined, { maxSeconds: 120 });
    expect(f.outcome?.kind).toBe('reached');
    expect(f.metrics.collisions).toBe(0);
    expect(f.metrics.goalDistanceM).toBeLessThan(0.15);
    // It went through the door: somewhere its true y was above 2 while x ≈ 4.
    expect(pilot.truths.some((p) => Math.abs(p.x + 1 - 4) < 0.1 && p.y + 0.8 > 2.1 && p.y + 0.8 < 2.9)).toBe(true);
    // The frame is plain data that survives structured cloning (worker boundary).
    const c = structuredClone(f);
    expect(c.scan.ranges).toBeInstanceOf(Float32Array);
    expect(c.metrics.steps).toBe(f.metrics.steps);
  });

  it('the safety layer stops before a wall the map does not have, whatever the planner says', async () => {
    const walls: Wall[] = [...rect(-1, -2, 4, 2)];
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new Reckless(), goal: { x: 10, y: 0 }, stuck: false });
    const f = await pilot.run(undefined, { maxSeconds: 30 });
    expect(f.outcome?.kind).toBe('timeout');
    expect(robot.collisions).toBe(0);
    expect(f.metrics.safetyInterventions).toBeGreaterThan(0);
    // It got close to the wall at x = 4 (the corridor is clear before it) but not into it.
    const maxX = Math.max(...pilot.truths.map((p) => p.x));
    expect(maxX).toBeGreaterThan(3.3);
    expect(maxX).toBeLessThan(4 - 0.15);
  });

  it('the safety layer stops GridPlanner before a wall its map does not have', async () => {
    const walls: Wall[] = [...rect(-1, -2, 6, 2), [3, -2, 3, 2]];
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    // The planner's own use of the scan is switched off: only the safety layer sees the wall.
    const pilot = new Pilot({ robot, slam: new BlindSlam(), planner: new GridPlanner({ evidence: { ...DEFAULT_EVIDENCE, scans: 0 } }), goal: { x: 5, y: 0 } });
    const f = await pilot.run(undefined, { maxSeconds: 60 });
    expect(robot.collisions).toBe(0);
    expect(f.metrics.safetyInterventions).toBeGreaterThan(0);
    expect(Math.max(...pilot.truths.map((p) => p.x))).toBeGreaterThan(2.5);
    expect(Math.max(...pilot.truths.map((p) => p.x))).toBeLessThan(3 - 0.15);
    // The planner never learns (its map stays empty): stuck detection ends it with a reason.
    expect(f.outcome?.kind).toBe('unreachable');
    expect(f.outcome?.reason).toMatch(/stuck/);
  });

  it("GridPlanner plans round what the scan shows even when the map misses it (obstacle layer)", async () => {
    // A wall across the room with a 0.8 m gap at the top: the map never shows it.
    const walls: Wall[] = [...rect(-1, -2, 6, 2), [3, -2, 3, 1.1], [3, 1.9, 3, 2]];
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new BlindSlam(), planner: new GridPlanner(), goal: { x: 5, y: 0 } });
    const f = await pilot.run(undefined, { maxSeconds: 90 });
    expect(f.outcome?.kind).toBe('reached');
    expect(robot.collisions).toBe(0);
    expect(pilot.truths.some((p) => Math.abs(p.x - 3) < 0.1 && p.y > 1.1 && p.y < 1.9)).toBe(true);
  });

  it('without the safety layer the same reckless planner hits the wall (the test can fail)', async () => {
    const walls: Wall[] = [...rect(-1, -2, 4, 2)];
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new Reckless(), goal: { x: 10, y: 0 }, safety: false });
    const f = await pilot.run(undefined, { maxSeconds: 30 });
    expect(f.outcome?.kind).toBe('collision');
  });

  it('reports an enclosed goal unreachable, with a reason, well within 10 simulated minutes', async () => {
    const walls: Wall[] = [...rect(0, 0, 6, 4), ...rect(3.5, 1.5, 4.5, 2.5)];
    const robot = new FakeRobot(walls, { x: 1, y: 2, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new GridPlanner(), goal: { x: 3, y: 0 } });
    const f = await pilot.run(undefined, { maxSeconds: 600 });
    expect(f.outcome?.kind).toBe('unreachable');
    expect(f.outcome?.reason).toMatch(/no path/);
    expect(f.time).toBeLessThan(600);
    expect(f.metrics.collisions).toBe(0);
  });

  it('teleop drives the robot by the user command, SLAM still running, safety still on', async () => {
    const walls: Wall[] = [...rect(-1, -2, 2, 2)];
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    const slam = new OdometryMapper();
    const pilot = new Pilot({ robot, slam, mode: 'teleop' });
    pilot.teleop({ left: 0.2, right: 0.2 });
    for (let k = 0; k < 60; k++) await pilot.step();
    expect(robot.collisions).toBe(0);
    expect(robot.pose.x).toBeGreaterThan(1.2);
    expect(robot.pose.x).toBeLessThan(2 - 0.15);
    expect(slam.map.version).toBe(60);
    expect(pilot.outcome).toBeNull();
  });
});

describe('Pilot: the wheel acceleration limit, applied once', () => {
  const open: Wall[] = rect(-20, -20, 20, 20);
  const biggestChange = (cmds: { left: number; right: number }[]): number => {
    let m = 0;
    for (let k = 1; k < cmds.length; k++) m = Math.max(m, Math.abs(cmds[k]!.left - cmds[k - 1]!.left), Math.abs(cmds[k]!.right - cmds[k - 1]!.right));
    return m;
  };

  it('ramps a planner that asks for top speed at once: at most maxWheelAccel·dt a scan', async () => {
    const robot = new FakeRobot(open, { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new Reckless(), goal: { x: 15, y: 0 } });
    const frames = [];
    for (let k = 0; k < 8; k++) frames.push(await pilot.step());
    const perScan = robot.params.maxWheelAccel * 0.2; // 0.1 m/s per 0.2 s scan
    expect(robot.commands[0]!.left).toBeCloseTo(perScan, 12); // from standstill
    expect(biggestChange([{ left: 0, right: 0 }, ...robot.commands])).toBeLessThanOrEqual(perScan + 1e-12);
    expect(robot.commands[7]).toEqual({ left: 0.3, right: 0.3 }); // top speed after 0.6 s
    // The frame shows both: what the planner asked for and what was sent.
    expect(frames[0]!.requested).toEqual({ left: 0.3, right: 0.3 });
    expect(frames[0]!.command.left).toBeCloseTo(perScan, 12);
  });

  it('a new goal (planner reset) does not brake: the ramp goes on from the command last sent', async () => {
    const robot = new FakeRobot(open, { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new BugPlanner(), goal: { x: 15, y: 0 } });
    for (let k = 0; k < 8; k++) await pilot.step();
    const cruise = robot.commands[7]!;
    expect(cruise.left).toBeCloseTo(DEFAULT_BUG.speed, 6); // straight at the goal at cruise speed
    pilot.setGoal({ x: 16, y: 0 }); // further along the same line
    await pilot.step();
    expect(robot.commands[8]!.left).toBeCloseTo(cruise.left, 6);
    expect(robot.commands[8]!.right).toBeCloseTo(cruise.right, 6);
  });

  it('ramps teleop too, and the safety layer still sees the command that is sent', async () => {
    const robot = new FakeRobot(open, { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), mode: 'teleop' });
    pilot.teleop({ left: -0.3, right: 0.3 });
    for (let k = 0; k < 5; k++) await pilot.step();
    expect(biggestChange([{ left: 0, right: 0 }, ...robot.commands])).toBeLessThanOrEqual(0.1 + 1e-12);
    expect(robot.commands[4]).toEqual({ left: -0.3, right: 0.3 });
  });
});
