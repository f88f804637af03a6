import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Rng } from '../../src/core/rng.js';
import { beamTime, type Scan } from '../../src/core/types.js';
import {
  encodeFrame,
  encodeRevolution,
  isValidFrame,
  parseFrame,
  RevolutionAssembler,
  Xv11Decoder,
  xv11Checksum,
  type Revolution,
} from '../../src/serial/xv11/index.js';

/** The checksum as the XV-11 protocol defines it, written out independently of the decoder. */
function checksumByHand(bytes: number[]): number {
  let c = 0;
  for (let i = 0; i < 10; i++) c = (c << 1) + (bytes[2 * i]! + 256 * bytes[2 * i + 1]!);
  return ((c & 0x7fff) + (c >> 15)) & 0x7fff;
}

function scanOf(ranges: (number | null)[], angleMin = 0): Scan {
  return {
    stamp: 0,
    angleMin,
    angleIncrement: (2 * Math.PI) / 360,
    rangeMin: 0.15,
    rangeMax: 6,
    ranges: Float32Array.from(ranges.map((r) => (r === null ? NaN : r))),
  };
}

/** The range of the beam pointing at robot angle `deg` [°] (any layout: beam i at angleMin + i·increment). */
function rangeAt(scan: Scan, deg: number): number {
  return scan.ranges[beamAt(scan, deg)]!;
}

function beamAt(scan: Scan, deg: number): number {
  const n = scan.ranges.length;
  const i = Math.round(((deg * Math.PI) / 180 - scan.angleMin) / scan.angleIncrement);
  return ((i % n) + n) % n;
}

function decodeAll(bytes: Uint8Array, chunks: number[] = [bytes.length], opts = {}): { revs: Revolution[]; dec: Xv11Decoder } {
  const revs: Revolution[] = [];
  let t = 0;
  const asm = new RevolutionAssembler((r) => revs.push({ ...r, scan: { ...r.scan, ranges: r.scan.ranges.slice() } }), opts);
  const dec = new Xv11Decoder((f) => asm.push(f, (t += 0.002)));
  let o = 0;
  let k = 0;
  while (o < bytes.length) {
    const n = Math.max(1, chunks[k++ % chunks.length]!);
    dec.push(bytes.subarray(o, o + n));
    o += n;
  }
  asm.flush();
  return { revs, dec };
}

describe('XV-11 frame', () => {
  it('encodes the documented layout and checksum', () => {
    const f = encodeFrame(5, 300, [{ distanceMm: 1234, strength: 0x0102 }, { distanceMm: NaN }, { distanceMm: 5000, strengthWarning: true }, { distanceMm: 0x3fff }]);
    expect(f.length).toBe(22);
    expect(f[0]).toBe(0xfa);
    expect(f[1]).toBe(0xa5);
    expect(f[2]! | (f[3]! << 8)).toBe(300 * 64);
    expect([f[4], f[5], f[6], f[7]]).toEqual([1234 & 0xff, 1234 >> 8, 0x02, 0x01]);
    expect(f[9]! & 0x80).toBe(0x80);
    expect(f[13]! & 0x40).toBe(0x40);
    expect(f[16]! | ((f[17]! & 0x3f) << 8)).toBe(0x3fff);
    expect(f[20]! | (f[21]! << 8)).toBe(checksumByHand([...f]));
    expect(isValidFrame(f)).toBe(true);
    const p = parseFrame(f);
    expect(p.index).toBe(5);
    expect(p.rpm).toBe(300);
    expect(p.readings[0]).toEqual({ distanceMm: 1234, invalid: false, strengthWarning: false, strength: 0x0102 });
    expect(p.readings[1]!.invalid).toBe(true);
    expect(p.readings[2]!.strengthWarning).toBe(true);
  });

  it('checksum catches every single bit flip in the first 20 bytes', () => {
    const f = encodeFrame(0, 298.7, [{ distanceMm: 10 }, { distanceMm: 2000 }, { distanceMm: 3000 }, { distanceMm: 4000 }]);
    const ref = xv11Checksum(f);
    for (let bit = 0; bit < 160; bit++) {
      const g = f.slice();
      g[bit >> 3]! ^= 1 << (bit & 7);
      expect(xv11Checksum(g)).not.toBe(ref);
    }
  });
});

