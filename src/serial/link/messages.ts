/**
 * The link's messages (docs/link-protocol.md). All integers little-endian. Field order
 * here is the wire order, and the order of `fields` in tests/vectors/link.json, which the
 * firmware host tests read too.
 */

/** 2: HELLO gained stopDecelMmS2, uptimeMs, resetCause; STATUS setRefusals, lastRefusal,
 * loopStalls; DRIVE cmdAgeMs. */
export const PROTOCOL_VERSION = 2;
/** Largest payload of one message [bytes]; keeps a whole frame in one COBS block. */
export const MAX_PAYLOAD = 240;
/** Most XV-11 frames one LDS message carries ((240 − 4) / 22). */
export const MAX_LDS_FRAMES_PER_MESSAGE = 10;

export const MsgType = {
  HELLO: 0x01,
  LDS: 0x02,
  ODOM: 0x03,
  STATUS: 0x04,
  ECHO: 0x05,
  DRIVE: 0x10,
  STOP: 0x11,
  HEARTBEAT: 0x12,
  SET: 0x13,
} as const;
export type MsgTypeCode = (typeof MsgType)[keyof typeof MsgType];

/** Watchdog states reported in STATUS. */
export const Watchdog = {
  /** No DRIVE or HEARTBEAT yet since reset (wheels stopped). */
  IDLE: 0,
  /** Host alive: commands are being followed. */
  OK: 1,
  /** Host silent for longer than the timeout: the device stopped the wheels. */
  TRIPPED: 2,
} as const;
export type WatchdogState = (typeof Watchdog)[keyof typeof Watchdog];

/** Why the device refused the last SET (STATUS lastRefusal); the ranges are the firmware's (device.h). */
export const Refusal = { NONE: 0, LDS_RPM: 1, ACCEL: 2 } as const;
/** What a SET may ask for: LDS speed 0 (off) or 180..360 rpm, acceleration 50..2000 mm/s². */
export const SET_LIMITS = Object.freeze({ ldsRpm: [180, 360] as const, accelMmS2: [50, 2000] as const });
/** A DRIVE whose command is older than this stops the wheels (device.h kMaxCommandAgeMs). */
export const MAX_COMMAND_AGE_MS = 300;
/** Why the device last started (HELLO resetCause: the SAM3X reset controller's RSTTYP). */
export const ResetCause = { POWER_ON: 0, BACKUP: 1, WATCHDOG: 2, SOFTWARE: 3, USER: 4 } as const;

