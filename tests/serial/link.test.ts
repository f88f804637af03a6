import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { cobsDecode, cobsEncode } from '../../src/serial/link/cobs.js';
import { crc16, CRC16_CHECK } from '../../src/serial/link/crc16.js';
import { encodeFrame, LinkDecoder, MAX_ENCODED_FRAME, type DecodedFrame } from '../../src/serial/link/frame.js';
import { decodePayload, encodePayload, messageFields, MsgType, type LinkMessage } from '../../src/serial/link/messages.js';
import { FirmwareBoard } from '../../src/serial/firmware/index.js';

interface Vector {
  name: string;
  kind: 'crc' | 'cobs' | 'msg' | 'reject';
  raw?: string;
  value?: number;
  frame?: string;
  type?: number;
  seq?: number;
  fields?: number[];
  payload?: string;
  reason?: string;
}
const vectors = JSON.parse(readFileSync(new URL('../vectors/link.json', import.meta.url), 'utf8')) as Vector[];
const bytes = (h: string): Uint8Array => Uint8Array.from(Buffer.from(h, 'hex'));
const hex = (b: Uint8Array): string => Buffer.from(b).toString('hex');

function decodeAll(b: Uint8Array): { out: DecodedFrame[]; dec: LinkDecoder } {
  const out: DecodedFrame[] = [];
  const dec = new LinkDecoder((f) => out.push(f));
  dec.push(b);
  return { out, dec };
}

describe('CRC-16/CCITT-FALSE', () => {
  it('has the catalogue check value 0x29B1 for "123456789"', () => {
    expect(crc16(new TextEncoder().encode('123456789'))).toBe(0x29b1);
    expect(CRC16_CHECK).toBe(0x29b1);
    const v = vectors.find((x) => x.kind === 'crc')!;
    expect(v.value).toBe(0x29b1);
  });
});

describe('shared link vectors (also read by arduino/tests)', () => {
  it('has every message type', () => {
    const types = new Set(vectors.filter((v) => v.kind === 'msg').map((v) => v.type));
    for (const t of Object.values(MsgType)) expect(types.has(t)).toBe(true);
  });

  for (const v of vectors.filter((x) => x.kind === 'cobs')) {
    it(`COBS ${v.name}`, () => {
      expect(hex(cobsEncode(bytes(v.raw!)))).toBe(v.frame);
      expect(hex(cobsDecode(bytes(v.frame!))!)).toBe(v.raw);
    });
  }

  for (const v of vectors.filter((x) => x.kind === 'msg')) {
    it(`message ${v.name} decodes to its fields and re-encodes byte for byte`, () => {
      const { out, dec } = decodeAll(bytes(v.frame!));
      expect(dec.errors).toBe(0);
      expect(out).toHaveLength(1);
      const { seq, msg } = out[0]!;
      expect(seq).toBe(v.seq);
      expect(msg.type).toBe(v.type);
      expect(messageFields(msg)).toEqual(v.fields);
      expect(hex(encodePayload(msg))).toBe(v.payload);
      expect(hex(encodeFrame(msg, seq))).toBe(v.frame);
    });
  }

  for (const v of vectors.filter((x) => x.kind === 'reject')) {
    it(`rejects ${v.name} (${v.reason}) and still decodes the next frame`, () => {
      const { out, dec } = decodeAll(bytes(v.frame!));
      expect(out.map((f) => f.msg.type)).toEqual([MsgType.STOP]);
      const s = dec.stats;
      const counted = { crc: s.crcErrors, message: s.badMessages, cobs: s.cobsErrors, oversize: s.oversize }[v.reason as 'crc'];
      expect(counted).toBe(1);
      expect(dec.errors).toBe(1);
      expect(dec.lastError).not.toBe('');
    });
  }
});

