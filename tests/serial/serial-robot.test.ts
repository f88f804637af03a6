import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import type { Scene } from '../../src/scene/types.js';
import type { RobotGone, RobotSample } from '../../src/core/contracts.js';
import { helloMismatch, SerialRobot, type Scheduler } from '../../src/serial/serial-robot.js';
import { VirtualDue } from '../../src/serial/virtual-due.js';
import { memoryTransportPair } from '../../src/serial/transport.js';
import { encodeFrame, LinkDecoder } from '../../src/serial/link/frame.js';
import { MsgType, ResetCause, Watchdog, type LinkMessage } from '../../src/serial/link/messages.js';
import { encodeRevolution } from '../../src/serial/xv11/encoder.js';
import { beamTime } from '../../src/core/types.js';

/** Timers on a hand-driven clock. */
class ManualScheduler implements Scheduler {
  t = 0;
  private timers: { fn: () => void; ms: number; next: number }[] = [];
  now(): number {
    return this.t;
  }
  setInterval(fn: () => void, ms: number): unknown {
    const h = { fn, ms, next: this.t + ms };
    this.timers.push(h);
    return h;
  }
  clearInterval(h: unknown): void {
    this.timers = this.timers.filter((x) => x !== h);
  }
  advanceTo(t: number): void {
    for (;;) {
      const due = this.timers.filter((x) => x.next <= t).sort((a, b) => a.next - b.next)[0];
      if (!due) break;
      this.t = due.next;
      due.next += due.ms;
      due.fn();
    }
    this.t = t;
  }
}

function quietScene(): Scene {
  const s = getPreset('seed-floor')!;
  return {
    ...s,
    noise: {
      lidar: { ...s.noise.lidar, model: 'none', dropout: 0, maxRangeProb: 0 },
      odometry: { ...s.noise.odometry, model: 'none', radiusBias: 0, baseBias: 0, slipRate: 0 },
    },
  };
}

async function rig(scene = quietScene()) {
  const sch = new ManualScheduler();
  const [host, dev] = memoryTransportPair();
  const hostSent: LinkMessage[] = [];
  const spy = new LinkDecoder(({ msg }) => hostSent.push(msg));
  const due = await VirtualDue.create(scene, (b) => dev.write(b), { seed: 1 });
  dev.onData((b) => {
    spy.push(b);
    due.receive(b);
  });
  const robot = new SerialRobot(host, scene.robot, { scheduler: sch });
  let t = 0;
  const run = (seconds: number): void => {
    const end = t + seconds;
    while (t < end - 1e-9) {
      t += 0.01;
      sch.advanceTo(t * 1000);
      due.advanceTo(t);
    }
  };
  /** Runs like a live Pilot: the same command once per scan (every 0.2 s). */
  const pilot = (cmd: { left: number; right: number }, seconds: number): void => {
    for (let done = 0; done < seconds - 1e-9; done += 0.2) {
      robot.drive(cmd);
      run(Math.min(0.2, seconds - done));
    }
  };
  return { sch, host, dev, due, robot, run, pilot, hostSent };
}

async function nextScan(robot: SerialRobot, run: (s: number) => void): Promise<RobotSample | RobotGone> {
  const p = robot.next();
  let done = false;
  void p.then(() => (done = true));
  for (let i = 0; i < 100 && !done; i++) {
    run(0.01);
    await Promise.resolve();
  }
  return p;
}