export interface HelloMsg {
  type: typeof MsgType.HELLO;
  fwMajor: number;
  fwMinor: number;
  fwPatch: number;
  protocol: number;
  /** Wheel radius [µm]. */
  wheelRadiusUm: number;
  /** Wheel base [µm]. */
  wheelBaseUm: number;
  stepsPerRev: number;
  microsteps: number;
  /** [mm/s] */
  maxWheelSpeedMmS: number;
  /** [mm/s²] */
  maxWheelAccelMmS2: number;
  /** LDS motor speed set point [rpm]. */
  ldsTargetRpm: number;
  /** The fixed stop ramp of STOP, the watchdog and a stalled loop [mm/s²]. */
  stopDecelMmS2: number;
  /** Time since the device started [ms]: smaller than the last HELLO's means a new boot. */
  uptimeMs: number;
  /** ResetCause of that start (2: its hardware watchdog reset it). */
  resetCause: number;
}
/** XV-11 frames byte for byte, as the device's UART received them. */
export interface LdsMsg {
  type: typeof MsgType.LDS;
  /** Device clock when the last of these frames was complete [µs, wraps at 2^32]. */
  deviceTimeUs: number;
  /** n × 22 bytes, n in 1..10. */
  frames: Uint8Array;
}
export interface OdomMsg {
  type: typeof MsgType.ODOM;
  deviceTimeUs: number;
  /** Cumulative microsteps since reset, forward positive (int32, wraps). */
  leftSteps: number;
  rightSteps: number;
}
export interface StatusMsg {
  type: typeof MsgType.STATUS;
  deviceTimeUs: number;
  /** LDS speed as it reports it [1/64 rpm]. */
  ldsRpm64: number;
  /** LDS motor PWM duty 0..255. */
  ldsPwm: number;
  watchdog: WatchdogState;
  ldsTargetRpm: number;
  /** Messages the device dropped because the host was not reading. */
  txDropped: number;
  ldsChecksumErrors: number;
  ldsSkippedBytes: number;
  /** Frames from the host with bad COBS, bad CRC, bad header or oversize. */
  rxErrors: number;
  /** DRIVEs dropped for an old sequence number. */
  staleDrives: number;
  watchdogTrips: number;
  /** SETs refused as out of range, and why the last one was (Refusal). */
  setRefusals: number;
  lastRefusal: number;
  /** Times the step interrupt found loop() stalled and stopped the wheels. */
  loopStalls: number;
}
export interface EchoMsg {
  type: typeof MsgType.ECHO;
  token: number;
  deviceTimeUs: number;
}
export interface DriveMsg {
  type: typeof MsgType.DRIVE;
  /** Increments with each DRIVE (uint16, wraps); older ones are dropped. */
  driveSeq: number;
  /** Wheel surface speeds [µm/s], forward positive. */
  leftUmS: number;
  rightUmS: number;
  /** How long ago the host's Pilot produced this command [ms, saturating at 65535]. */
  cmdAgeMs: number;
}
export interface StopMsg {
  type: typeof MsgType.STOP;
}
export interface HeartbeatMsg {
  type: typeof MsgType.HEARTBEAT;
  /** Echoed back in ECHO, for round-trip latency. */
  token: number;
}
export interface SetMsg {
  type: typeof MsgType.SET;
  ldsTargetRpm: number;
  maxWheelAccelMmS2: number;
}

export type LinkMessage =
  | HelloMsg
  | LdsMsg
  | OdomMsg
  | StatusMsg
  | EchoMsg
  | DriveMsg
  | StopMsg
  | HeartbeatMsg
  | SetMsg;

type Kind = 'u8' | 'u16' | 'u32' | 'i32';
const SIZE: Record<Kind, number> = { u8: 1, u16: 2, u32: 4, i32: 4 };

/** Fixed-layout messages: field name and kind in wire order. */
export const LAYOUTS: Record<number, readonly (readonly [string, Kind])[]> = {
  [MsgType.HELLO]: [
    ['fwMajor', 'u8'],
    ['fwMinor', 'u8'],
    ['fwPatch', 'u8'],
    ['protocol', 'u8'],
    ['wheelRadiusUm', 'u32'],
    ['wheelBaseUm', 'u32'],
    ['stepsPerRev', 'u16'],
    ['microsteps', 'u8'],
    ['maxWheelSpeedMmS', 'u16'],
    ['maxWheelAccelMmS2', 'u16'],
    ['ldsTargetRpm', 'u16'],
    ['stopDecelMmS2', 'u16'],
    ['uptimeMs', 'u32'],
    ['resetCause', 'u8'],
  ],
  [MsgType.ODOM]: [
    ['deviceTimeUs', 'u32'],
    ['leftSteps', 'i32'],
    ['rightSteps', 'i32'],
  ],
  [MsgType.STATUS]: [
    ['deviceTimeUs', 'u32'],
    ['ldsRpm64', 'u16'],
    ['ldsPwm', 'u8'],
    ['watchdog', 'u8'],
    ['ldsTargetRpm', 'u16'],
    ['txDropped', 'u32'],
    ['ldsChecksumErrors', 'u32'],
    ['ldsSkippedBytes', 'u32'],
    ['rxErrors', 'u32'],
    ['staleDrives', 'u32'],
    ['watchdogTrips', 'u16'],
    ['setRefusals', 'u16'],
    ['lastRefusal', 'u8'],
    ['loopStalls', 'u16'],
  ],
  [MsgType.ECHO]: [
    ['token', 'u32'],
    ['deviceTimeUs', 'u32'],
  ],
  [MsgType.DRIVE]: [
    ['driveSeq', 'u16'],
    ['leftUmS', 'i32'],
    ['rightUmS', 'i32'],
    ['cmdAgeMs', 'u16'],
  ],
  [MsgType.STOP]: [],
  [MsgType.HEARTBEAT]: [['token', 'u32']],
  [MsgType.SET]: [
    ['ldsTargetRpm', 'u16'],
    ['maxWheelAccelMmS2', 'u16'],
  ],
};

