import { describe, expect, it } from 'vitest';
import { cobsEncode } from '../../src/serial/link/cobs.js';
import { crc16 } from '../../src/serial/link/crc16.js';
import { encodeFrame, LinkDecoder, MAX_ENCODED_FRAME, rawFrame, type DecodedFrame } from '../../src/serial/link/frame.js';
import { decodePayload, encodePayload, MAX_PAYLOAD, MsgType, type LinkMessage } from '../../src/serial/link/messages.js';

const hello = (over: Partial<Record<string, number>> = {}): LinkMessage =>
  ({ type: MsgType.HELLO, fwMajor: 1, fwMinor: 1, fwPatch: 0, protocol: 2, wheelRadiusUm: 35000, wheelBaseUm: 200000, stepsPerRev: 200, microsteps: 16, maxWheelSpeedMmS: 300, maxWheelAccelMmS2: 500, ldsTargetRpm: 300, stopDecelMmS2: 4000, uptimeMs: 1000, resetCause: 0, ...over }) as LinkMessage;
const drive = (leftUmS: number): LinkMessage => ({ type: MsgType.DRIVE, driveSeq: 1, leftUmS, rightUmS: 0, cmdAgeMs: 0 });
const stop: LinkMessage = { type: MsgType.STOP };

function decoder(): { d: LinkDecoder; out: DecodedFrame[] } {
  const out: DecodedFrame[] = [];
  return { d: new LinkDecoder((f) => out.push(f)), out };
}
/** A frame with a good CRC around any raw header + payload. */
const wire = (raw: Uint8Array): Uint8Array => Uint8Array.from([...cobsEncode(raw), 0]);

describe('link message fields at the limits of their wire types', () => {
  it('u8, u16, u32 and i32: the extremes encode, one beyond throws naming the field', () => {
    expect(() => encodePayload(hello({ fwMajor: 255 }))).not.toThrow();
    expect(() => encodePayload(hello({ fwMajor: 256 }))).toThrow(/^fwMajor: 256 does not fit u8$/);
    expect(() => encodePayload(hello({ fwMajor: -1 }))).toThrow(/^fwMajor: -1 does not fit u8$/);
    expect(() => encodePayload(hello({ stepsPerRev: 0xffff }))).not.toThrow();
    expect(() => encodePayload(hello({ stepsPerRev: 0x10000 }))).toThrow(/^stepsPerRev: 65536 does not fit u16$/);
    expect(() => encodePayload(hello({ stepsPerRev: -1 }))).toThrow(/^stepsPerRev: -1 does not fit u16$/);
    expect(() => encodePayload(hello({ uptimeMs: 0xffffffff }))).not.toThrow();
    expect(() => encodePayload(hello({ uptimeMs: 0x100000000 }))).toThrow(/^uptimeMs: 4294967296 does not fit u32$/);
    expect(() => encodePayload(hello({ uptimeMs: -1 }))).toThrow(/^uptimeMs: -1 does not fit u32$/);
    expect(() => encodePayload(drive(0x7fffffff))).not.toThrow();
    expect(() => encodePayload(drive(-0x80000000))).not.toThrow();
    expect(() => encodePayload(drive(0x80000000))).toThrow(/^leftUmS: 2147483648 does not fit i32$/);
    expect(() => encodePayload(drive(-0x80000001))).toThrow(/^leftUmS: -2147483649 does not fit i32$/);
    expect(() => encodePayload(drive(1.5))).toThrow(/^leftUmS: expected an integer, got 1.5$/);
  });
  it('LDS carries 1 to 10 whole XV-11 frames, both ways', () => {
    const lds = (n: number): LinkMessage => ({ type: MsgType.LDS, deviceTimeUs: 7, frames: new Uint8Array(n).fill(0x5a) });
    expect(encodePayload(lds(22))).toHaveLength(26);
    expect(encodePayload(lds(220))).toHaveLength(224);
    for (const n of [0, 21, 23, 242]) expect(() => encodePayload(lds(n)), `${n}`).toThrow(/^LDS message: \d+ bytes is not 1\.\.10 whole XV-11 frames$/);
    expect(decodePayload(MsgType.LDS, new Uint8Array(26))).toMatchObject({ type: MsgType.LDS });
    for (const n of [4, 25, 27]) expect(decodePayload(MsgType.LDS, new Uint8Array(n))).toBe(`LDS payload of ${n} bytes is not 4 + n·22`);
    expect(decodePayload(0x07, new Uint8Array(0))).toBe('unknown message type 0x07');
  });
  it('a raw frame takes at most MAX_PAYLOAD bytes of payload', () => {
    expect(rawFrame(MsgType.STOP, 0, new Uint8Array(MAX_PAYLOAD))).toHaveLength(MAX_PAYLOAD + 7);
    expect(() => rawFrame(MsgType.STOP, 0, new Uint8Array(MAX_PAYLOAD + 1))).toThrow(/^payload 241 bytes > 240$/);
  });
});