describe('shared link vectors against the firmware in WebAssembly (its C++ codec, not the TypeScript one)', () => {
  const board = (): Promise<FirmwareBoard> =>
    FirmwareBoard.create({ wheelRadiusUm: 35000, wheelBaseUm: 200000, stepsPerRev: 200, microsteps: 16, maxWheelSpeedMmS: 300, maxWheelAccelMmS2: 500, ldsTargetRpm: 300 });

  it('CRC and COBS vectors', async () => {
    const fw = await board();
    const crc = vectors.filter((v) => v.kind === 'crc');
    expect(crc.length).toBe(1);
    for (const v of crc) expect(fw.crc16(bytes(v.raw!))).toBe(v.value);
    const cobs = vectors.filter((v) => v.kind === 'cobs');
    expect(cobs.length).toBeGreaterThanOrEqual(5);
    for (const v of cobs) {
      expect(hex(fw.cobsEncode(bytes(v.raw!))), v.name).toBe(v.frame);
      expect(hex(fw.cobsDecode(bytes(v.frame!))!), v.name).toBe(v.raw);
    }
  });

  it('message vectors decode to their fields and re-encode byte for byte', async () => {
    const fw = await board();
    const msgs = vectors.filter((v) => v.kind === 'msg');
    expect(msgs.length).toBeGreaterThanOrEqual(9);
    for (const v of msgs) {
      const d = fw.linkDecode(bytes(v.frame!));
      expect(d.decoded, v.name).toBe(1);
      expect(d.type, v.name).toBe(v.type);
      expect(d.seq, v.name).toBe(v.seq);
      expect(d.fields.slice(0, v.fields!.length), v.name).toEqual(v.fields);
      const lds = d.lds.length > 0 ? d.lds : undefined;
      expect(hex(fw.linkEncode(v.type!, v.seq!, v.fields!, lds)!), v.name).toBe(v.frame);
    }
  });

  it('reject vectors are counted by kind and the next frame still decodes', async () => {
    const fw = await board();
    const rejects = vectors.filter((v) => v.kind === 'reject');
    expect(rejects.length).toBeGreaterThanOrEqual(5);
    for (const v of rejects) {
      const d = fw.linkDecode(bytes(v.frame!));
      expect(d.decoded, v.name).toBe(1);
      expect(d.type, v.name).toBe(MsgType.STOP);
      const kind = v.reason === 'crc' ? 'crc' : v.reason === 'message' ? 'message' : v.reason === 'cobs' ? 'cobs' : 'oversize';
      expect(d.errors[kind], v.name).toBe(1);
      expect(d.errors.cobs + d.errors.crc + d.errors.oversize + d.errors.message, v.name).toBe(1);
    }
  });

  it('refuses fields that do not fit', async () => {
    const fw = await board();
    expect(fw.linkEncode(MsgType.DRIVE, 0, [70000, 0, 0, 0])).toBeNull();
    expect(fw.linkEncode(MsgType.DRIVE, 0, [1, 0, 0, 70000])).toBeNull();
  });
});

