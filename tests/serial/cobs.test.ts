import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { cobsDecode, cobsEncode } from '../../src/serial/link/cobs.js';
import { encodeFrame, LinkDecoder, type DecodedFrame } from '../../src/serial/link/frame.js';
import { MsgType } from '../../src/serial/link/messages.js';

const b = (...x: number[]): Uint8Array => Uint8Array.from(x);
const dec = (x: Uint8Array, start?: number, end?: number): number[] | null => {
  const r = cobsDecode(x, start, end);
  return r ? [...r] : null;
};

describe('COBS block boundaries', () => {
  it('accepts a code that ends its block exactly at the end, rejects one that points one byte past it', () => {
    expect(dec(b(0x03, 0x11, 0x22))).toEqual([0x11, 0x22]);
    expect(dec(b(0x04, 0x11, 0x22))).toBeNull();
    expect(dec(b(0x02, 0x07, 0x02, 0x01))).toEqual([0x07, 0x00, 0x01]);
    expect(dec(b(0x02, 0x07, 0x03, 0x01))).toBeNull();
    expect(dec(b(0x01))).toEqual([]);
    expect(dec(b(0x02))).toBeNull();
  });
  it('honours the end of a window inside a larger buffer: the byte after it is not part of the block', () => {
    const buf = b(0x09, 0x03, 0x11, 0x22, 0x33, 0x00);
    expect(dec(buf, 1, 4)).toEqual([0x11, 0x22]);
    expect(dec(buf, 1, 3)).toBeNull();
    // Code 3 at index 1 needs bytes 2 and 3; with end = 3, byte 3 (0x22) lies outside.
    expect(dec(b(0x00, 0x03, 0x11, 0x22), 1, 3)).toBeNull();
  });
  it('a full 0xFF block carries 254 bytes and no implied zero; 253 bytes under code 0xFF is short', () => {
    const data = Array.from({ length: 254 }, (_, i) => (i % 255) + 1);
    expect(dec(b(0xff, ...data))).toEqual(data);
    expect(dec(b(0xff, ...data.slice(0, 253)))).toBeNull();
    // Followed by another block: still no zero between them.
    expect(dec(b(0xff, ...data, 0x02, 0x05))).toEqual([...data, 0x05]);
  });
  it('rejects a zero byte anywhere in the encoded block', () => {
    expect(dec(b(0x00))).toBeNull();
    expect(dec(b(0x03, 0x11, 0x00))).toBeNull();
    expect(dec(b(0x02, 0x11, 0x00, 0x01))).toBeNull();
  });
  it('round-trips any bytes, encodes with no zero and at most one byte per 254 of overhead', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 700 }), (raw) => {
        const enc = cobsEncode(raw);
        expect(enc.includes(0)).toBe(false);
        expect(enc.length).toBeLessThanOrEqual(raw.length + Math.ceil(raw.length / 254) + 1);
        expect(dec(enc)).toEqual([...raw]);
      }),
      { seed: 17, numRuns: 300 },
    );
  });
});

describe('COBS boundaries in the stream decoder', () => {
  it('a block one byte short is a COBS error even when the buffer still holds a longer earlier frame', () => {
    // The earlier ECHO leaves non-zero bytes in the receive buffer past the short frame's end:
    // a decoder that reads one byte too far would find data there instead of rejecting.
    const out: DecodedFrame[] = [];
    const d = new LinkDecoder((f) => out.push(f));
    d.push(encodeFrame({ type: MsgType.ECHO, token: 0x01020304, deviceTimeUs: 0x05060708 }, 1));
    d.push(b(0x04, 0x01, 0x02, 0x00));
    d.push(b(0x02, 0x07, 0x03, 0x01, 0x00));
    d.push(encodeFrame({ type: MsgType.STOP }, 2));
    expect(out.map((f) => f.msg.type)).toEqual([MsgType.ECHO, MsgType.STOP]);
    expect(d.stats.cobsErrors).toBe(2);
    expect(d.errors).toBe(2);
    expect(d.lastError).toBe('bad COBS block');
  });
});