describe('the stream decoder at its edges', () => {
  it('starts with no error, ignores empty frames, counts frames', () => {
    const { d, out } = decoder();
    expect(d.lastError).toBe('');
    d.push(Uint8Array.from([0, 0, 0]));
    expect(d.errors).toBe(0);
    d.push(encodeFrame(stop, 0));
    d.push(encodeFrame(stop, 1));
    expect(out).toHaveLength(2);
    expect(d.stats.frames).toBe(2);
  });
  it('a frame too short for a header and CRC, and a header whose length disagrees, are bad messages with a reason', () => {
    const { d } = decoder();
    d.push(wire(Uint8Array.from([2, 0x11, 5])));
    expect(d.stats.badMessages).toBe(1);
    expect(d.stats.crcErrors).toBe(0);
    expect(d.lastError).toBe('frame of 3 bytes is shorter than a header and CRC');
    d.push(wire(Uint8Array.from([2, 0x11, 5, 0, 0, 0xff])));
    expect(d.lastError).toBe('frame of 6 bytes is shorter than a header and CRC');
    // A good CRC over a header that claims 3 payload bytes but carries 4.
    const { d: d2 } = decoder();
    d2.push(wire(withCrc(Uint8Array.from([2, MsgType.HEARTBEAT, 5, 0, 3, 1, 0, 0, 0]))));
    expect(d2.stats.badMessages).toBe(1);
    expect(d2.stats.crcErrors).toBe(0);
    expect(d2.lastError).toBe('header length 3 but 4 payload bytes');
  });
  it('holds MAX_ENCODED_FRAME bytes; one more is oversize', () => {
    const { d } = decoder();
    d.push(Uint8Array.from([...new Array(MAX_ENCODED_FRAME).fill(0x42), 0]));
    expect(d.stats.oversize).toBe(0);
    d.push(Uint8Array.from([...new Array(MAX_ENCODED_FRAME + 1).fill(0x42), 0]));
    expect(d.stats.oversize).toBe(1);
  });
  it('counts lost messages from the sequence, including after seq 0, and not for a jump backwards', () => {
    const { d } = decoder();
    d.push(encodeFrame(stop, 0));
    d.push(encodeFrame(stop, 3));
    expect(d.stats.lost).toBe(2);
    d.push(encodeFrame(stop, 1)); // backwards: a reset, not 65 533 lost
    expect(d.stats.lost).toBe(2);
    const first = decoder();
    first.d.push(encodeFrame(stop, 9)); // nothing before the first message is a loss
    expect(first.d.stats.lost).toBe(0);
  });
  it('a seq-0 HELLO is a new boot only with an uptime under a minute', () => {
    const { d, out } = decoder();
    d.push(encodeFrame(stop, 0));
    d.push(encodeFrame(hello({ uptimeMs: 59_999 }), 0));
    expect(out[1]!.newBoot).toBe(true);
    const late = decoder();
    late.d.push(encodeFrame(stop, 0));
    late.d.push(encodeFrame(hello({ uptimeMs: 60_000 }), 0));
    expect(late.out[1]!.newBoot).toBeUndefined();
    expect(late.d.stats.reboots).toBe(0);
  });
});

/** Header and payload followed by their CRC-16, little-endian. */
function withCrc(body: Uint8Array): Uint8Array {
  const c = crc16(body);
  return Uint8Array.from([...body, c & 0xff, c >> 8]);
}
