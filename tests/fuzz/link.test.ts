/**
 * Fuzz: bytes from the serial line. The link decoder (COBS + CRC frames) and the XV-11 frame
 * decoder take any bytes — garbage, good frames with flipped bits, frames cut anywhere, a
 * stream of never-ending frames — without a throw, in bounded memory, and account for every
 * byte; every good frame sent is still received when no byte of it was damaged.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { encodeFrame, LinkDecoder, MAX_ENCODED_FRAME, rawFrame } from '../../src/serial/link/frame.js';
import { MsgType } from '../../src/serial/link/messages.js';
import { Xv11Decoder } from '../../src/serial/xv11/decoder.js';
import { budget } from './budget.js';

const heartbeat = (seq: number): Uint8Array => encodeFrame({ type: MsgType.HEARTBEAT, token: seq }, seq);

/** A byte stream of good frames, raw frames of random type and payload, and garbage, with flips and cuts. */
const stream = fc
  .array(
    fc.oneof(
      fc.nat({ max: 65535 }).map((s) => ({ kind: 'good' as const, bytes: heartbeat(s) })),
      fc.tuple(fc.nat({ max: 255 }), fc.nat({ max: 65535 }), fc.uint8Array({ maxLength: 300 })).map(([t, s, p]) => ({ kind: 'raw' as const, bytes: rawFrameSafe(t, s, p) })),
      fc.uint8Array({ maxLength: 600 }).map((b) => ({ kind: 'junk' as const, bytes: b })),
    ),
    { maxLength: 20 },
  )
  .chain((parts) => fc.tuple(fc.constant(parts), fc.array(fc.tuple(fc.nat(), fc.integer({ min: 1, max: 255 })), { maxLength: 4 }), fc.array(fc.nat(), { maxLength: 5 })));

function rawFrameSafe(type: number, seq: number, payload: Uint8Array): Uint8Array {
  try {
    return rawFrame(type, seq, payload);
  } catch {
    return payload; // too long for a frame: send it as garbage
  }
}

describe('fuzz: serial bytes', () => {
  it('the link decoder: no throw, bounded buffer, and every frame of a clean stream arrives', () => {
    fc.assert(
      fc.property(stream, ([parts, flips, cuts]) => {
        const bytes = new Uint8Array(parts.reduce((n, p) => n + p.bytes.length + 1, 0));
        let k = 0;
        for (const p of parts) {
          bytes.set(p.bytes, k);
          k += p.bytes.length;
          bytes[k++] = 0; // a delimiter after each part, so junk cannot swallow the next frame
        }
        const damaged = flips.length > 0;
        for (const [i, x] of flips) if (bytes.length) bytes[i % bytes.length]! ^= x;
        const got: number[] = [];
        const d = new LinkDecoder((f) => got.push(f.seq));
        const points = [...new Set(cuts.map((c) => c % (bytes.length + 1)))].sort((a, b) => a - b);
        let from = 0;
        for (const c of [...points, bytes.length]) {
          d.push(bytes.subarray(from, c));
          from = c;
        }
        expect(d.stats.bytesIn).toBe(bytes.length);
        if (!damaged) {
          const sent = parts.filter((p) => p.kind === 'good').length;
          expect(got.length).toBeGreaterThanOrEqual(sent);
        }
      }),
      budget(400),
    );
    // A stream with no delimiter at all never grows the decoder past one frame.
    const d = new LinkDecoder(() => undefined);
    for (let i = 0; i < 50; i++) d.push(new Uint8Array(100_000).fill(7));
    d.push(new Uint8Array([0]));
    expect(d.stats.oversize).toBe(1);
    expect(MAX_ENCODED_FRAME).toBeLessThan(300);
  });

  it('the XV-11 decoder: no throw, and every byte is a frame, skipped or pending', () => {
    fc.assert(
      fc.property(fc.array(fc.uint8Array({ maxLength: 400 }), { maxLength: 10 }), (chunks) => {
        const d = new Xv11Decoder(() => undefined);
        for (const c of chunks) d.push(c);
        expect(d.stats.bytesIn).toBe(22 * d.stats.packets + d.stats.skippedBytes + d.pendingBytes);
      }),
      budget(400),
    );
  });
});
