import { describe, expect, it } from 'vitest';
import { Simulator } from '../../src/sim/simulator.js';
import { SimRobot } from '../../src/sim/sim-robot.js';
import { World } from '../../src/sim/world.js';
import { between } from '../../src/core/pose.js';
import { getPreset } from '../../src/scene/presets.js';
import type { RobotSample } from '../../src/core/contracts.js';
import { squareRoom, testScene } from './helpers.js';

/** A wall across the corridor at x = 1, the robot at the origin facing it. */
const wallAhead = (extra: Record<string, unknown> = {}) =>
  testScene([[1, -2, 1, 2], ...squareRoom(3)], extra);

describe('Simulator motion', () => {
  it('drives straight, counts wheel microsteps like the firmware and keeps time', () => {
    const sim = new Simulator(testScene(squareRoom(5)));
    sim.setWheels({ left: 0.2, right: 0.2 });
    sim.advanceTo(10);
    expect(sim.time).toBeCloseTo(10, 9);
    expect(sim.tickCount).toBe(1000);
    const p = sim.truePose;
    // 0.4 s ramp at 0.5 m/s² covers 0.04 m, then 9.6 s at 0.2 m/s.
    expect(p.x).toBeCloseTo(0.04 + 9.6 * 0.2, 6);
    expect(p.y).toBeCloseTo(0, 12);
    expect(sim.pathLength).toBeCloseTo(p.x, 9);
    const stepsPerMetre = (200 * 16) / (2 * Math.PI * 0.035);
    expect(sim.wheelSteps.left).toBe(Math.round(p.x * stepsPerMetre));
    expect(sim.wheelSteps.right).toBe(sim.wheelSteps.left);
  });

  it('clamps commands to the top wheel speed and ramps at the acceleration limit', () => {
    const sim = new Simulator(testScene(squareRoom(5)));
    sim.setWheels({ left: 5, right: -5 });
    expect(sim.command).toEqual({ left: 0.3, right: -0.3 });
    sim.step();
    expect(sim.wheelSpeeds.left).toBeCloseTo(0.005, 12);
    sim.advanceTo(2);
    expect(sim.wheelSpeeds).toEqual({ left: 0.3, right: -0.3 });
    sim.setWheels({ left: NaN, right: 0 });
    expect(sim.command.left).toBe(0); // garbage stops the wheel
  });

  it('odometry lives in the start frame and, without noise, equals the truth there', () => {
    const scene = testScene(squareRoom(5), { start: { x: 1, y: -1, theta: 2 } });
    const sim = new Simulator(scene);
    expect(sim.odometryPose).toEqual({ x: 0, y: 0, theta: 0 });
    sim.setWheels({ left: 0.1, right: 0.25 });
    sim.advanceTo(4);
    const rel = between(scene.start, sim.truePose);
    const odo = sim.odometryPose;
    expect(odo.x).toBeCloseTo(rel.x, 9);
    expect(odo.y).toBeCloseTo(rel.y, 9);
    expect(odo.theta).toBeCloseTo(rel.theta, 9);
  });

  it('motion noise makes odometry drift from the truth', () => {
    const sim = new Simulator(testScene(squareRoom(5), { noise: { odometry: { model: 'motion' }, lidar: { model: 'none' } } }));
    sim.setWheels({ left: 0.2, right: 0.25 });
    sim.advanceTo(10);
    const rel = between(sim.scene.start, sim.truePose);
    const odo = sim.odometryPose;
    expect(Math.hypot(odo.x - rel.x, odo.y - rel.y)).toBeGreaterThan(1e-3);
  });
});

