/**
 * The firmware itself, in WebAssembly: `rumbo_due.wasm` is the Due firmware's
 * hardware-independent core (arduino/rumbo_due/src/rumbo/) on a virtual board
 * (arduino/virtual/: two emulated DRV8825s on the step pins, the USB port and the LDS UART
 * as byte queues, loop() once a millisecond and the step interrupt every 25 µs), built by
 * `make -C arduino wasm` and committed, so the app runs without clang. Its clock is the
 * caller's: nothing in it reads a wall clock.
 *
 * The same file loads in the browser (Vite serves it in dev and emits it as an asset in
 * `npm run build`) and in Node (tests, CLI, benches), which read it from disk.
 */

/** Microseconds per step-interrupt tick (40 kHz). */
export const TICK_US = 25;

/** The host end of the USB cable (virtual_board.h UsbState). */
export const Usb = {
  /** Port open, the host reads everything. */
  READING: 0,
  /** Port open but nobody reads, or the cable is pulled: the device's output queue fills. */
  NOT_READING: 1,
  /** No host has the port open: the device's writes go nowhere, as over a UART. */
  CLOSED: 2,
} as const;
export type UsbState = (typeof Usb)[keyof typeof Usb];

interface Exports {
  memory: WebAssembly.Memory;
  rumbo_in_buf(): number;
  rumbo_in_buf_size(): number;
  rumbo_boot(wheelRadiusUm: number, wheelBaseUm: number, stepsPerRev: number, microsteps: number, maxSpeedMmS: number, maxAccelMmS2: number, ldsTargetRpm: number, nowUs: number): void;
  rumbo_host_bytes(n: number): number;
  rumbo_lds_bytes(n: number): number;
  rumbo_run(us: number): void;
  rumbo_set_usb(state: number): void;
  rumbo_out_buf(): number;
  rumbo_out_len(): number;
  rumbo_out_take(): void;
  rumbo_now_us(): number;
  rumbo_watchdog(): number;
  rumbo_left_position(): number;
  rumbo_right_position(): number;
  rumbo_left_steps(): number;
  rumbo_right_steps(): number;
  rumbo_pulse_violations(): number;
  rumbo_left_speed_q(): number;
  rumbo_right_speed_q(): number;
  rumbo_left_target_q(): number;
  rumbo_right_target_q(): number;
  rumbo_speed_q(umPerS: number): number;
  rumbo_lds_pwm(): number;
  rumbo_stale_drives(): number;
  rumbo_watchdog_trips(): number;
  rumbo_drives(): number;
  rumbo_heartbeats(): number;
  rumbo_rx_errors(): number;
  rumbo_tx_dropped(): number;
  rumbo_last_host_us(): number;
  rumbo_last_trip_us(): number;
  rumbo_wheels_stopped_us(): number;
  rumbo_lds_checksum_errors(): number;
  rumbo_set_refusals(): number;
  rumbo_last_refusal(): number;
  rumbo_loop_stalls(): number;
  rumbo_stale_commands(): number;
  rumbo_watchdog_resets(): number;
  rumbo_stall_loop(us: number): void;
  rumbo_fields(): number;
  rumbo_max_fields(): number;
  rumbo_scratch(): number;
  rumbo_crc16(n: number): number;
  rumbo_cobs_encode(n: number): number;
  rumbo_cobs_decode(n: number): number;
  rumbo_link_reset(): void;
  rumbo_link_push(n: number): void;
  rumbo_link_decoded(): number;
  rumbo_link_type(): number;
  rumbo_link_seq(): number;
  rumbo_link_lds_len(): number;
  rumbo_link_errors(kind: number): number;
  rumbo_link_encode(type: number, seq: number, ldsLen: number): number;
}

const WASM_URL = new URL('./rumbo_due.wasm', import.meta.url);
let modulePromise: Promise<WebAssembly.Module> | null = null;

async function wasmBytes(): Promise<BufferSource> {
  if (WASM_URL.protocol === 'file:') {
    // Node: read the file beside this module. The specifier is a variable so that Vite
    // leaves the import alone in the browser bundle, where this branch never runs.
    const fsName = 'node:fs/promises';
    const fs = (await import(/* @vite-ignore */ fsName)) as { readFile(u: URL): Promise<Uint8Array<ArrayBuffer>> };
    return fs.readFile(WASM_URL);
  }
  const r = await fetch(WASM_URL);
  if (!r.ok) throw new Error(`firmware: cannot load ${WASM_URL.href} (HTTP ${r.status})`);
  return r.arrayBuffer();
}

/** The compiled firmware module (compiled once, shared by every board). */
export function firmwareModule(): Promise<WebAssembly.Module> {
  modulePromise ??= wasmBytes().then((b) => WebAssembly.compile(b));
  return modulePromise;
}

/** The robot numbers the firmware is built with (DeviceConfig), from the scene's robot. */
export interface BoardConfig {
  wheelRadiusUm: number;
  wheelBaseUm: number;
  stepsPerRev: number;
  microsteps: number;
  maxWheelSpeedMmS: number;
  maxWheelAccelMmS2: number;
  ldsTargetRpm: number;
}

