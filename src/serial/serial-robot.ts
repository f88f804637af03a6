/**
 * SerialRobot: the Arduino Due behind the Robot interface (src/core/contracts.ts), over any
 * ByteTransport (WebSerial, a MessagePort into the Pilot worker, memory in tests).
 *
 * - LDS messages carry the sensor's XV-11 frames byte for byte; the streaming decoder and
 *   the revolution assembler (src/serial/xv11) turn them into one 360-beam Scan per turn.
 * - ODOM carries cumulative microsteps per wheel; with the robot's parameters they become
 *   wheel distances (2π·r / (stepsPerRev·microsteps) per step) and an odom-frame pose
 *   (exact arc integration).
 * - DRIVE is re-sent at 10 Hz with a fresh sequence number and a HEARTBEAT goes out between
 *   them, so the device's 200 ms watchdog sees the host every 50 ms and stops the wheels
 *   within 300 ms of the host going away.
 * - The host's own watchdog is on the Pilot: each DRIVE carries the age of the Pilot's
 *   latest command, and when the Pilot has produced nothing for `commandTimeoutMs` (a
 *   stalled worker, a hung SLAM step) the host sends STOP and drives zero until the next
 *   command, so a live event loop re-sending a dead Pilot's last command cannot keep the
 *   robot driving. (The device also stops on a DRIVE whose command is that old.)
 * - A HELLO from a new boot of the device restarts the loss count, the odometry baseline
 *   and the device clock's offset (its counters and clock started again).
 * - Unplug, close or a silent device: next() resolves { kind: 'disconnected', reason }.
 */