describe('SerialRobot over the VirtualDue', () => {
  it('delivers 360-beam scans matching what the device measured, and its HELLO', async () => {
    const { robot, run, due } = await rig();
    run(0.5);
    const s = await nextScan(robot, run);
    expect(s.kind).toBe('scan');
    if (s.kind !== 'scan') return;
    expect(s.scan.ranges.length).toBe(360);
    // The virtual Due measures a turn at one instant and sends it at once: an instantaneous scan.
    expect(s.scan.timeIncrement).toBe(0);
    expect(robot.hello?.wheelRadiusUm).toBe(35000);
    expect(robot.telemetry().paramsMismatch).toBeNull();
    expect(helloMismatch(robot.hello!, { ...robot.params, wheelRadius: 0.04, microsteps: 8 })).toMatch(/wheel radius 35 mm vs 40 mm, 200×16 steps\/rev vs 200×8/);
    // The scan is the device's LDS turn (quantised to 1 mm), beam for beam.
    const truth = due.lastScan!;
    let compared = 0;
    for (let i = 0; i < 360; i++) {
      const want = truth.ranges[(i - Math.round((truth.angleMin - s.scan.angleMin) / s.scan.angleIncrement) + 360) % 360]!;
      const got = s.scan.ranges[i]!;
      if (Number.isFinite(want) && want >= 0.15 && want <= 6) {
        expect(got).toBeCloseTo(want, 2);
        compared++;
      } else expect(got).toBeNaN();
    }
    expect(compared).toBeGreaterThan(200);
  });

  it('turns step counts into odometry that follows the simulated robot', async () => {
    const { robot, run, pilot, due } = await rig();
    run(0.3);
    pilot({ left: 0.2, right: 0.25 }, 3);
    const odo = robot.odometry();
    const truth = due.sim.odometryPose;
    // ODOM comes every 20 ms: at most 20 ms × 0.25 m/s behind.
    expect(Math.hypot(odo.pose.x - truth.x, odo.pose.y - truth.y)).toBeLessThan(0.006);
    expect(Math.abs(odo.pose.theta - truth.theta)).toBeLessThan(0.01);
    expect(odo.pose.x).toBeGreaterThan(0.4);
    expect(odo.pose.theta).toBeGreaterThan(0.3); // right wheel faster: turning left (CCW)
    expect(odo.stamp).toBeCloseTo(3.3, 1);
    const s = await nextScan(robot, run);
    expect(s.kind).toBe('scan');
    if (s.kind !== 'scan') return;
    // A sample's odometry is no older than its scan's last frame by more than an ODOM period.
    expect(Math.abs(s.odometry.stamp - s.scan.stamp)).toBeLessThan(0.021);
  });

  it('sends DRIVE at 10 Hz or more plus HEARTBEATs, and the device follows without tripping', async () => {
    const { robot, pilot, hostSent, due } = await rig();
    pilot({ left: 0.1, right: 0.1 }, 2);
    const drives = hostSent.filter((m) => m.type === MsgType.DRIVE).length;
    const beats = hostSent.filter((m) => m.type === MsgType.HEARTBEAT).length;
    expect(drives).toBeGreaterThanOrEqual(20);
    expect(beats).toBeGreaterThanOrEqual(19);
    expect(due.watchdog).toBe(Watchdog.OK);
    expect(due.counters.watchdogTrips).toBe(0);
    expect(due.wheelSpeeds.left).toBeCloseTo(0.1, 5);
    const tm = robot.telemetry();
    expect(tm.rpm).toBeGreaterThan(295);
    expect(tm.latencyMs).toBeLessThan(50);
    expect(tm.linkErrors).toBe(0);
    expect(tm.watchdog).toBe('ok');
  });

  it('unplugged: next() reports the disconnect and the device watchdog stops the wheels within 300 ms', async () => {
    const { robot, run, pilot, due, host } = await rig();
    pilot({ left: 0.3, right: 0.3 }, 1.5);
    // The step generator runs in 1/16 microstep/s units: 0.3 m/s is 0.2999988 m/s.
    expect(due.wheelSpeeds.left).toBeCloseTo(0.3, 5);
    host.end('unplugged');
    due.unplug();
    const gone = await robot.next();
    expect(gone).toEqual({ kind: 'disconnected', reason: 'unplugged' });
    expect(await robot.next()).toEqual({ kind: 'disconnected', reason: 'unplugged' });
    run(0.3);
    expect(due.watchdog).toBe(Watchdog.TRIPPED);
    expect(due.wheelSpeeds).toEqual({ left: 0, right: 0 });
    // From full speed to rest within 300 ms of the last DRIVE/HEARTBEAT.
    expect(due.wheelsStoppedAt! - due.lastHostAt).toBeLessThanOrEqual(0.3);
    expect(due.wheelsStoppedAt! - due.lastHostAt).toBeGreaterThan(0.2);
    expect(due.counters.watchdogTrips).toBe(1);
  });

  it('a silent device counts as gone', async () => {
    const sch = new ManualScheduler();
    const [host] = memoryTransportPair();
    const robot = new SerialRobot(host, quietScene().robot, { scheduler: sch });
    const p = robot.next();
    sch.advanceTo(2500);
    expect(await p).toEqual({ kind: 'disconnected', reason: 'no data from the robot for 2.0 s' });
  });

  it('close() stops the wheels and releases the transport', async () => {
    const { robot, run, pilot, due, hostSent } = await rig();
    pilot({ left: 0.2, right: 0.2 }, 1);
    await robot.close();
    expect(hostSent.some((m) => m.type === MsgType.STOP)).toBe(true);
    run(1);
    expect(due.wheelSpeeds).toEqual({ left: 0, right: 0 });
    expect((await robot.next()).kind).toBe('disconnected');
  });
});