/** Device counters the firmware keeps (and reports in STATUS). */
export interface BoardCounters {
  staleDrives: number;
  watchdogTrips: number;
  drives: number;
  heartbeats: number;
  rxErrors: number;
  txDropped: number;
  ldsChecksumErrors: number;
  /** SETs refused as out of range, and why the last one was (Refusal in link/messages.ts). */
  setRefusals: number;
  lastRefusal: number;
  /** Times the step interrupt found loop() stalled and stopped the wheels. */
  loopStalls: number;
  /** DRIVEs whose command was too old to follow. */
  staleCommands: number;
  /** Resets by the (emulated) hardware watchdog since power-on. */
  watchdogResets: number;
}

/** u32 "never" the board uses for times that have not happened. */
const NEVER = 0xffffffff;

/**
 * One virtual Due running the firmware: bytes in (USB from the host, UART from the LDS),
 * bytes out (USB to the host), the wheels' microsteps and the LDS motor's duty out.
 */
export class FirmwareBoard {
  private readonly x: Exports;
  private readonly inBuf: number;
  private readonly inSize: number;

  private constructor(instance: WebAssembly.Instance) {
    this.x = instance.exports as unknown as Exports;
    this.inBuf = this.x.rumbo_in_buf();
    this.inSize = this.x.rumbo_in_buf_size();
  }

  /** A new board (its own wasm instance), powered on at device time 0. */
  static async create(cfg: BoardConfig): Promise<FirmwareBoard> {
    const instance = await WebAssembly.instantiate(await firmwareModule(), {});
    const b = new FirmwareBoard(instance);
    b.boot(cfg);
    return b;
  }

  /** Power-on (again): a fresh device at the board's clock, or at `nowUs`. */
  boot(cfg: BoardConfig, nowUs = 0): void {
    const u = (v: number, max: number, what: string): number => {
      const r = Math.round(v);
      if (!(r >= 0 && r <= max)) throw new RangeError(`firmware: ${what} ${v} does not fit the device's ${max} limit`);
      return r;
    };
    this.x.rumbo_boot(
      u(cfg.wheelRadiusUm, 0xffffffff, 'wheel radius [µm]'),
      u(cfg.wheelBaseUm, 0xffffffff, 'wheel base [µm]'),
      u(cfg.stepsPerRev, 0xffff, 'steps per revolution'),
      u(cfg.microsteps, 0xff, 'microsteps'),
      u(cfg.maxWheelSpeedMmS, 0xffff, 'max wheel speed [mm/s]'),
      u(cfg.maxWheelAccelMmS2, 0xffff, 'max wheel acceleration [mm/s²]'),
      u(cfg.ldsTargetRpm, 0xffff, 'LDS speed [rpm]'),
      nowUs >>> 0,
    );
  }

  private put(bytes: Uint8Array, take: (n: number) => number): boolean {
    let ok = true;
    for (let o = 0; o < bytes.length; o += this.inSize) {
      const part = bytes.subarray(o, o + this.inSize);
      new Uint8Array(this.x.memory.buffer, this.inBuf, part.length).set(part);
      ok = take(part.length) === 1 && ok;
    }
    return ok;
  }

  /** Bytes from the host over USB (read by the next loop pass); false if its buffer overflowed. */
  hostBytes(bytes: Uint8Array): boolean {
    return this.put(bytes, (n) => this.x.rumbo_host_bytes(n));
  }

  /** Bytes from the LDS on the UART; false if its buffer overflowed. */
  ldsBytes(bytes: Uint8Array): boolean {
    return this.put(bytes, (n) => this.x.rumbo_lds_bytes(n));
  }

  /** Runs the board for `us` microseconds (whole 25 µs ticks). */
  run(us: number): void {
    this.x.rumbo_run(Math.max(0, Math.round(us)));
  }

  /** loop() stops running for `us` (a firmware bug, a blocking call): the step interrupt and the hardware watchdog carry on. */
  stallLoop(us: number): void {
    this.x.rumbo_stall_loop(Math.max(0, Math.round(us)) >>> 0);
  }

  set usb(state: UsbState) {
    this.x.rumbo_set_usb(state);
  }

  /** What the device wrote to USB since the last call (a copy). */
  takeOutput(): Uint8Array {
    const n = this.x.rumbo_out_len();
    const out = new Uint8Array(this.x.memory.buffer, this.x.rumbo_out_buf(), n).slice();
    this.x.rumbo_out_take();
    return out;
  }