describe('XV-11 revolution', () => {
  const ranges = Array.from({ length: 360 }, (_, i) => (i % 17 === 0 ? null : 0.5 + i / 100));

  it('round-trips a scan, clockwise by default, with NaN for invalid', () => {
    const bytes = encodeRevolution(scanOf(ranges), 300);
    const { revs, dec } = decodeAll(bytes);
    expect(dec.stats).toMatchObject({ packets: 90, checksumErrors: 0, skippedBytes: 0 });
    expect(revs).toHaveLength(1);
    const r = revs[0]!;
    expect(r.rpm).toBeCloseTo(300, 6);
    expect(r.frames).toBe(90);
    expect(r.invalidReadings).toBe(ranges.filter((x) => x === null).length);
    for (let i = 0; i < 360; i++) {
      const want = ranges[i];
      if (want === null) expect(rangeAt(r.scan, i)).toBeNaN();
      else expect(rangeAt(r.scan, i)).toBeCloseTo(want!, 3);
    }
  });

  it('maps sensor degrees clockwise to CCW beams, and the other way when configured', () => {
    // A frame 0 only: degree d of the sensor is at −d° when turning clockwise, +d° else.
    const f = encodeFrame(0, 300, [{ distanceMm: 1000 }, { distanceMm: 2000 }, { distanceMm: 3000 }, { distanceMm: 4000 }]);
    const cw = decodeAll(f, [22], { minFrames: 1 }).revs[0]!.scan;
    expect([0, -1, -2, -3].map((d) => rangeAt(cw, d))).toEqual([1, 2, 3, 4]);
    const ccw = decodeAll(f, [22], { minFrames: 1, direction: 'ccw' }).revs[0]!.scan;
    expect([0, 1, 2, 3].map((d) => rangeAt(ccw, d))).toEqual([1, 2, 3, 4]);
  });

  it('applies the mounting yaw: degree 0 points at mountYaw', () => {
    const bytes = encodeRevolution(scanOf(ranges, Math.PI / 2), 300, { mountYaw: Math.PI / 2 });
    for (const direction of ['cw', 'ccw'] as const) {
      const { revs } = decodeAll(bytes, [22], { mountYaw: Math.PI / 2, direction });
      // Beam 0 is the degree measured last (359, at mountYaw + 1°) clockwise, degree 0 counter-clockwise.
      expect(revs[0]!.scan.angleMin).toBeCloseTo(Math.PI / 2 + (direction === 'cw' ? Math.PI / 180 : 0), 9);
    }
    const { revs } = decodeAll(bytes, [22], { mountYaw: Math.PI / 2 });
    expect(rangeAt(revs[0]!.scan, 90 + 10)).toBeCloseTo(ranges[10]!, 3);
  });

  it('times the beams from the frames: the order the head swept them, stamped at the last degree', () => {
    // decodeAll stamps frame f at 0.002·(f + 1) s: 2 ms a frame, 0.5 ms a degree.
    const bytes = encodeRevolution(scanOf(ranges), 300);
    for (const direction of ['cw', 'ccw'] as const) {
      const s = decodeAll(bytes, [22], { direction }).revs[0]!.scan;
      expect(s.stamp).toBeCloseTo(0.002 * 90, 9);
      expect(s.timeIncrement).toBeCloseTo(direction === 'cw' ? -0.0005 : 0.0005, 9);
      expect(s.scanTime).toBeCloseTo(0.2, 9); // 300 rpm as reported
      // Degree 3 closes frame 0, degree 359 the turn; a clockwise head sweeps the robot's angles downwards.
      const sign = direction === 'cw' ? -1 : 1;
      expect(beamTime(s, beamAt(s, sign * 3))).toBeCloseTo(0.002, 9);
      expect(beamTime(s, beamAt(s, sign * 359))).toBeCloseTo(0.18, 9);
      expect(beamTime(s, beamAt(s, sign * 183))).toBeCloseTo(0.002 * 46, 9);
    }
  });

  it('fits the timing through the link batching, and calls a turn that arrived at once instantaneous', () => {
    const bytes = encodeRevolution(scanOf(ranges), 300);
    const asm = (stampOf: (f: number) => number): Scan => {
      let out: Scan | null = null;
      const a = new RevolutionAssembler((r) => (out = r.scan));
      for (let f = 0; f < 90; f++) a.push(bytes.subarray(22 * f, 22 * f + 22), stampOf(f));
      return out!;
    };
    // Three frames a message (docs/link-protocol.md): each batch stamped when its last frame is in.
    const period = 0.2 / 90;
    const batched = asm((f) => 5 + (3 * Math.floor(f / 3) + 2) * period);
    expect(batched.timeIncrement! / (-period / 4)).toBeCloseTo(1, 2);
    expect(Math.abs(batched.stamp - (5 + 89 * period))).toBeLessThan(period * 1.5);
    const atOnce = asm(() => 7);
    expect(atOnce.timeIncrement).toBe(0);
    expect(atOnce.stamp).toBe(7);
    expect(atOnce.scanTime).toBeCloseTo(0.2, 9);
  });

  it('fills missing frames with NaN and splits turns on the index wrap', () => {
    const a = encodeRevolution(scanOf(ranges), 300);
    const b = encodeRevolution(scanOf(ranges), 310);
    // Drop frames 40..49 of the first turn and the last frame (89) of it too.
    const cut = new Uint8Array([...a.subarray(0, 40 * 22), ...a.subarray(50 * 22, 89 * 22), ...b]);
    const { revs } = decodeAll(cut);
    expect(revs).toHaveLength(2);
    expect(revs[0]!.frames).toBe(79);
    expect(revs[1]!.rpm).toBeCloseTo(310, 6);
    // Sensor degrees 160..199 were lost: clockwise they are at −160°..−199°.
    for (let d = 160; d <= 199; d++) expect(rangeAt(revs[0]!.scan, -d)).toBeNaN();
    expect(rangeAt(revs[0]!.scan, -159)).toBeCloseTo(ranges[360 - 159]!, 3);
  });
});