export function layoutSize(type: number): number {
  return (LAYOUTS[type] ?? []).reduce((s, [, k]) => s + SIZE[k], 0);
}

/** The payload bytes of a message. Throws RangeError on a field that does not fit. */
export function encodePayload(msg: LinkMessage): Uint8Array {
  if (msg.type === MsgType.LDS) {
    const n = msg.frames.length;
    if (n === 0 || n % 22 !== 0 || n / 22 > MAX_LDS_FRAMES_PER_MESSAGE)
      throw new RangeError(`LDS message: ${n} bytes is not 1..10 whole XV-11 frames`);
    const out = new Uint8Array(4 + n);
    new DataView(out.buffer).setUint32(0, msg.deviceTimeUs >>> 0, true);
    out.set(msg.frames, 4);
    return out;
  }
  const layout = LAYOUTS[msg.type]!;
  const out = new Uint8Array(layoutSize(msg.type));
  const dv = new DataView(out.buffer);
  const rec = msg as unknown as Record<string, number>;
  let o = 0;
  for (const [name, kind] of layout) {
    const v = rec[name];
    if (typeof v !== 'number' || !Number.isInteger(v)) throw new RangeError(`${name}: expected an integer, got ${v}`);
    switch (kind) {
      case 'u8':
        if (v < 0 || v > 0xff) throw new RangeError(`${name}: ${v} does not fit u8`);
        dv.setUint8(o, v);
        break;
      case 'u16':
        if (v < 0 || v > 0xffff) throw new RangeError(`${name}: ${v} does not fit u16`);
        dv.setUint16(o, v, true);
        break;
      case 'u32':
        if (v < 0 || v > 0xffffffff) throw new RangeError(`${name}: ${v} does not fit u32`);
        dv.setUint32(o, v, true);
        break;
      case 'i32':
        if (v < -0x80000000 || v > 0x7fffffff) throw new RangeError(`${name}: ${v} does not fit i32`);
        dv.setInt32(o, v, true);
        break;
    }
    o += SIZE[kind];
  }
  return out;
}

/** Parses a payload; returns an error string for an unknown type or a wrong length. */
export function decodePayload(type: number, p: Uint8Array): LinkMessage | string {
  if (type === MsgType.LDS) {
    const n = p.length - 4;
    if (n <= 0 || n % 22 !== 0) return `LDS payload of ${p.length} bytes is not 4 + n·22`;
    const dv = new DataView(p.buffer, p.byteOffset, p.byteLength);
    return { type: MsgType.LDS, deviceTimeUs: dv.getUint32(0, true), frames: p.slice(4) };
  }
  const layout = LAYOUTS[type];
  if (!layout) return `unknown message type 0x${type.toString(16).padStart(2, '0')}`;
  const size = layoutSize(type);
  if (p.length !== size) return `message type 0x${type.toString(16)}: payload ${p.length} bytes, expected ${size}`;
  const dv = new DataView(p.buffer, p.byteOffset, p.byteLength);
  const rec: Record<string, number> = { type };
  let o = 0;
  for (const [name, kind] of layout) {
    rec[name] =
      kind === 'u8' ? dv.getUint8(o) : kind === 'u16' ? dv.getUint16(o, true) : kind === 'u32' ? dv.getUint32(o, true) : dv.getInt32(o, true);
    o += SIZE[kind];
  }
  return rec as unknown as LinkMessage;
}

/** A message's fields in wire order as numbers (the `fields` of the shared vectors). */
export function messageFields(msg: LinkMessage): number[] {
  if (msg.type === MsgType.LDS) return [msg.deviceTimeUs];
  const rec = msg as unknown as Record<string, number>;
  return LAYOUTS[msg.type]!.map(([name]) => rec[name]!);
}