describe('VirtualDue', () => {
  it('drops stale DRIVEs and clamps speeds', async () => {
    const frames: LinkMessage[] = [];
    const spy = new LinkDecoder(({ msg }) => frames.push(msg));
    const due = await VirtualDue.create(quietScene(), (b) => spy.push(b));
    const drive = (seq: number, v: number): void =>
      due.receive(encodeFrame({ type: MsgType.DRIVE, driveSeq: seq, leftUmS: v, rightUmS: v, cmdAgeMs: 0 }, seq));
    const beat = (t: number): void => {
      due.receive(encodeFrame({ type: MsgType.HEARTBEAT, token: 1 }, 0));
      due.advanceTo(t);
    };
    drive(10, 100000);
    drive(9, -100000);
    drive(10, -100000);
    for (let t = 0.1; t <= 1; t += 0.1) beat(t);
    expect(due.counters.staleDrives).toBe(2);
    expect(due.wheelSpeeds.left).toBeCloseTo(0.1, 5);
    drive(11, 5_000_000);
    for (let t = 1.1; t <= 2; t += 0.1) beat(t);
    expect(due.wheelSpeeds.left).toBeLessThanOrEqual(due.sim.robot.maxWheelSpeed);
    const status = frames.filter((m) => m.type === MsgType.STATUS).at(-1);
    expect(status && status.type === MsgType.STATUS && status.staleDrives).toBe(2);
  });

  it('never starts the wheels without a host and reports its watchdog', async () => {
    const frames: LinkMessage[] = [];
    const spy = new LinkDecoder(({ msg }) => frames.push(msg));
    const due = await VirtualDue.create(quietScene(), (b) => spy.push(b));
    due.advanceTo(2);
    expect(due.watchdog).toBe(Watchdog.IDLE);
    expect(frames.filter((m) => m.type === MsgType.HELLO).length).toBeGreaterThanOrEqual(2);
    expect(frames.filter((m) => m.type === MsgType.LDS).length).toBeGreaterThan(50);
  });
});