  /** Device clock [µs since power-on, wraps at 2^32]. */
  get nowUs(): number {
    return this.x.rumbo_now_us() >>> 0;
  }
  /** Watchdog state (Watchdog in link/messages.ts). */
  get watchdog(): number {
    return this.x.rumbo_watchdog();
  }
  /** Wheel positions as the drivers saw the STEP/DIR pins [microsteps, forward positive]. */
  get motorPositions(): { left: number; right: number } {
    return { left: this.x.rumbo_left_position(), right: this.x.rumbo_right_position() };
  }
  /** Wheel positions as the firmware counts them (what ODOM reports). */
  get stepCounts(): { left: number; right: number } {
    return { left: this.x.rumbo_left_steps(), right: this.x.rumbo_right_steps() };
  }
  /** STEP/DIR timing breaches the drivers saw (should stay 0). */
  get pulseViolations(): number {
    return this.x.rumbo_pulse_violations() >>> 0;
  }
  /** Step generator speeds and targets [microsteps/s × 16]. */
  get speedQ(): { left: number; right: number } {
    return { left: this.x.rumbo_left_speed_q(), right: this.x.rumbo_right_speed_q() };
  }
  get targetQ(): { left: number; right: number } {
    return { left: this.x.rumbo_left_target_q(), right: this.x.rumbo_right_target_q() };
  }
  /** The firmware's conversion of a wheel speed [µm/s] to microsteps/s × 16. */
  speedQOf(umPerS: number): number {
    return this.x.rumbo_speed_q(Math.round(umPerS) | 0);
  }
  /** LDS motor PWM duty 0..255. */
  get ldsPwm(): number {
    return this.x.rumbo_lds_pwm();
  }
  get counters(): BoardCounters {
    const x = this.x;
    return {
      staleDrives: x.rumbo_stale_drives() >>> 0,
      watchdogTrips: x.rumbo_watchdog_trips() >>> 0,
      drives: x.rumbo_drives() >>> 0,
      heartbeats: x.rumbo_heartbeats() >>> 0,
      rxErrors: x.rumbo_rx_errors() >>> 0,
      txDropped: x.rumbo_tx_dropped() >>> 0,
      ldsChecksumErrors: x.rumbo_lds_checksum_errors() >>> 0,
      setRefusals: x.rumbo_set_refusals() >>> 0,
      lastRefusal: x.rumbo_last_refusal(),
      loopStalls: x.rumbo_loop_stalls() >>> 0,
      staleCommands: x.rumbo_stale_commands() >>> 0,
      watchdogResets: x.rumbo_watchdog_resets() >>> 0,
    };
  }
  /** Device time of the last DRIVE or HEARTBEAT [µs]. */
  get lastHostUs(): number {
    return this.x.rumbo_last_host_us() >>> 0;
  }
  /** Device time of the last watchdog trip [µs], or null. */
  get lastTripUs(): number | null {
    const v = this.x.rumbo_last_trip_us() >>> 0;
    return v === NEVER ? null : v;
  }
  /** When both wheels were at rest after the last trip [µs], or null. */
  get wheelsStoppedUs(): number | null {
    const v = this.x.rumbo_wheels_stopped_us() >>> 0;
    return v === NEVER ? null : v;
  }

  // ---- the firmware's link codec alone (for the shared vectors) ----

  private scratch(n: number): Uint8Array {
    return new Uint8Array(this.x.memory.buffer, this.x.rumbo_scratch(), n).slice();
  }
  private fieldArray(): Float64Array {
    return new Float64Array(this.x.memory.buffer, this.x.rumbo_fields(), this.x.rumbo_max_fields());
  }
  private load(bytes: Uint8Array): number {
    if (bytes.length > this.inSize) throw new RangeError(`firmware: ${bytes.length} bytes > ${this.inSize}`);
    new Uint8Array(this.x.memory.buffer, this.inBuf, bytes.length).set(bytes);
    return bytes.length;
  }

  crc16(bytes: Uint8Array): number {
    return this.x.rumbo_crc16(this.load(bytes));
  }
  cobsEncode(bytes: Uint8Array): Uint8Array {
    return this.scratch(this.x.rumbo_cobs_encode(this.load(bytes)));
  }
  /** null when malformed. */
  cobsDecode(bytes: Uint8Array): Uint8Array | null {
    const n = this.x.rumbo_cobs_decode(this.load(bytes));
    return n < 0 ? null : this.scratch(n);
  }
  /** A wire frame of the message (fields in wire order), or null when it does not encode. */
  linkEncode(type: number, seq: number, fields: readonly number[], lds?: Uint8Array): Uint8Array | null {
    const f = this.fieldArray();
    f.fill(0);
    fields.forEach((v, i) => (f[i] = v));
    const n = this.x.rumbo_link_encode(type, seq, lds ? this.load(lds) : 0);
    return n === 0 ? null : this.scratch(n);
  }
  /** Feeds a fresh firmware decoder `bytes`; what it delivered and counted. */
  linkDecode(bytes: Uint8Array): { decoded: number; type: number; seq: number; fields: number[]; lds: Uint8Array; errors: { cobs: number; crc: number; oversize: number; message: number } } {
    const x = this.x;
    x.rumbo_link_reset();
    x.rumbo_link_push(this.load(bytes));
    return {
      decoded: x.rumbo_link_decoded(),
      type: x.rumbo_link_type(),
      seq: x.rumbo_link_seq(),
      fields: Array.from(this.fieldArray()),
      lds: this.scratch(x.rumbo_link_lds_len()),
      errors: { cobs: x.rumbo_link_errors(0), crc: x.rumbo_link_errors(1), oversize: x.rumbo_link_errors(2), message: x.rumbo_link_errors(3) },
    };
  }
}
