import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { crc16 } from '../../src/serial/link/crc16.js';
import { cobsDecode } from '../../src/serial/link/cobs.js';
import { encodeFrame, LinkDecoder, type DecodedFrame } from '../../src/serial/link/frame.js';
import { encodePayload, type LinkMessage } from '../../src/serial/link/messages.js';

interface Independent {
  name: string;
  type: number;
  seq: number;
  message: Record<string, number>;
  payload: string;
  crc: number;
  frame: string;
}
const file = JSON.parse(readFileSync(new URL('../vectors/link-independent.json', import.meta.url), 'utf8')) as { vectors: Independent[] };
const bytes = (h: string): Uint8Array => Uint8Array.from(Buffer.from(h, 'hex'));
const hex = (b: Uint8Array): string => Buffer.from(b).toString('hex');

describe('link frames from an independent source (docs/link-protocol.md by hand, not our encoder)', () => {
  it('covers host and device messages, an empty payload and a sequence number at the wrap', () => {
    expect(file.vectors.length).toBeGreaterThanOrEqual(7);
    expect(file.vectors.some((v) => v.payload === '')).toBe(true);
    expect(file.vectors.some((v) => v.seq === 0xffff)).toBe(true);
  });
  for (const v of file.vectors) {
    it(`${v.name}: the TypeScript codec writes the same bytes and reads back the same message`, () => {
      const msg = { type: v.type, ...v.message } as LinkMessage;
      expect(hex(encodePayload(msg))).toBe(v.payload);
      expect(hex(encodeFrame(msg, v.seq))).toBe(v.frame);
      // The CRC sits in the last two raw bytes, little-endian, over everything before it.
      const raw = cobsDecode(bytes(v.frame), 0, v.frame.length / 2 - 1)!;
      expect(raw[raw.length - 2]! | (raw[raw.length - 1]! << 8)).toBe(v.crc);
      expect(crc16(raw, 0, raw.length - 2)).toBe(v.crc);
      const out: DecodedFrame[] = [];
      const d = new LinkDecoder((f) => out.push(f));
      d.push(bytes(v.frame));
      expect(d.errors).toBe(0);
      expect(out).toHaveLength(1);
      expect(out[0]!.seq).toBe(v.seq);
      expect(out[0]!.msg).toEqual(msg);
    });
  }
});