describe("the host's watchdog on the Pilot (issue 15)", () => {
  it('a Pilot that stops producing commands gets a STOP 300 ms later, and the wheels rest within 100 ms of it', async () => {
    const { robot, run, pilot, due, hostSent, sch } = await rig();
    run(0.5);
    robot.drive({ left: 0.3, right: 0.3 });
    const lastCmdAt = sch.now();
    // The Pilot (its worker, its SLAM step) hangs now; the host's event loop runs on.
    let stopAt: number | null = null;
    let restAt: number | null = null;
    const seen = hostSent.length;
    for (let i = 0; i < 100; i++) {
      run(0.01);
      if (stopAt === null && hostSent.slice(seen).some((m) => m.type === MsgType.STOP)) stopAt = sch.now();
      if (restAt === null && due.wheelSpeeds.left === 0 && due.wheelSpeeds.right === 0 && sch.now() - lastCmdAt > 100) restAt = sch.now();
    }
    expect(stopAt! - lastCmdAt).toBeGreaterThan(300);
    expect(stopAt! - lastCmdAt).toBeLessThanOrEqual(350 + 1e-6);
    expect(restAt! - stopAt!).toBeLessThanOrEqual(100);
    // The link stays up: heartbeats keep the device's watchdog happy; the DRIVEs say how old the command is.
    expect(due.watchdog).toBe(Watchdog.OK);
    const drives = hostSent.filter((m) => m.type === MsgType.DRIVE);
    const last = drives.at(-1)!;
    expect(last.type === MsgType.DRIVE && last.leftUmS).toBe(0);
    expect(last.type === MsgType.DRIVE && last.cmdAgeMs).toBeGreaterThan(900);
    expect(robot.telemetry().pilotTimeouts).toBe(1);
    // The Pilot comes back: the next command drives again.
    pilot({ left: 0.1, right: 0.1 }, 1);
    expect(due.wheelSpeeds.left).toBeCloseTo(0.1, 5);
    await robot.close();
  });

  it('SET outside the limits: the host refuses it with the limit named; the device refuses it too and says why', async () => {
    const { robot, run, due } = await rig();
    run(0.3);
    expect(() => robot.set(300, 0)).toThrow(/wheel acceleration 0 m\/s²: the device takes 0\.05–2 m\/s²/);
    expect(() => robot.set(1000)).toThrow(/LDS speed 1000 rpm: the device takes 0 \(off\) or 180–360 rpm/);
    robot.set(250, 1);
    run(0.1);
    expect(due.counters.setRefusals).toBe(0);
    // A host that does not check (another program on the port): the device refuses, STATUS says why.
    due.receive(encodeFrame({ type: MsgType.SET, ldsTargetRpm: 300, maxWheelAccelMmS2: 0 }, 9999));
    run(0.05);
    expect(due.counters.setRefusals).toBe(1);
    const tm = robot.telemetry();
    expect(tm.setRefusals).toBe(1);
    expect(tm.lastError).toBe('the device refused a SET: acceleration must be 50–2000 mm/s²');
    await robot.close();
  });

  it('a Pilot commanding once per scan (5 Hz) never trips it', async () => {
    const { robot, run, due } = await rig();
    for (let i = 0; i < 25; i++) {
      robot.drive({ left: 0.2, right: 0.2 });
      run(0.2);
    }
    expect(robot.telemetry().pilotTimeouts).toBe(0);
    expect(due.counters.staleCommands).toBe(0);
    expect(due.wheelSpeeds.left).toBeCloseTo(0.2, 5);
    await robot.close();
  });

  it('the device resetting itself (hardware watchdog): the host sees the new boot, counts no losses, keeps its odometry', async () => {
    const { robot, run, due } = await rig();
    run(0.5);
    robot.drive({ left: 0.2, right: 0.2 });
    for (let i = 0; i < 10; i++) {
      robot.drive({ left: 0.2, right: 0.2 });
      run(0.2);
    }
    const before = robot.odometry();
    expect(before.pose.x).toBeGreaterThan(0.2);
    due.board.stallLoop(400_000); // the loop hangs: the step interrupt stops the wheels, the watchdog resets the board at 250 ms
    run(0.6);
    expect(due.counters.watchdogResets).toBe(1);
    expect(robot.hello?.resetCause).toBe(ResetCause.WATCHDOG);
    const tm = robot.telemetry();
    expect(tm.reboots).toBe(1);
    expect(tm.lost).toBe(0);
    expect(tm.lastError).toMatch(/hardware watchdog/);
    // Odometry carries on from where it was (the new boot's step counts start at 0), and time runs forward.
    const after = robot.odometry();
    expect(Math.abs(after.pose.x - before.pose.x)).toBeLessThan(0.05);
    expect(after.stamp).toBeGreaterThan(before.stamp);
    for (let i = 0; i < 5; i++) {
      robot.drive({ left: 0.2, right: 0.2 });
      run(0.2);
    }
    expect(robot.odometry().pose.x).toBeGreaterThan(after.pose.x + 0.05);
    await robot.close();
  });
});