describe('Simulator collisions', () => {
  it('stops the robot at the wall, counts one contact and never overlaps it', () => {
    const sim = new Simulator(wallAhead());
    sim.setWheels({ left: 0.3, right: 0.3 });
    for (let i = 0; i < 1000; i++) {
      sim.step();
      expect(sim.world.nearestWallDistance(sim.truePose.x, sim.truePose.y)).toBeGreaterThanOrEqual(0.15 - 1e-9);
    }
    expect(sim.truePose.x).toBeCloseTo(1 - 0.15, 5);
    expect(sim.collisions).toBe(1);
    expect(sim.inContact).toBe(true);
    expect(sim.pathLength).toBeCloseTo(0.85, 5);
    // The steppers kept turning: the wheel odometry went on past the wall.
    expect(sim.odometryPose.x).toBeGreaterThan(2);
  });

  it('does not tunnel through a thin wall at top speed, even with huge physics steps', () => {
    // 10 m/s wheels at a 5 Hz physics rate: 2 m per tick, far more than the 0.3 m body.
    const scene = wallAhead({ robot: { maxWheelSpeed: 10, maxWheelAccel: 1000 } });
    for (const physicsHz of [5, 20, 100, 1000]) {
      const sim = new Simulator(scene, { physicsHz });
      sim.setWheels({ left: 10, right: 10 });
      sim.advanceTo(3);
      expect(sim.truePose.x).toBeLessThan(1 - 0.15 + 1e-9);
      expect(sim.truePose.x).toBeGreaterThan(0.8);
      expect(sim.collisions).toBe(1);
    }
  });

  it('counts contact events, not blocked ticks, and lets the robot back off', () => {
    const sim = new Simulator(wallAhead());
    const bump = (): void => {
      sim.setWheels({ left: 0.3, right: 0.3 });
      sim.advanceTo(sim.time + 5);
      sim.setWheels({ left: -0.3, right: -0.3 });
      sim.advanceTo(sim.time + 2);
    };
    bump();
    expect(sim.collisions).toBe(1);
    expect(sim.inContact).toBe(false);
    expect(sim.truePose.x).toBeLessThan(0.6); // backed off
    expect(sim.blockedTickCount).toBeGreaterThan(100);
    bump();
    expect(sim.collisions).toBe(2);
  });

  it('a robot touching a wall can still turn in place and drive away along it', () => {
    const sim = new Simulator(wallAhead());
    sim.setWheels({ left: 0.3, right: 0.3 });
    sim.advanceTo(5);
    sim.setWheels({ left: 0, right: 0 });
    sim.advanceTo(6);
    sim.setWheels({ left: -0.1, right: 0.1 });
    while (sim.truePose.theta < Math.PI / 2) sim.step(); // turn left until parallel to the wall
    expect(sim.truePose.x).toBeCloseTo(0.85, 5); // turning did not move it
    sim.setWheels({ left: 0.2, right: 0.2 });
    const y0 = sim.truePose.y;
    sim.advanceTo(sim.time + 4);
    expect(sim.truePose.y - y0).toBeGreaterThan(0.5);
    expect(sim.inContact).toBe(false);
    expect(sim.collisions).toBe(1);
  });
});

describe('determinism', () => {
  const drive = (sim: Simulator): { scans: Float32Array[]; poses: string } => {
    const scans: Float32Array[] = [];
    const cmds = [
      { left: 0.2, right: 0.25 },
      { left: 0.3, right: -0.1 },
      { left: 0.3, right: 0.3 },
    ];
    for (let k = 0; k < 30; k++) {
      sim.setWheels(cmds[k % 3]!);
      sim.advanceTo((k + 1) * 0.2);
      scans.push(sim.scan().ranges);
    }
    return { scans, poses: JSON.stringify([sim.truePose, sim.odometryPose, sim.collisions, sim.wheelSteps]) };
  };

  it('the same scene and seed replay bit for bit; another seed differs', () => {
    const scene = getPreset('seed-floor')!;
    const a = drive(new Simulator(scene, { seed: 42 }));
    const b = drive(new Simulator(scene, { seed: 42 }));
    const c = drive(new Simulator(scene, { seed: 43 }));
    expect(b.poses).toBe(a.poses);
    for (let i = 0; i < a.scans.length; i++) expect(Buffer.from(b.scans[i]!.buffer)).toEqual(Buffer.from(a.scans[i]!.buffer));
    expect(c.poses).not.toBe(a.poses);
    expect(Buffer.from(c.scans[5]!.buffer)).not.toEqual(Buffer.from(a.scans[5]!.buffer));
  });

  it('the scene seed is the default seed', () => {
    const scene = { ...getPreset('office')!, seed: 9 };
    expect(drive(new Simulator(scene)).poses).toBe(drive(new Simulator(scene, { seed: 9 })).poses);
  });

  it('shares a prebuilt world without changing results', () => {
    const scene = getPreset('maze')!;
    const world = new World(scene.walls);
    expect(drive(new Simulator(scene, { world })).poses).toBe(drive(new Simulator(scene)).poses);
  });
});