import type { Robot, RobotGone, RobotSample } from '../core/contracts.js';
import { arcStepDistances, clampWheelSpeed, stepLength } from '../core/drive.js';
import type { RobotParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import { STOP, type DriveCommand, type Odometry, type Scan } from '../core/types.js';
import { encodeFrame, LinkDecoder } from './link/frame.js';
import { MAX_COMMAND_AGE_MS, MsgType, SET_LIMITS, type HelloMsg, type LinkMessage } from './link/messages.js';
import { LinkMonitor, type LinkTelemetry } from './link-monitor.js';
import type { ByteTransport } from './transport.js';
import { Xv11Decoder } from './xv11/decoder.js';
import { RevolutionAssembler, type RevolutionOptions } from './xv11/revolution.js';
import { OdometryHistory } from './odometry-history.js';

export interface Scheduler {
  /** Milliseconds, monotonic. */
  now(): number;
  setInterval(fn: () => void, ms: number): unknown;
  clearInterval(handle: unknown): void;
}

const REAL_SCHEDULER: Scheduler = {
  now: () => performance.now(),
  setInterval: (fn, ms) => setInterval(fn, ms),
  clearInterval: (h) => clearInterval(h as ReturnType<typeof setInterval>),
};

export interface SerialRobotOptions {
  /** How the LDS is mounted and which way it turns. */
  lidar: Partial<RevolutionOptions>;
  /** Half the DRIVE period: DRIVE and HEARTBEAT alternate at this period [ms]. */
  linkPeriodMs: number;
  /** No bytes from the device for this long means it is gone [ms]. */
  silenceMs: number;
  /** Scans kept when the Pilot reads slower than the LDS turns (oldest dropped). */
  maxQueued: number;
  /** No drive()/stop() from the Pilot for this long: the host sends STOP [ms]. */
  commandTimeoutMs: number;
  scheduler: Scheduler;
}

export const DEFAULT_SERIAL_ROBOT: Readonly<Omit<SerialRobotOptions, 'scheduler'>> = Object.freeze({
  lidar: {},
  // 50 ms: DRIVE at 10 Hz (the link protocol's host rate, docs/link-protocol.md) and a HEARTBEAT in between.
  linkPeriodMs: 50,
  // Ten STATUS periods: a healthy device sends something every 20 ms (ODOM).
  silenceMs: 2000,
  // Two scans (0.4 s): SLAM must see fresh data, not a backlog.
  maxQueued: 2,
  // The Pilot commands once per scan (5 Hz): a command 300 ms old means it missed one and more.
  commandTimeoutMs: MAX_COMMAND_AGE_MS,
});

export interface SerialRobotTelemetry extends LinkTelemetry {
  scans: number;
  /** Scans dropped because the Pilot was busy. */
  scansDropped: number;
  /** XV-11 frames the host-side decoder found bad inside LDS messages (should stay 0). */
  hostLdsErrors: number;
  connected: boolean;
  disconnectReason: string | null;
  /** Where the device's HELLO disagrees with the parameters the host drives with, or null. */
  paramsMismatch: string | null;
  /** Times the Pilot went quiet for commandTimeoutMs while the wheels were commanded to move (the host sent STOP). */
  pilotTimeouts: number;
}

/** Compares a device's HELLO with the host's robot parameters (1 % tolerance on lengths). */
export function helloMismatch(h: HelloMsg, p: RobotParams): string | null {
  const diffs: string[] = [];
  const near = (a: number, b: number): boolean => Math.abs(a - b) <= 0.01 * Math.abs(b);
  if (!near(h.wheelRadiusUm / 1e6, p.wheelRadius)) diffs.push(`wheel radius ${h.wheelRadiusUm / 1000} mm vs ${p.wheelRadius * 1000} mm`);
  if (!near(h.wheelBaseUm / 1e6, p.wheelBase)) diffs.push(`wheel base ${h.wheelBaseUm / 1000} mm vs ${p.wheelBase * 1000} mm`);
  if (h.stepsPerRev * h.microsteps !== p.stepsPerRev * p.microsteps)
    diffs.push(`${h.stepsPerRev}×${h.microsteps} steps/rev vs ${p.stepsPerRev}×${p.microsteps}`);
  return diffs.length ? `the device says ${diffs.join(', ')} (host value second)` : null;
}

/** Unwraps a u32 microsecond clock into seconds; monotonic across the device's reboots. */
class DeviceClock {
  private last = -1;
  private high = 0;
  private offset = 0;
  private lastSeconds = 0;
  private rebasing = false;
  seconds(us: number): number {
    if (this.rebasing) {
      // The first time of a new boot continues from the last one of the old.
      this.rebasing = false;
      this.high = 0;
      this.offset = this.lastSeconds - us / 1e6;
    } else if (this.last >= 0 && us < this.last && this.last - us > 0x80000000) this.high += 0x100000000;
    this.last = us;
    this.lastSeconds = this.offset + (this.high + us) / 1e6;
    return this.lastSeconds;
  }
  /** The device restarted its clock (a new boot). */
  rebase(): void {
    this.rebasing = this.last >= 0;
  }
}

export class SerialRobot implements Robot {
  readonly params: RobotParams;
  private readonly opts: SerialRobotOptions;
  private readonly link: LinkDecoder;
  private readonly monitor: LinkMonitor;
  private readonly xv11: Xv11Decoder;
  private readonly revs: RevolutionAssembler;
  private readonly clock = new DeviceClock();
  private readonly queue: RobotSample[] = [];
  private waiters: ((s: RobotSample | RobotGone) => void)[] = [];
  private gone: RobotGone | null = null;
  private timer: unknown = null;
  private cmd: DriveCommand = STOP;
  /** When the Pilot last called drive() or stop() [scheduler ms], and whether the host gave up on it. */
  private cmdAt: number;
  private pilotSilent = false;
  private pilotTimeouts = 0;
  private seq = 0;
  private driveSeq = 0;
  private token = 0;
  private tickCount = 0;
  private lastRx: number;
  private ldsStamp = 0;
  private lastSteps: { left: number; right: number } | null = null;
  private pose: Pose2 = { x: 0, y: 0, theta: 0 };
  /** The last ODOM poses, for the odometry at scan stamps. */
  private readonly history = new OdometryHistory();
  private odomStamp = 0;
  private scans = 0;
  private scansDropped = 0;
  /** The device's HELLO (its firmware, protocol and parameters), once received. */
  hello: HelloMsg | null = null;

  constructor(
    private readonly transport: ByteTransport,
    params: RobotParams,
    opts: Partial<SerialRobotOptions> = {},
  ) {
    this.params = params;
    this.opts = { ...DEFAULT_SERIAL_ROBOT, scheduler: REAL_SCHEDULER, ...opts };
    const sch = this.opts.scheduler;
    this.monitor = new LinkMonitor(() => sch.now());
    this.lastRx = sch.now();
    this.cmdAt = sch.now();
    this.revs = new RevolutionAssembler((rev) => this.onScan(rev.scan), this.opts.lidar);
    this.xv11 = new Xv11Decoder((f) => this.revs.push(f, this.ldsStamp));
    this.link = new LinkDecoder(({ msg, newBoot }) => this.onMessage(msg, newBoot === true));
    transport.onData((b) => {
      this.lastRx = sch.now();
      this.monitor.deviceBytes(b);
      this.link.push(b);
    });
    transport.onClose((reason) => this.finish(reason === 'closed' ? 'the link was closed' : reason));
    this.timer = sch.setInterval(() => this.tick(), this.opts.linkPeriodMs);
    // Start from a clean frame boundary and say hello with a heartbeat.
    this.transport.write(new Uint8Array([0]));
    this.send({ type: MsgType.HEARTBEAT, token: this.token++ });
  }

  telemetry(): SerialRobotTelemetry {
    return {
      ...this.monitor.telemetry(),
      scans: this.scans,
      scansDropped: this.scansDropped,
      hostLdsErrors: this.xv11.stats.checksumErrors,
      connected: this.gone === null,
      disconnectReason: this.gone?.reason ?? null,
      paramsMismatch: this.hello ? helloMismatch(this.hello, this.params) : null,
      pilotTimeouts: this.pilotTimeouts,
    };
  }

  /** Odometry from the latest ODOM (device clock) [s, odom frame]. */
  odometry(): Odometry {
    return { stamp: this.odomStamp, pose: { ...this.pose } };
  }

  next(): Promise<RobotSample | RobotGone> {
    const s = this.queue.shift();
    if (s) return Promise.resolve(s);
    if (this.gone) return Promise.resolve(this.gone);
    return new Promise((resolve) => this.waiters.push(resolve));
  }

  drive(cmd: DriveCommand): void {
    if (this.gone) return;
    const m = this.params.maxWheelSpeed;
    this.cmd = { left: clampWheelSpeed(cmd.left, m), right: clampWheelSpeed(cmd.right, m) };
    this.pilotCommanded();
    this.sendDrive();
  }

  stop(): void {
    this.cmd = STOP;
    this.pilotCommanded();
    if (this.gone) return;
    this.send({ type: MsgType.STOP });
    this.sendDrive();
  }

  async close(): Promise<void> {
    if (!this.gone) this.stop();
    this.finish('closed');
    await this.transport.close();
  }

  /**
   * Asks the device for another LDS speed [rpm] or acceleration limit [m/s²]. Values the
   * firmware would refuse (SET_LIMITS) are refused here first, with a RangeError naming
   * the limit and the value; the device checks again and answers a bad one with STATUS.
   */
  set(ldsTargetRpm: number, maxWheelAccel = this.params.maxWheelAccel): void {
    const rpm = Math.round(ldsTargetRpm);
    const acc = Math.round(maxWheelAccel * 1000);
    const [r0, r1] = SET_LIMITS.ldsRpm;
    const [a0, a1] = SET_LIMITS.accelMmS2;
    if (!(rpm === 0 || (rpm >= r0 && rpm <= r1))) throw new RangeError(`LDS speed ${ldsTargetRpm} rpm: the device takes 0 (off) or ${r0}–${r1} rpm`);
    if (!(acc >= a0 && acc <= a1)) throw new RangeError(`wheel acceleration ${maxWheelAccel} m/s²: the device takes ${a0 / 1000}–${a1 / 1000} m/s²`);
    this.send({ type: MsgType.SET, ldsTargetRpm: rpm, maxWheelAccelMmS2: acc });
  }

  private pilotCommanded(): void {
    this.cmdAt = this.opts.scheduler.now();
    this.pilotSilent = false;
  }

  private tick(): void {
    if (this.gone) return;
    const now = this.opts.scheduler.now();
    if (now - this.lastRx > this.opts.silenceMs) {
      this.finish(`no data from the robot for ${(this.opts.silenceMs / 1000).toFixed(1)} s`);
      return;
    }
    if (!this.pilotSilent && now - this.cmdAt > this.opts.commandTimeoutMs) {
      // The Pilot has gone quiet: do not keep its last command alive for it.
      this.pilotSilent = true;
      if (this.cmd.left !== 0 || this.cmd.right !== 0) {
        this.pilotTimeouts++;
        this.cmd = STOP;
        this.send({ type: MsgType.STOP });
      }
    }
    if (this.tickCount++ % 2 === 0) this.sendDrive();
    else this.send({ type: MsgType.HEARTBEAT, token: this.token++ >>> 0 });
  }

  private sendDrive(): void {
    this.driveSeq = (this.driveSeq + 1) & 0xffff;
    this.send({
      type: MsgType.DRIVE,
      driveSeq: this.driveSeq,
      leftUmS: Math.round(this.cmd.left * 1e6),
      rightUmS: Math.round(this.cmd.right * 1e6),
      cmdAgeMs: Math.min(0xffff, Math.max(0, Math.round(this.opts.scheduler.now() - this.cmdAt))),
    });
  }

  private send(msg: LinkMessage): void {
    if (this.gone) return;
    const bytes = encodeFrame(msg, this.seq);
    this.seq = (this.seq + 1) & 0xffff;
    this.monitor.hostBytes(bytes);
    this.transport.write(bytes);
  }

  private onMessage(msg: LinkMessage, newBoot: boolean): void {
    switch (msg.type) {
      case MsgType.HELLO:
        this.hello = msg;
        if (newBoot) {
          // Its step counters restarted at 0 (the next ODOM is a new baseline, not a jump
          // back) and so did its clock (stamps carry on from the last one).
          this.lastSteps = null;
          this.clock.rebase();
        }
        break;
      case MsgType.LDS:
        this.ldsStamp = this.clock.seconds(msg.deviceTimeUs);
        this.xv11.push(msg.frames);
        break;
      case MsgType.ODOM:
        this.onOdom(this.clock.seconds(msg.deviceTimeUs), msg.leftSteps, msg.rightSteps);
        break;
      default:
        break;
    }
  }

  private onOdom(stamp: number, left: number, right: number): void {
    this.odomStamp = stamp;
    this.history.record(stamp, this.pose);
    const prev = this.lastSteps;
    this.lastSteps = { left, right };
    if (!prev) return;
    const perStep = stepLength(this.params);
    // int32 wrap-around: the difference of two int32 counters is exact modulo 2^32.
    const dl = ((left - prev.left) | 0) * perStep;
    const dr = ((right - prev.right) | 0) * perStep;
    this.pose = arcStepDistances(this.pose, dl, dr, this.params.wheelBase, { x: 0, y: 0, theta: 0 });
    this.history.record(stamp, this.pose, true);
  }

  /**
   * The scan comes stamped at the end of its turn with its beams' times (the revolution
   * assembler; the Scan contract, src/core/types.ts), and gets the odometry at that stamp,
   * where SLAM deskews it to. The virtual Due sends a turn at once: then the stamp is that
   * instant and the scan is instantaneous.
   */
  private onScan(scan: Scan): void {
    this.scans++;
    const stamp = scan.stamp;
    const odometry: Odometry = { stamp, pose: this.history.at(stamp, this.pose) };
    const sample: RobotSample = { kind: 'scan', scan, odometry };
    const w = this.waiters.shift();
    if (w) {
      w(sample);
      return;
    }
    this.queue.push(sample);
    if (this.queue.length > this.opts.maxQueued) {
      this.queue.shift();
      this.scansDropped++;
    }
  }

  private finish(reason: string): void {
    if (this.gone) return;
    this.gone = { kind: 'disconnected', reason };
    // Old scans are no use once the robot is gone: the Pilot should pause now.
    this.queue.length = 0;
    if (this.timer !== null) this.opts.scheduler.clearInterval(this.timer);
    this.timer = null;
    const ws = this.waiters;
    this.waiters = [];
    for (const w of ws) w(this.gone);
  }
}
