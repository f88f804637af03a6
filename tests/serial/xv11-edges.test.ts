/**
 * The XV-11 decoder at its edges (issue 17's survivors): which frames are valid and where in a
 * buffer, what the stream decoder counts, the ranges and indices the encoder takes, how turns
 * are split, timed and counted, and the summary `rumbo lds decode` prints.
 */
import { describe, expect, it } from 'vitest';
import type { Scan } from '../../src/core/types.js';
import {
  beamToSensorDegree,
  decodeCapture,
  encodeFrame,
  encodeRevolution,
  isValidFrame,
  parseFrame,
  RevolutionAssembler,
  Xv11Decoder,
  type Revolution,
  type RevolutionOptions,
} from '../../src/serial/xv11/index.js';

/** The checksum as the XV-11 protocol defines it, written out independently of the decoder. */
function checksumByHand(b: ArrayLike<number>, o = 0): number {
  let c = 0;
  for (let i = 0; i < 10; i++) c = (c << 1) + (b[o + 2 * i]! + 256 * b[o + 2 * i + 1]!);
  return ((c & 0x7fff) + (c >> 15)) & 0x7fff;
}

/** A frame with bytes set by hand (any index byte, any reading byte) and a correct checksum. */
function rawFrame(indexByte: number, speed: number, readings: [number, number, number, number][]): Uint8Array {
  const f = new Uint8Array(22);
  f[0] = 0xfa;
  f[1] = indexByte;
  f[2] = speed & 0xff;
  f[3] = speed >> 8;
  readings.forEach((r, k) => f.set(r, 4 + 4 * k));
  const c = checksumByHand(f);
  f[20] = c & 0xff;
  f[21] = c >> 8;
  return f;
}

const mm = (d: number): { distanceMm: number }[] => [{ distanceMm: d }, { distanceMm: d }, { distanceMm: d }, { distanceMm: d }];

function scan360(ranges: number[], rangeMin = 0.15, rangeMax = 6): Scan {
  return { stamp: 0, angleMin: 0, angleIncrement: (2 * Math.PI) / 360, rangeMin, rangeMax, ranges: Float32Array.from(ranges) };
}

/** Pushes frames (index, rpm, distance) stamped as given; returns the turns it emitted. */
function assemble(frames: { index: number; rpm?: number; d?: number; stamp: number }[], opts: Partial<RevolutionOptions> = {}): { revs: Revolution[]; asm: RevolutionAssembler } {
  const revs: Revolution[] = [];
  const asm = new RevolutionAssembler((r) => revs.push({ ...r, scan: { ...r.scan, ranges: r.scan.ranges.slice() } }), opts);
  for (const f of frames) asm.push(encodeFrame(f.index, f.rpm ?? 300, mm(f.d ?? 1000)), f.stamp);
  asm.flush();
  return { revs, asm };
}

const range = (a: number, b: number): number[] => Array.from({ length: b - a + 1 }, (_, i) => a + i);