describe('link codec', () => {
  it('refuses fields that do not fit instead of wrapping them', () => {
    expect(() => encodePayload({ type: MsgType.DRIVE, driveSeq: 70000, leftUmS: 0, rightUmS: 0, cmdAgeMs: 0 })).toThrow(/driveSeq/);
    expect(() => encodePayload({ type: MsgType.LDS, deviceTimeUs: 0, frames: new Uint8Array(23) })).toThrow(/XV-11/);
    expect(decodePayload(0x55, new Uint8Array(0))).toMatch(/unknown message type 0x55/);
  });

  const hello = (uptimeMs: number): LinkMessage => ({ type: MsgType.HELLO, fwMajor: 1, fwMinor: 1, fwPatch: 0, protocol: 2, wheelRadiusUm: 35000, wheelBaseUm: 200000, stepsPerRev: 200, microsteps: 16, maxWheelSpeedMmS: 300, maxWheelAccelMmS2: 500, ldsTargetRpm: 300, stopDecelMmS2: 4000, uptimeMs, resetCause: 2 });
  const odom: LinkMessage = { type: MsgType.ODOM, deviceTimeUs: 0, leftSteps: 0, rightSteps: 0 };

  it('a device reboot is not a loss: 40000, then the new boot HELLO (seq 0) restarts the count', () => {
    const got: boolean[] = [];
    const dec = new LinkDecoder((f) => got.push(f.newBoot === true));
    dec.push(encodeFrame(hello(100_000), 39_990));
    dec.push(encodeFrame(odom, 39_995)); // 4 lost
    dec.push(encodeFrame(odom, 40_000)); // 4 more
    expect(dec.stats.lost).toBe(8);
    dec.push(encodeFrame(hello(0), 0)); // the boot HELLO of the reset device
    dec.push(encodeFrame(odom, 1));
    dec.push(encodeFrame(odom, 3)); // 1 lost in the new boot
    expect(dec.stats.lost).toBe(1);
    expect(dec.stats.reboots).toBe(1);
    expect(got).toEqual([false, false, false, true, false, false]);
  });

  it('a reboot whose HELLO was lost is put right by its next HELLO (uptime went back)', () => {
    const dec = new LinkDecoder(() => {});
    dec.push(encodeFrame(hello(500_000), 39_999));
    dec.push(encodeFrame(odom, 40_000));
    dec.push(encodeFrame(odom, 1)); // the boot HELLO (seq 0) was lost: looks like 25 536 lost
    expect(dec.stats.lost).toBe(25_536);
    dec.push(encodeFrame(hello(1000), 50));
    expect(dec.stats.lost).toBe(0);
    expect(dec.stats.reboots).toBe(1);
    // An ordinary HELLO of the same boot (uptime went on) changes nothing.
    dec.push(encodeFrame(odom, 52));
    dec.push(encodeFrame(hello(2000), 53));
    expect(dec.stats.lost).toBe(1);
    expect(dec.stats.reboots).toBe(1);
  });

  it('counts lost messages from sequence gaps', () => {
    const f = (seq: number): Uint8Array => encodeFrame({ type: MsgType.HEARTBEAT, token: seq }, seq);
    const { out, dec } = decodeAll(Uint8Array.from([...f(65534), ...f(65535), ...f(2), ...f(3)]));
    expect(out).toHaveLength(4);
    expect(dec.stats.lost).toBe(2); // 0 and 1 went missing across the wrap
  });

  const msgFrames = vectors.filter((v) => v.kind === 'msg').map((v) => bytes(v.frame!));

  it('fuzz: garbage, truncation, bit flips and oversize frames never throw, stay bounded, resync within one frame', () => {
    fc.assert(
      fc.property(
        fc.array(
          fc.record({
            garbage: fc.uint8Array({ maxLength: 400 }),
            pick: fc.nat(),
            cut: fc.integer({ min: 0, max: 400 }),
            flip: fc.integer({ min: -1, max: 2000 }),
          }),
          { maxLength: 20 },
        ),
        fc.array(fc.integer({ min: 1, max: 100 }), { minLength: 1, maxLength: 5 }),
        (parts, chunks) => {
          const stream: number[] = [];
          for (const p of parts) {
            stream.push(...p.garbage);
            const f = msgFrames[p.pick % msgFrames.length]!.slice();
            if (p.flip >= 0 && p.flip < f.length * 8) f[p.flip >> 3]! ^= 1 << (p.flip & 7);
            stream.push(...f.subarray(0, Math.min(f.length, p.cut)));
          }
          // Any prefix, then two good frames and no extra delimiter: garbage can swallow at
          // most the first (it has no 0x00 to end on), the second must come out.
          const first = encodeFrame({ type: MsgType.HEARTBEAT, token: 1 }, 1);
          const good = encodeFrame({ type: MsgType.HEARTBEAT, token: 0xc0ffee }, 2);
          const all = Uint8Array.from([...stream, ...first, ...good]);
          const got: DecodedFrame[] = [];
          const dec = new LinkDecoder((x) => got.push(x));
          let o = 0;
          let k = 0;
          while (o < all.length) {
            const n = chunks[k++ % chunks.length]!;
            dec.push(all.subarray(o, o + n));
            o += n;
          }
          const last = got.at(-1)!;
          expect(last.msg).toEqual({ type: MsgType.HEARTBEAT, token: 0xc0ffee });
          // Memory: the decoder's only buffer is fixed at one maximum frame.
          expect((dec as unknown as { buf: Uint8Array }).buf.length).toBe(MAX_ENCODED_FRAME);
        },
      ),
      { numRuns: 200 },
    );
  });
});
