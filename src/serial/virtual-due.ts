/**
 * VirtualDue: the firmware's link behaviour (arduino/rumbo_due/src/rumbo/device.cpp) in
 * TypeScript, over the simulator (src/sim). It speaks the real byte stream: HELLO, LDS
 * messages carrying XV-11 frames encoded from simulated revolutions, ODOM with cumulative
 * microsteps, STATUS, ECHO; it follows DRIVE/STOP/SET, drops stale DRIVEs, ramps the
 * wheels at the acceleration limit and its watchdog stops them when the host goes quiet.
 * Behind a fake navigator.serial (fake-webserial.ts) it is the "virtual robot".
 *
 * Time is the device's own: call advanceTo(t) (seconds since power-on) from a real-time
 * loop in the browser, or step it by hand in tests.
 */
import type { Scan } from '../core/types.js';
import type { Scene } from '../scene/types.js';
import { Simulator } from '../sim/simulator.js';
import { encodeFrame, LinkDecoder } from './link/frame.js';
import { MAX_LDS_FRAMES_PER_MESSAGE, MsgType, PROTOCOL_VERSION, Watchdog, type LinkMessage, type WatchdogState } from './link/messages.js';
import { encodeRevolution } from './xv11/encoder.js';
import type { Xv11Direction } from './xv11/revolution.js';

export interface VirtualDueOptions {
  seed?: number;
  /** LDS speed [rpm]; the real LDS wobbles a little around its set point. */
  ldsRpm: number;
  /** Which way the virtual LDS numbers its degrees (as the real one, clockwise). */
  direction: Xv11Direction;
  /** The firmware's timing, as DeviceConfig in device.h. */
  watchdogS: number;
  emergencyDecel: number;
  controlPeriodS: number;
  odomPeriodS: number;
  statusPeriodS: number;
  helloPeriodS: number;
  ldsBatch: number;
}

export const DEFAULT_VIRTUAL_DUE: Readonly<VirtualDueOptions> = Object.freeze({
  ldsRpm: 300,
  direction: 'cw',
  // Same numbers as the firmware (device.h DeviceConfig): 200 ms watchdog, 4 m/s² stop.
  watchdogS: 0.2,
  emergencyDecel: 4,
  // The firmware's loop runs far faster; 10 ms is the sim's own tick.
  controlPeriodS: 0.01,
  odomPeriodS: 0.02,
  statusPeriodS: 0.2,
  helloPeriodS: 1,
  ldsBatch: 3,
});

export interface VirtualDueCounters {
  staleDrives: number;
  watchdogTrips: number;
  drives: number;
  heartbeats: number;
  rxErrors: number;
  txDropped: number;
}

export class VirtualDue {
  readonly sim: Simulator;
  readonly opts: VirtualDueOptions;
  private readonly rx: LinkDecoder;
  private time = 0;
  private seq = 0;
  private wd: WatchdogState = Watchdog.IDLE;
  private lastHost = 0;
  private haveDriveSeq = false;
  private lastDriveSeq = 0;
  private cmdTarget = { left: 0, right: 0 };
  private speed = { left: 0, right: 0 };
  private accel: number;
  private emergency = false;
  private ldsTargetRpm: number;
  private nextOdom = 0;
  private nextStatus = 0;
  private nextHello = 0;
  private nextTurnT = 0;
  private rpm: number;
  private batch: Uint8Array[] = [];
  private connected = true;
  readonly counters: VirtualDueCounters = { staleDrives: 0, watchdogTrips: 0, drives: 0, heartbeats: 0, rxErrors: 0, txDropped: 0 };
  /** The scan the last LDS turn was encoded from (ground truth for tests). */
  lastScan: Scan | null = null;
  /** Set when the watchdog last fired [device s], for the UI and e2e. */
  lastTripAt: number | null = null;
  /** When the wheels came to rest after the last trip [device s]. */
  wheelsStoppedAt: number | null = null;