describe('SimRobot', () => {
  it('delivers one scan per LDS revolution with odometry and world-frame truth', async () => {
    const scene = testScene(squareRoom(4), { start: { x: 1, y: 1, theta: Math.PI / 2 } });
    const robot = new SimRobot(scene);
    expect(robot.params.wheelBase).toBe(0.2);
    robot.drive({ left: 0.2, right: 0.2 });
    const samples: RobotSample[] = [];
    for (let i = 0; i < 10; i++) {
      const s = await robot.next();
      if (s.kind !== 'scan') throw new Error('gone');
      samples.push(s);
    }
    expect(samples.map((s) => s.scan.stamp)).toEqual(samples.map((_, i) => expect.closeTo(0.2 * (i + 1), 9)));
    const last = samples[9]!;
    expect(last.odometry.stamp).toBe(last.scan.stamp);
    expect(last.truth!.pose.x).toBeCloseTo(1, 9); // world frame: driving along +y from (1, 1)
    expect(last.truth!.pose.y).toBeGreaterThan(1.3);
    expect(last.odometry.pose.x).toBeCloseTo(last.truth!.pose.y - 1, 9); // odom: forward is +x
    expect(last.scan.ranges[0]).toBeCloseTo(4 - last.truth!.pose.y, 5);
  });

  it('stops on stop(), reports gone after close() and after maxSeconds', async () => {
    const robot = new SimRobot(testScene(squareRoom(4)), { maxSeconds: 1 });
    robot.drive({ left: 0.2, right: 0.2 });
    await robot.next();
    robot.stop();
    expect(robot.sim.command).toEqual({ left: 0, right: 0 });
    let s;
    let n = 1;
    while ((s = await robot.next()).kind === 'scan') n++;
    expect(n).toBe(5);
    expect(s.kind === 'disconnected' && s.reason).toMatch(/time limit/);
    await robot.close();
    const after = await robot.next();
    expect(after.kind).toBe('disconnected');
  });
});

describe('thesis 5.1 pose noise (odometry model seed)', () => {
  it('odometry is the ideal wheel pose; the truth is it scaled by 1 + u·f per component, redrawn per scan', () => {
    const scene = testScene(squareRoom(5), { noise: { lidar: { model: 'none' }, odometry: { model: 'seed', f: 0.05 } } });
    const sim = new Simulator(scene);
    sim.setWheels({ left: 0.2, right: 0.25 });
    const truths = new Set<string>();
    for (let k = 1; k <= 20; k++) {
      sim.advanceTo(k * 0.2);
      sim.scan();
      const ideal = between(scene.start, sim.bodyPose);
      const odo = sim.odometryPose;
      expect(odo.x).toBeCloseTo(ideal.x, 12);
      expect(odo.theta).toBeCloseTo(ideal.theta, 12);
      const t = sim.truePose; // start is the origin here, so world = thesis global frame
      for (const [a, b] of [
        [t.x, ideal.x],
        [t.y, ideal.y],
      ] as const) {
        expect(Math.abs(a - b)).toBeLessThanOrEqual(0.05 * Math.abs(b) + 1e-12);
      }
      truths.add(`${t.x}`);
    }
    expect(truths.size).toBe(20);
  });
});