describe('XV-11 frame validity', () => {
  const good = encodeFrame(7, 300, mm(1234));

  it('is a start byte, an index 0xA0..0xF9 and the checksum, at any offset of a long enough buffer', () => {
    expect(isValidFrame(good)).toBe(true);
    expect(isValidFrame(good.subarray(0, 21))).toBe(false);
    const buf = new Uint8Array(23);
    buf.set(good, 1);
    expect(isValidFrame(buf, 1)).toBe(true);
    expect(isValidFrame(buf, 2)).toBe(false); // 21 bytes left
    const notStart = good.slice();
    notStart[0] = 0xfb;
    expect(isValidFrame(notStart)).toBe(false);
    const badSum = good.slice();
    badSum[20]! ^= 1;
    expect(isValidFrame(badSum)).toBe(false);
    const r: [number, number, number, number] = [0xe8, 0x03, 200, 0];
    expect(isValidFrame(rawFrame(0xa0, 19200, [r, r, r, r]))).toBe(true);
    expect(isValidFrame(rawFrame(0xf9, 19200, [r, r, r, r]))).toBe(true);
    expect(isValidFrame(rawFrame(0x9f, 19200, [r, r, r, r]))).toBe(false);
    expect(isValidFrame(rawFrame(0xfa, 19200, [r, r, r, r]))).toBe(false);
  });

  it('a frame cut by one byte is not valid even when the missing byte would be 0; nor one with a wrong start byte and a matching checksum', () => {
    // A frame whose checksum's high byte is 0: cut after byte 20, it would read as whole.
    let f = encodeFrame(0, 300, mm(0));
    for (let d = 1; f[21] !== 0; d++) f = encodeFrame(0, 300, mm(d));
    expect(isValidFrame(f)).toBe(true);
    expect(isValidFrame(f.subarray(0, 21))).toBe(false);
    const buf = new Uint8Array(22);
    buf.set(f.subarray(0, 21), 1);
    expect(isValidFrame(buf, 1)).toBe(false);
    const r: [number, number, number, number] = [0xe8, 0x03, 200, 0];
    const wrongStart = rawFrame(0xa0, 19200, [r, r, r, r]);
    wrongStart[0] = 0xfb;
    const c = checksumByHand(wrongStart);
    [wrongStart[20], wrongStart[21]] = [c & 0xff, c >> 8];
    expect(isValidFrame(wrongStart)).toBe(false);
  });

  it('parses four readings and the speed of a frame inside a buffer', () => {
    const buf = new Uint8Array(30).fill(0x55);
    encodeFrame(12, 301.5, mm(2500), buf, 3);
    const p = parseFrame(buf, 3);
    expect(p.index).toBe(12);
    expect(p.rpm).toBe(301.5);
    expect(p.readings).toHaveLength(4);
    expect(p.readings.map((x) => x.distanceMm)).toEqual([2500, 2500, 2500, 2500]);
  });
});

describe('XV-11 encoder limits', () => {
  it('takes indices 0..89 only, and says which it refused', () => {
    expect(() => encodeFrame(0, 300, mm(1))).not.toThrow();
    expect(() => encodeFrame(89, 300, mm(1))).not.toThrow();
    expect(() => encodeFrame(90, 300, mm(1))).toThrow(new RangeError('xv11 frame index 90 not in 0..89'));
    expect(() => encodeFrame(-1, 300, mm(1))).toThrow(/index -1 not in 0\.\.89/);
  });

  it('writes exactly 22 bytes into a larger buffer', () => {
    const buf = new Uint8Array(30).fill(0x77);
    encodeFrame(3, 300, mm(1000), buf, 4);
    expect([...buf.subarray(0, 4), ...buf.subarray(26)]).toEqual(Array(8).fill(0x77));
    expect(isValidFrame(buf, 4)).toBe(true);
  });

  it('distances 0..16383 mm are readings, 16384 and negative ones are "no return"', () => {
    const p = parseFrame(encodeFrame(0, 300, [{ distanceMm: 0 }, { distanceMm: 16383 }, { distanceMm: 16384 }, { distanceMm: -1 }]));
    expect(p.readings.map((r) => r.invalid)).toEqual([false, false, true, true]);
    expect(p.readings[0]!.distanceMm).toBe(0);
    expect(p.readings[1]!.distanceMm).toBe(16383);
  });

  it("a scan's ranges outside [rangeMin, rangeMax] or not finite go out as no return, the limits themselves as readings", () => {
    const ranges = Array(360).fill(1);
    // Degrees 0..3 clockwise are beams 0, 359, 358, 357.
    [ranges[0], ranges[359], ranges[358], ranges[357]] = [0.25, 4, 0.2, 4.5];
    [ranges[356], ranges[355], ranges[354], ranges[353]] = [Infinity, 1, 1, 1];
    const bytes = encodeRevolution(scan360(ranges, 0.25, 4), 300);
    expect(parseFrame(bytes, 0).readings.map((r) => (r.invalid ? null : r.distanceMm))).toEqual([250, 4000, null, null]);
    expect(parseFrame(bytes, 22).readings[0]!.invalid).toBe(true);
  });

  it('counter-clockwise, sensor degree d is the beam at +d°', () => {
    const ranges = range(0, 359).map((i) => 0.5 + i / 100);
    const ccw = encodeRevolution(scan360(ranges), 300, { direction: 'ccw' });
    expect(parseFrame(ccw, 0).readings.map((r) => r.distanceMm)).toEqual([500, 510, 520, 530]);
    const cw = encodeRevolution(scan360(ranges), 300);
    expect(parseFrame(cw, 0).readings.map((r) => r.distanceMm)).toEqual([500, 4090, 4080, 4070]);
  });
});