  /** @param emit receives every byte the device writes to USB */
  constructor(
    scene: Scene,
    private readonly emit: (bytes: Uint8Array) => void,
    opts: Partial<VirtualDueOptions> = {},
  ) {
    this.opts = { ...DEFAULT_VIRTUAL_DUE, ...opts };
    // The firmware ramps the wheels itself; the simulator must follow its ramp, including
    // the watchdog's emergency stop, so its own limit is set to the emergency deceleration.
    const robot = { ...scene.robot, maxWheelAccel: Math.max(scene.robot.maxWheelAccel, this.opts.emergencyDecel) };
    this.sim = new Simulator({ ...scene, robot }, opts.seed === undefined ? {} : { seed: opts.seed });
    this.accel = scene.robot.maxWheelAccel;
    this.ldsTargetRpm = this.opts.ldsRpm;
    this.rpm = this.opts.ldsRpm;
    this.rx = new LinkDecoder(({ msg }) => this.handle(msg));
    this.send(this.hello());
  }

  get deviceTime(): number {
    return this.time;
  }
  get watchdog(): WatchdogState {
    return this.wd;
  }
  /** Device time of the last DRIVE or HEARTBEAT [s]. */
  get lastHostAt(): number {
    return this.lastHost;
  }
  /** The wheel speeds commanded (after clamping), which the ramp is heading for [m/s]. */
  get target(): { left: number; right: number } {
    return { ...this.cmdTarget };
  }
  /** The wheel speeds the steppers turn now [m/s]. */
  get wheelSpeeds(): { left: number; right: number } {
    return { ...this.speed };
  }

  /** Bytes from the host (what SerialUSB.read returns on the device). */
  receive(bytes: Uint8Array): void {
    this.rx.push(bytes);
    this.counters.rxErrors = this.rx.errors;
  }

  /** USB unplugged: the device keeps running (and its watchdog stops the wheels) but nobody hears it. */
  unplug(): void {
    this.connected = false;
  }
  replug(): void {
    this.connected = true;
  }

  /** Runs the device up to `t` [s since power-on]. */
  advanceTo(t: number): void {
    const dt = this.opts.controlPeriodS;
    while (this.time + dt <= t + 1e-9) {
      this.time += dt;
      this.control(dt);
    }
  }

  private control(dt: number): void {
    const t = this.time;
    if (this.wd === Watchdog.OK && t - this.lastHost > this.opts.watchdogS) {
      this.wd = Watchdog.TRIPPED;
      this.counters.watchdogTrips++;
      this.lastTripAt = t;
      this.wheelsStoppedAt = null;
      this.cmdTarget = { left: 0, right: 0 };
      this.emergency = true;
      this.send(this.status());
    }
    const a = (this.emergency ? this.opts.emergencyDecel : this.accel) * dt;
    const ramp = (v: number, w: number): number => (Math.abs(w - v) <= a ? w : v + Math.sign(w - v) * a);
    this.speed = { left: ramp(this.speed.left, this.cmdTarget.left), right: ramp(this.speed.right, this.cmdTarget.right) };
    if (this.emergency && this.wheelsStoppedAt === null && this.speed.left === 0 && this.speed.right === 0) this.wheelsStoppedAt = t;
    this.sim.setWheels(this.speed);
    this.sim.advanceTo(t);
    if (t >= this.nextOdom - 1e-9) {
      this.nextOdom = t + this.opts.odomPeriodS;
      const s = this.sim.wheelSteps;
      this.send({ type: MsgType.ODOM, deviceTimeUs: this.us(t), leftSteps: s.left | 0, rightSteps: s.right | 0 });
    }
    this.lds(t);
    if (t >= this.nextStatus) {
      this.nextStatus = t + this.opts.statusPeriodS;
      this.send(this.status());
    }
    if (this.wd !== Watchdog.OK && t >= this.nextHello) {
      this.nextHello = t + this.opts.helloPeriodS;
      this.send(this.hello());
    }
  }

  /**
   * The LDS: one turn every 60/rpm s. The virtual sensor measures the whole turn at its end
   * (the simulator's pose now, no motion distortion) and relays its 90 frames at once in
   * messages of `ldsBatch` frames, so a scan and the ODOM just before it agree, as with
   * SimRobot. (The real LDS sweeps over the turn; see docs/link-protocol.md.)
   */
  private lds(t: number): void {
    if (t + 1e-9 < this.nextTurnT) return;
    this.nextTurnT += 60 / this.rpm;
    if (this.nextTurnT < t) this.nextTurnT = t + 60 / this.rpm;
    this.lastScan = this.sim.scan();
    const bytes = encodeRevolution(this.lastScan, this.rpm, { direction: this.opts.direction });
    for (let f = 0; f < 90; f++) {
      this.batch.push(bytes.subarray(f * 22, f * 22 + 22));
      if (this.batch.length >= Math.min(this.opts.ldsBatch, MAX_LDS_FRAMES_PER_MESSAGE)) this.flushLds(t);
    }
    if (this.batch.length > 0) this.flushLds(t);
    // The next turn's speed wobbles ±1 rpm around the set point, as the PI loop holds it.
    this.rpm = this.ldsTargetRpm + Math.sin(t * 1.3);
  }

