/**
 * VirtualDue: the Due firmware itself (src/serial/firmware: the C++ core compiled to
 * WebAssembly on a virtual board) wired to the simulator (src/sim). Nothing here decides
 * what the device does: the firmware does, exactly as on the robot. This file is the rest
 * of the robot:
 * - the wheels: the firmware's step pulses, as two emulated DRV8825s counted them, turn the
 *   simulated wheels (Simulator.stepDistances), so the body moves by what the steppers did;
 * - the LDS: its motor follows the firmware's PWM duty (first order), and each completed
 *   turn is measured by the simulator and sent to the firmware's UART as the real sensor's
 *   90 XV-11 frames, reporting the motor's speed; the firmware's PI loop closes on it;
 * - the USB cable: host bytes in, device bytes out through `emit`, or not (unplugged,
 *   closed).
 *
 * Time is the simulator's: advanceTo(t) (seconds since power-on) runs both in lockstep,
 * from a real-time loop in the browser or by hand in tests.
 *
 * There is no TypeScript model of the device's behaviour any more: the shared vectors
 * (tests/vectors/) run against this build and the host build of the same C++.
 */
import { stepLength } from '../core/drive.js';
import type { Scan } from '../core/types.js';
import type { Scene } from '../scene/types.js';
import { Simulator } from '../sim/simulator.js';
import type { WatchdogState } from './link/messages.js';
import { FirmwareBoard, Usb, type BoardCounters } from './firmware/index.js';
import { encodeRevolution } from './xv11/encoder.js';
import type { Xv11Direction } from './xv11/revolution.js';

export interface VirtualDueOptions {
  seed?: number;
  /** The LDS speed set point the firmware boots with [rpm]. */
  ldsRpm: number;
  /** Which way the virtual LDS numbers its degrees (as the real one, clockwise). */
  direction: Xv11Direction;
  /** The LDS motor: steady speed per PWM count [rpm] and time constant [s] (a first-order motor). */
  ldsMotorRpmPerCount: number;
  ldsMotorTauS: number;
}

export const DEFAULT_VIRTUAL_DUE: Readonly<VirtualDueOptions> = Object.freeze({
  ldsRpm: 300,
  direction: 'cw',
  // ~400 rpm at full duty, τ 0.4 s: the motor the PI gains were tuned on (motor_pi.h).
  ldsMotorRpmPerCount: 1.6,
  ldsMotorTauS: 0.4,
});

export class VirtualDue {
  readonly sim: Simulator;
  readonly opts: VirtualDueOptions;
  readonly board: FirmwareBoard;
  private readonly stepLength: number;
  private lastPos: { left: number; right: number };
  private rpm = 0;
  private turn = 0;
  /** Simulator time at which the firmware's clock read 0 (moves when its watchdog resets it). */
  private bootAt = 0;
  private resets = 0;
  /** The scan the last LDS turn was encoded from (ground truth for tests). */
  lastScan: Scan | null = null;

  private constructor(
    board: FirmwareBoard,
    sim: Simulator,
    opts: VirtualDueOptions,
    private readonly emit: (bytes: Uint8Array) => void,
  ) {
    this.board = board;
    this.sim = sim;
    this.opts = opts;
    this.stepLength = stepLength(sim.robot);
    this.lastPos = board.motorPositions;
    // The boot HELLO.
    this.flush();
  }

  /** A powered-on virtual Due over `scene`; `emit` receives every byte it writes to USB. */
  static async create(scene: Scene, emit: (bytes: Uint8Array) => void, opts: Partial<VirtualDueOptions> = {}): Promise<VirtualDue> {
    const o: VirtualDueOptions = { ...DEFAULT_VIRTUAL_DUE, ...opts };
    const r = scene.robot;
    const board = await FirmwareBoard.create({
      wheelRadiusUm: r.wheelRadius * 1e6,
      wheelBaseUm: r.wheelBase * 1e6,
      stepsPerRev: r.stepsPerRev,
      microsteps: r.microsteps,
      maxWheelSpeedMmS: r.maxWheelSpeed * 1000,
      maxWheelAccelMmS2: r.maxWheelAccel * 1000,
      ldsTargetRpm: o.ldsRpm,
    });
    // The virtual sensor measures a turn at one instant (tick below): its beams are not swept.
    const sim = new Simulator(scene, { motionDistortion: false, ...(o.seed === undefined ? {} : { seed: o.seed }) });
    return new VirtualDue(board, sim, o, emit);
  }