describe('XV-11 stream decoder counts', () => {
  const frame = encodeFrame(4, 300, mm(1500));

  it('a start byte followed by something that is no index is skipped, not a checksum error', () => {
    for (const second of [0x00, 0x9f, 0xfa]) {
      const seen: number[] = [];
      const dec = new Xv11Decoder((f) => seen.push(f[1]!));
      dec.push(Uint8Array.from([0xfa, second, ...frame]));
      expect(seen).toEqual([0xa4]);
      expect(dec.stats).toEqual({ packets: 1, checksumErrors: 0, skippedBytes: 2, bytesIn: 24 });
    }
  });

  it('counts every byte in, and reset() drops a partial frame as skipped', () => {
    const seen: number[] = [];
    const dec = new Xv11Decoder((f) => seen.push(f[1]!));
    dec.push(frame.subarray(0, 10));
    dec.push(frame.subarray(0, 5));
    expect(dec.stats.bytesIn).toBe(15);
    dec.reset();
    expect(dec.pendingBytes).toBe(0);
    expect(dec.stats.skippedBytes).toBe(15);
    dec.push(frame);
    expect(seen).toEqual([0xa4]);
    expect(dec.stats).toEqual({ packets: 1, checksumErrors: 0, skippedBytes: 15, bytesIn: 37 });
  });
});

describe('XV-11 turns', () => {
  it('beam ↔ sensor degree: clockwise reversed, counter-clockwise the same', () => {
    expect([0, 1, 359].map((b) => beamToSensorDegree(b, 'cw'))).toEqual([359, 358, 0]);
    expect([0, 1, 359].map((b) => beamToSensorDegree(b, 'ccw'))).toEqual([0, 1, 359]);
  });

  it('a repeated index starts a new turn; fragments are counted as dropped and leave nothing behind', () => {
    const stamps = (ix: number[], t0: number): { index: number; stamp: number; d?: number }[] => ix.map((index, k) => ({ index, stamp: t0 + 0.002 * k }));
    const frames = [
      ...stamps(range(0, 50), 0),
      ...stamps(range(50, 60), 1), // 50 again: the first turn ends at 50; this one is an 11-frame fragment
      ...stamps(range(0, 9), 2).map((f) => ({ ...f, d: 3000 })), // another fragment: 10 frames
      ...stamps(range(5, 89), 3), // a turn without frames 0..4
    ];
    const { revs, asm } = assemble(frames);
    expect(revs.map((r) => r.frames)).toEqual([51, 85]);
    expect(asm.stats.droppedRevolutions).toBe(2);
    // The fragment's degrees 0..19 are not in the last turn (clockwise: beams 359..340).
    const last = revs[1]!.scan.ranges;
    expect(range(340, 359).every((b) => Number.isNaN(last[b]!))).toBe(true);
    expect(last[339]).toBeCloseTo(1, 6);
    expect(revs[1]!.firstStamp).toBe(3);
  });

  it('whole turns flush on their last frame: a flush at the end drops nothing', () => {
    const frames = [...range(0, 89), ...range(0, 89)].map((index, k) => ({ index, stamp: 0.002 * k }));
    const { revs, asm } = assemble(frames);
    expect(revs).toHaveLength(2);
    expect(asm.stats).toMatchObject({ revolutions: 2, droppedRevolutions: 0, readings: 720, invalidReadings: 0 });
    expect(revs.map((r) => r.firstStamp)).toEqual([0, 0.18]);
  });

  it('readings at rangeMin and rangeMax are kept, one millimetre outside and flagged ones are not', () => {
    const f = (r: [number, number, number, number][]) => rawFrame(0xa0, 19200, r);
    const asmOf = (frame: Uint8Array): Revolution => {
      let out: Revolution | null = null;
      const a = new RevolutionAssembler((r) => (out = r), { minFrames: 1, direction: 'ccw' });
      a.push(frame, 1);
      a.flush();
      return out!;
    };
    // 150 mm and 6000 mm (the defaults' limits), 149 and 6001 mm.
    const lim = asmOf(f([[150, 0, 9, 0], [0x70, 0x17, 9, 0], [149, 0, 9, 0], [0x71, 0x17, 9, 0]]));
    expect(Array.from(lim.scan.ranges.subarray(0, 4))).toEqual([Math.fround(0.15), 6, NaN, NaN]);
    expect([lim.readings, lim.invalidReadings]).toEqual([2, 2]);
    // 1000 mm with the invalid flag set: not a reading, whatever its distance says.
    const flagged = asmOf(f([[0xe8, 0x83, 9, 0], [0xe8, 0x03, 9, 0], [0xe8, 0x03, 9, 0], [0xe8, 0x03, 9, 0]]));
    expect(flagged.scan.ranges[0]).toBeNaN();
    expect(flagged.scan.ranges[1]).toBeCloseTo(1, 6);
  });

  it('timing: a frame alone is instantaneous, frames slower than their speed are capped at it, a sensor at 0 rpm is timed by its frames', () => {
    const one = assemble([{ index: 5, stamp: 3 }], { minFrames: 1 }).revs[0]!.scan;
    expect(one.stamp).toBe(3);
    expect(one.timeIncrement).toBe(0);
    // 10 ms a frame while the sensor says 300 rpm (2.2 ms a frame): a stalled link, not the
    // sensor's timing. The turn is timed at the reported speed.
    const slow = assemble(range(0, 89).map((index) => ({ index, stamp: 0.01 * index }))).revs[0]!.scan;
    expect(slow.timeIncrement! / (-0.2 / 360)).toBeCloseTo(1, 9);
    expect(slow.stamp).toBeCloseTo(0.445 - 44.5 * (0.2 / 90) + 89 * (0.2 / 90), 9);
    // 1.4× the nominal time a frame is still the sensor's.
    const late = assemble(range(0, 89).map((index) => ({ index, stamp: 1.4 * (0.2 / 90) * index }))).revs[0]!.scan;
    expect(late.timeIncrement! / (-1.4 * (0.2 / 360))).toBeCloseTo(1, 9);
    // Reported 0 rpm (a sensor that does not say its speed): no cap, the scan time from the frames.
    const still = assemble(range(0, 89).map((index) => ({ index, rpm: 0, stamp: 0.002 * index }))).revs[0]!.scan;
    expect(still.timeIncrement).toBeCloseTo(-0.0005, 12);
    expect(still.scanTime).toBeCloseTo(0.18, 12);
    // Stamps that do not rise with the index (0, 1, 0 s for frames 0, 1, 2): measured together,
    // stamped at the last arrival.
    const flat = assemble([{ index: 0, stamp: 1 }, { index: 1, stamp: 0 }, { index: 2, stamp: 1 }], { minFrames: 3 }).revs[0]!.scan;
    expect(flat.timeIncrement).toBe(0);
    expect(flat.stamp).toBe(1);
  });
});