  private flushLds(t: number): void {
    const frames = new Uint8Array(this.batch.length * 22);
    this.batch.forEach((f, i) => frames.set(f, i * 22));
    this.batch = [];
    this.send({ type: MsgType.LDS, deviceTimeUs: this.us(t), frames });
  }

  private hostAlive(): void {
    if (this.wd !== Watchdog.OK) {
      // A new session: its first DRIVE sets the sequence reference, and the host hears HELLO.
      this.haveDriveSeq = false;
      this.send(this.hello());
    }
    this.wd = Watchdog.OK;
    this.lastHost = this.time;
  }

  private handle(msg: LinkMessage): void {
    switch (msg.type) {
      case MsgType.DRIVE: {
        if (this.wd === Watchdog.OK && this.haveDriveSeq && ((msg.driveSeq - this.lastDriveSeq) << 16) >> 16 <= 0) {
          this.counters.staleDrives++;
          return;
        }
        this.hostAlive();
        this.haveDriveSeq = true;
        this.lastDriveSeq = msg.driveSeq;
        this.counters.drives++;
        const m = this.sim.robot.maxWheelSpeed;
        const clamp = (v: number): number => Math.max(-m, Math.min(m, v / 1e6));
        this.cmdTarget = { left: clamp(msg.leftUmS), right: clamp(msg.rightUmS) };
        this.emergency = false;
        break;
      }
      case MsgType.STOP:
        this.cmdTarget = { left: 0, right: 0 };
        this.emergency = false;
        break;
      case MsgType.HEARTBEAT:
        this.hostAlive();
        this.counters.heartbeats++;
        this.send({ type: MsgType.ECHO, token: msg.token, deviceTimeUs: this.us(this.time) });
        break;
      case MsgType.SET:
        this.ldsTargetRpm = msg.ldsTargetRpm;
        this.accel = msg.maxWheelAccelMmS2 / 1000;
        break;
      default:
        break;
    }
  }

  private us(t: number): number {
    return Math.round(t * 1e6) >>> 0;
  }

  private hello(): LinkMessage {
    const r = this.sim.scene.robot;
    return {
      type: MsgType.HELLO,
      fwMajor: 1,
      fwMinor: 0,
      fwPatch: 0,
      protocol: PROTOCOL_VERSION,
      wheelRadiusUm: Math.round(r.wheelRadius * 1e6),
      wheelBaseUm: Math.round(r.wheelBase * 1e6),
      stepsPerRev: r.stepsPerRev,
      microsteps: r.microsteps,
      maxWheelSpeedMmS: Math.round(r.maxWheelSpeed * 1000),
      maxWheelAccelMmS2: Math.round(this.accel * 1000),
      ldsTargetRpm: this.ldsTargetRpm,
    };
  }

  private status(): LinkMessage {
    return {
      type: MsgType.STATUS,
      deviceTimeUs: this.us(this.time),
      ldsRpm64: Math.round(this.rpm * 64),
      ldsPwm: Math.round(Math.min(255, this.rpm * 0.62)),
      watchdog: this.wd,
      ldsTargetRpm: this.ldsTargetRpm,
      txDropped: this.counters.txDropped,
      ldsChecksumErrors: 0,
      ldsSkippedBytes: 0,
      rxErrors: this.rx.errors,
      staleDrives: this.counters.staleDrives,
      watchdogTrips: this.counters.watchdogTrips & 0xffff,
    };
  }

  private send(msg: LinkMessage): void {
    const bytes = encodeFrame(msg, this.seq);
    this.seq = (this.seq + 1) & 0xffff;
    // Like the firmware's queue when nobody reads: dropped and counted.
    if (!this.connected) {
      this.counters.txDropped++;
      return;
    }
    this.emit(bytes);
  }
}
