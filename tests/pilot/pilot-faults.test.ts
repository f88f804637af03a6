// The Pilot when a part of the loop misbehaves: the wheels must stop, and one bad answer must not
// poison the steps after it. (Found by the pilot.ts mutation tests' helper session.)
import { describe, expect, it } from 'vitest';
import type { Planner, PlannerOutput, Robot, RobotGone, RobotSample, SlamEngine } from '../../src/core/contracts.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { DriveCommand, Odometry, Scan } from '../../src/core/types.js';
import { Pilot } from '../../src/pilot/pilot.js';

/** A robot with nothing around it, a scan every 0.2 s, that fails its `failAt`-th read (from 0). */
class FlakyRobot implements Robot {
  readonly params = DEFAULT_ROBOT;
  readonly log: (DriveCommand | 'stop')[] = [];
  private k = 0;
  constructor(private readonly failAt = Infinity) {}
  next(): Promise<RobotSample | RobotGone> {
    const k = this.k++;
    if (k === this.failAt) return Promise.reject(new Error('serial read failed: EIO'));
    const scan: Scan = { stamp: 0.2 * k, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) };
    return Promise.resolve({ kind: 'scan', scan, odometry: { stamp: scan.stamp, pose: { x: 0, y: 0, theta: 0 } } });
  }
  drive(cmd: DriveCommand): void {
    this.log.push({ ...cmd });
  }
  stop(): void {
    this.log.push('stop');
  }
  close(): Promise<void> {
    return Promise.resolve();
  }
  /** The wheel command in force now: the last one driven, or zero after a stop. */
  get wheels(): DriveCommand {
    const last = this.log[this.log.length - 1];
    return !last || last === 'stop' ? { left: 0, right: 0 } : last;
  }
}

/** A SLAM that answers the odometry, and throws at its `failAt`-th update. */
class FlakySlam implements SlamEngine {
  readonly name = 'flaky';
  readonly map = { lines: () => [], grid: () => ({ resolution: 0.05, originX: 0, originY: 0, width: 1, height: 1, data: new Int8Array(1) }), version: 0 };
  private k = 0;
  constructor(private readonly failAt = Infinity) {}
  update(_scan: Scan, odometry: Odometry) {
    if (this.k++ === this.failAt) throw new Error('SLAM ran out of memory');
    return { pose: { ...odometry.pose }, map: this.map, info: { corrected: false, elapsedMs: 0 } };
  }
  pose() {
    return { x: 0, y: 0, theta: 0 };
  }
  trajectory() {
    return [];
  }
}

/** A planner that answers `out(k)` at its k-th step. */
const scripted = (out: (k: number) => PlannerOutput): Planner => {
  let k = 0;
  return { name: 'scripted', step: () => out(k++), reset: () => {} };
};
const drive = (left: number, right = left): PlannerOutput => ({ kind: 'drive', cmd: { left, right } });

async function steps(pilot: Pilot, n: number) {
  const out = [];
  for (let k = 0; k < n; k++) out.push(await pilot.step());
  return out;
}

describe('Pilot: a part of the loop that fails', () => {
  it('a robot read that fails mid-run: the wheels are stopped before the error reaches the caller', async () => {
    const robot = new FlakyRobot(4);
    const pilot = new Pilot({ robot, slam: new FlakySlam(), planner: scripted(() => drive(0.3)), goal: { x: 5, y: 0 }, stuck: false });
    await steps(pilot, 4);
    expect(robot.wheels.left).toBeGreaterThan(0.2); // driving
    await expect(pilot.step()).rejects.toThrow(/serial read failed/);
    expect(robot.wheels).toEqual({ left: 0, right: 0 });
  });

  it('a SLAM or a planner that throws: the wheels stop too', async () => {
    const robot = new FlakyRobot();
    const pilot = new Pilot({ robot, slam: new FlakySlam(3), planner: scripted(() => drive(0.3)), goal: { x: 5, y: 0 }, stuck: false });
    await steps(pilot, 3);
    await expect(pilot.step()).rejects.toThrow(/out of memory/);
    expect(robot.wheels).toEqual({ left: 0, right: 0 });
    const robot2 = new FlakyRobot();
    const failing = scripted((k) => {
      if (k === 3) throw new Error('planner bug');
      return drive(0.3);
    });
    const pilot2 = new Pilot({ robot: robot2, slam: new FlakySlam(), planner: failing, goal: { x: 5, y: 0 }, stuck: false });
    await steps(pilot2, 3);
    await expect(pilot2.step()).rejects.toThrow(/planner bug/);
    expect(robot2.wheels).toEqual({ left: 0, right: 0 });
  });

  it('a planner that asks once for NaN: that step brakes with a note, and the next ones follow the planner again', async () => {
    const robot = new FlakyRobot();
    const pilot = new Pilot({ robot, slam: new FlakySlam(), planner: scripted((k) => (k === 2 ? drive(NaN, 0.2) : drive(0.3))), goal: { x: 5, y: 0 }, stuck: false });
    const f = await steps(pilot, 8);
    for (const fr of f) {
      expect(Number.isFinite(fr.command.left) && Number.isFinite(fr.command.right)).toBe(true);
    }
    expect(f[2]!.note).toMatch(/NaN.*stopped instead/);
    expect(f[2]!.command.left).toBeLessThan(f[1]!.command.left); // braking, by the ramp
    expect(f[7]!.command.left).toBeCloseTo(0.3, 9); // back at the planner's speed
    expect(robot.log.every((c) => c === 'stop' || (Number.isFinite(c.left) && Number.isFinite(c.right)))).toBe(true);
  });

  it('teleop with a non-finite command holds the wheels still', async () => {
    const robot = new FlakyRobot();
    const pilot = new Pilot({ robot, slam: new FlakySlam(), mode: 'teleop', stuck: false });
    pilot.teleop({ left: 0.2, right: 0.2 });
    await steps(pilot, 3);
    pilot.teleop({ left: Infinity, right: 0.2 });
    const f = await steps(pilot, 10);
    expect(f[9]!.command).toEqual({ left: 0, right: 0 });
    expect(f.every((fr) => Number.isFinite(fr.command.left))).toBe(true);
  });

  it('a run capped by steps says so in its reason', async () => {
    const pilot = new Pilot({ robot: new FlakyRobot(), slam: new FlakySlam(), planner: scripted(() => drive(0.1)), goal: { x: 5, y: 0 }, stuck: false });
    const last = await pilot.run(undefined, { maxSteps: 3 });
    expect(last.outcome).toEqual({ kind: 'timeout', reason: 'no outcome within 3 steps' });
    expect(last.command).toEqual({ left: 0, right: 0 });
  });
});