  /** Seconds since power-on (the simulator's clock, which the device's follows; the times below are on it too). */
  get deviceTime(): number {
    return this.sim.time;
  }
  get watchdog(): WatchdogState {
    return this.board.watchdog as WatchdogState;
  }
  /** Device time of the last DRIVE or HEARTBEAT [s]. */
  get lastHostAt(): number {
    return this.bootAt + this.board.lastHostUs / 1e6;
  }
  /** Set when the watchdog last fired [device s], for the UI and e2e. */
  get lastTripAt(): number | null {
    const t = this.board.lastTripUs;
    return t === null ? null : this.bootAt + t / 1e6;
  }
  /** When the wheels came to rest after the last trip [device s]. */
  get wheelsStoppedAt(): number | null {
    const t = this.board.wheelsStoppedUs;
    return t === null ? null : this.bootAt + t / 1e6;
  }
  /** The wheel speeds the step generators are heading for [m/s]. */
  get target(): { left: number; right: number } {
    return this.toSpeeds(this.board.targetQ);
  }
  /** The wheel speeds the steppers turn now [m/s]. */
  get wheelSpeeds(): { left: number; right: number } {
    return this.toSpeeds(this.board.speedQ);
  }
  get counters(): BoardCounters {
    return this.board.counters;
  }
  /** The virtual LDS motor's speed [rpm] and the duty the firmware drives it with. */
  get ldsRpm(): number {
    return this.rpm;
  }
  get ldsPwm(): number {
    return this.board.ldsPwm;
  }

  private toSpeeds(q: { left: number; right: number }): { left: number; right: number } {
    return { left: (q.left / 16) * this.stepLength, right: (q.right / 16) * this.stepLength };
  }

  /** Bytes from the host (what SerialUSB.read returns on the device). */
  receive(bytes: Uint8Array): void {
    this.board.hostBytes(bytes);
  }

  /** USB unplugged (or the host stopped reading): the device runs on, its output queue fills. */
  unplug(): void {
    this.board.usb = Usb.NOT_READING;
  }
  /** The host has the port open and reads. */
  replug(): void {
    this.board.usb = Usb.READING;
  }
  /** The host closed the port: the device's writes go nowhere. */
  close(): void {
    this.board.usb = Usb.CLOSED;
  }

  /** Runs the device and the world up to `t` [s since power-on], one physics tick at a time. */
  advanceTo(t: number): void {
    const dt = this.sim.dt;
    while (this.sim.time + dt <= t + 1e-9) this.tick(dt);
  }

  private tick(dt: number): void {
    const o = this.opts;
    this.rpm += ((o.ldsMotorRpmPerCount * this.board.ldsPwm - this.rpm) / o.ldsMotorTauS) * dt;
    this.turn += (this.rpm / 60) * dt;
    this.board.run(dt * 1e6);
    const p = this.board.motorPositions;
    // int32 microstep counters: their difference is exact modulo 2^32.
    this.sim.stepDistances(((p.left - this.lastPos.left) | 0) * this.stepLength, ((p.right - this.lastPos.right) | 0) * this.stepLength);
    this.lastPos = p;
    const resets = this.board.counters.watchdogResets;
    if (resets !== this.resets) {
      this.resets = resets;
      this.bootAt = this.sim.time - this.board.nowUs / 1e6;
    }
    if (this.turn >= 1) {
      // A turn done: measured now, at the simulator's pose (the virtual sensor takes the
      // whole turn at its end, so a scan and the ODOM beside it agree; the real one sweeps
      // over the turn, see docs/link-protocol.md), its 90 frames into the UART at once.
      this.turn = this.turn >= 2 ? 0 : this.turn - 1;
      this.lastScan = this.sim.scan();
      this.board.ldsBytes(encodeRevolution(this.lastScan, this.rpm, { direction: o.direction }));
    }
    this.flush();
  }

  private flush(): void {
    const out = this.board.takeOutput();
    if (out.length > 0) this.emit(out);
  }
}