describe('VirtualDue: the firmware (WebAssembly) on the simulated robot', () => {
  it('turns the simulated wheels by its step pulses: the drivers count what ODOM reports, within DRV8825 timing', async () => {
    const { robot, pilot, due } = await rig();
    pilot({ left: 0.25, right: -0.1 }, 2);
    pilot({ left: -0.3, right: 0.3 }, 2);
    const b = due.board;
    expect(Math.abs(b.motorPositions.left)).toBeGreaterThan(1000);
    expect(b.motorPositions).toEqual(b.stepCounts);
    expect(b.pulseViolations).toBe(0);
    // The body moved by exactly those microsteps.
    const r = due.sim.robot;
    const perStep = (2 * Math.PI * r.wheelRadius) / (r.stepsPerRev * r.microsteps);
    expect(due.sim.wheelDistances.left).toBeCloseTo(b.motorPositions.left * perStep, 9);
    expect(due.sim.wheelDistances.right).toBeCloseTo(b.motorPositions.right * perStep, 9);
    await robot.close();
  });

  it("spins the LDS up from rest with the firmware's PI loop and holds it near 300 rpm", async () => {
    const { robot, run, due } = await rig();
    run(1);
    // The first turn only completes once the motor is up to speed.
    expect(due.lastScan).not.toBeNull();
    let lo = Infinity;
    let hi = -Infinity;
    run(4);
    for (let i = 0; i < 150; i++) {
      run(0.1);
      lo = Math.min(lo, due.ldsRpm);
      hi = Math.max(hi, due.ldsRpm);
    }
    // The virtual sensor delivers each turn at once, so when a turn takes a little over
    // 200 ms the firmware sees "no frame for 200 ms" (a stalled motor) and kicks the duty:
    // a few rpm of wobble the real, frame-by-frame sensor does not cause.
    expect(lo).toBeGreaterThan(290);
    expect(hi).toBeLessThan(315);
    expect(robot.telemetry().rpm).toBeGreaterThan(290);
    await robot.close();
  });
});

describe('SerialRobot timing', () => {
  it('stamps a swept turn at its end with its beams\' times, and the odometry there', async () => {
    const sch = new ManualScheduler();
    const [host, dev] = memoryTransportPair();
    const params = quietScene().robot;
    const robot = new SerialRobot(host, params, { scheduler: sch });
    const perStep = (2 * Math.PI * params.wheelRadius) / (params.stepsPerRev * params.microsteps);
    const v = 0.2; // m/s straight ahead
    let seq = 0;
    const send = (m: LinkMessage): void => dev.write(encodeFrame(m, seq++));
    const turn = encodeRevolution(
      { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(2) },
      300,
    );
    // Frames 0..89 over 1.0 s … 1.2 s (one every 2.22 ms), ODOM every 20 ms from 0.
    const events: { t: number; m: LinkMessage }[] = [];
    for (let k = 0; k <= 70; k++) {
      const t = k * 0.02;
      const steps = Math.round((v * t) / perStep);
      events.push({ t, m: { type: MsgType.ODOM, deviceTimeUs: Math.round(t * 1e6), leftSteps: steps, rightSteps: steps } });
    }
    for (let f = 0; f < 90; f++) {
      const t = 1 + (f * 0.2) / 89;
      events.push({ t, m: { type: MsgType.LDS, deviceTimeUs: Math.round(t * 1e6), frames: turn.slice(f * 22, f * 22 + 22) } });
    }
    events.sort((a, b) => a.t - b.t);
    for (const e of events) send(e.m);
    const s = await robot.next();
    expect(s.kind).toBe('scan');
    if (s.kind !== 'scan') return;
    expect(s.scan.stamp).toBeCloseTo(1.2, 6);
    expect(s.odometry.stamp).toBeCloseTo(1.2, 6);
    expect(s.odometry.pose.x).toBeCloseTo(v * 1.2, 3);
    // Clockwise: beam 0 is the degree measured last; beam 359 is degree 0, three degrees before frame 0 was in.
    expect(s.scan.timeIncrement).toBeCloseTo(-0.2 / 89 / 4, 9);
    expect(beamTime(s.scan, 359)).toBeCloseTo(1 - (0.2 / 89) * 0.75, 6);
    expect(Math.abs(s.odometry.pose.y)).toBeLessThan(1e-9);
    await robot.close();
  });
});