describe('rumbo lds decode summary', () => {
  const turn = (rpm: number): Uint8Array => encodeRevolution(scan360(Array(360).fill(2)), rpm);
  const cat = (...parts: Uint8Array[]): Uint8Array => Uint8Array.from(parts.flatMap((p) => [...p]));

  it('the median speed: the middle turn of an odd count, the mean of the middle two of an even one', () => {
    expect(decodeCapture(cat(turn(320), turn(300), turn(310))).rpmMedian).toBeCloseTo(310, 9);
    expect(decodeCapture(cat(turn(330), turn(300), turn(310), turn(290))).rpmMedian).toBeCloseTo(305, 9);
    expect(decodeCapture(cat(turn(300), turn(311))).json.rpmMedian).toBe(305.5);
    expect(decodeCapture(new Uint8Array(0)).json.rpmMedian).toBeNull();
  });

  it('stamps frames at the nominal 450 a second: a turn lasts 0.2 s and ends at 0.2 s', () => {
    const scans: Scan[] = [];
    const s = decodeCapture(cat(turn(300), turn(300)), (r) => scans.push(r.scan));
    expect(s).toMatchObject({ revolutions: 2, droppedRevolutions: 0, packets: 180, bytes: 3960 });
    expect(scans[0]!.stamp).toBeCloseTo(0.2, 9);
    expect(scans[1]!.stamp).toBeCloseTo(0.4, 9);
    expect(scans[0]!.timeIncrement).toBeCloseTo(-1 / 1800, 12);
  });
});