describe('XV-11 streaming decoder', () => {
  const rng = new Rng(7);
  const turn = encodeRevolution(scanOf(Array.from({ length: 360 }, () => 1 + rng.uniform(0, 4))), 300);

  it('gives the same frames for any chunking', () => {
    const ref = decodeAll(turn).revs[0]!.scan.ranges;
    fc.assert(
      fc.property(fc.array(fc.integer({ min: 1, max: 64 }), { minLength: 1, maxLength: 20 }), (chunks) => {
        const { revs, dec } = decodeAll(turn, chunks);
        expect(dec.stats.packets).toBe(90);
        expect(Array.from(revs[0]!.scan.ranges)).toEqual(Array.from(ref));
      }),
      { numRuns: 50 },
    );
  });

  it('fuzz: garbage, truncation and bit flips never throw, keep the byte accounting and resync within one frame', () => {
    fc.assert(
      fc.property(
        fc.array(
          fc.record({
            garbage: fc.uint8Array({ maxLength: 60 }),
            frame: fc.integer({ min: 0, max: 89 }),
            cut: fc.integer({ min: 0, max: 30 }),
            flip: fc.integer({ min: -1, max: 175 }),
          }),
          { maxLength: 30 },
        ),
        fc.array(fc.integer({ min: 1, max: 50 }), { minLength: 1, maxLength: 5 }),
        (parts, chunks) => {
          const bytes: number[] = [];
          for (const p of parts) {
            bytes.push(...p.garbage);
            const f = turn.slice(p.frame * 22, p.frame * 22 + 22);
            if (p.flip >= 0) f[p.flip >> 3]! ^= 1 << (p.flip & 7);
            bytes.push(...(p.cut < 22 ? f.subarray(0, p.cut) : f));
          }
          // Then two clean frames: at least the second must decode whatever came before,
          // because a corrupt prefix can swallow at most 21 bytes of the first.
          const tail = [...turn.subarray(0, 44)];
          const all = Uint8Array.from([...bytes, ...tail]);
          const seen: number[] = [];
          const dec = new Xv11Decoder((f) => seen.push(f[1]!));
          let o = 0;
          let k = 0;
          while (o < all.length) {
            const n = chunks[k++ % chunks.length]!;
            dec.push(all.subarray(o, o + n));
            o += n;
          }
          expect(dec.pendingBytes).toBeLessThan(22);
          // Memory: the decoder's only buffer is one frame, whatever it was fed.
          expect((dec as unknown as { buf: Uint8Array }).buf.length).toBe(22);
          expect(dec.stats.packets * 22 + dec.stats.skippedBytes + dec.pendingBytes).toBe(all.length);
          expect(seen.at(-1)).toBe(0xa1);
        },
      ),
      { numRuns: 200 },
    );
  });

  it('counts checksum failures and skipped bytes on a corrupted stream', () => {
    const bad = turn.slice(0, 66);
    bad[30]! ^= 0x10; // corrupt the second frame
    const all = Uint8Array.from([1, 2, 3, ...bad]);
    const dec = new Xv11Decoder(() => {});
    dec.push(all);
    expect(dec.stats).toMatchObject({ packets: 2, checksumErrors: 1, skippedBytes: 3 + 22 });
  });
});
