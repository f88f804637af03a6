/**
 * Fuzz: CARMEN log lines and whole log streams. A line parses to a record whose every number
 * is finite, or fails with a one-line CarmenParseError; a stream of any bytes (plain, gzipped,
 * gzipped and cut or damaged) yields records or fails with a CarmenParseError — never another
 * error, never more text than the inflation limit allows.
 */
import fc from 'fast-check';
import { gzipSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { LIDAR_BEAMS, MAX_INFLATE_RATIO, MIN_INFLATE_CHECK_BYTES } from '../../src/core/limits.js';
import { formatCarmenRecord } from '../../src/io/carmen/format.js';
import { CarmenParseError, parseCarmenLine } from '../../src/io/carmen/parse.js';
import { carmenLines, readCarmenEntries } from '../../src/io/carmen/reader.js';
import { robotStepRecords } from '../../src/io/carmen/robot-records.js';
import { budget, isOneLine } from './budget.js';

/** Every number anywhere in a record must be finite (ranges included). */
function allFinite(v: unknown): boolean {
  if (typeof v === 'number') return Number.isFinite(v);
  if (v instanceof Float32Array) return v.every(Number.isFinite);
  if (Array.isArray(v)) return v.every(allFinite);
  if (typeof v === 'object' && v !== null) return Object.values(v).every(allFinite);
  return true;
}

const token = fc.oneof(
  fc.constantFrom('FLASER', 'RLASER', 'ROBOTLASER1', 'ODOM', 'TRUEPOS', 'PARAM', 'NEFF', '#', 'nan', 'inf', '-inf', '1e999', '-0', '0x10', '3', '180', '100001', 'nohost'),
  fc.double().map(String),
  fc.integer({ min: -5, max: 400 }).map(String),
  fc.string({ maxLength: 6 }),
);
const randomLine = fc.array(token, { maxLength: 40 }).map((t) => t.join(' '));

/** Valid lines rumbo writes (a simulated revolution), to mutate. */
const goodLines = robotStepRecords({
  scan: { stamp: 12.5, angleMin: 0, angleIncrement: Math.PI / 90, rangeMin: 0.15, rangeMax: 6, ranges: Float32Array.from({ length: 180 }, (_, i) => 1 + (i % 7) * 0.3) },
  odometry: { x: 1, y: 2, theta: 0.3 },
  truth: { x: 1.01, y: 2.02, theta: 0.31 },
  tv: 0.2,
  rv: 0.1,
  host: 'fuzz',
}).map(formatCarmenRecord);

const mutatedLine = fc
  .tuple(fc.constantFrom(...goodLines), fc.array(fc.tuple(fc.nat(), token), { minLength: 1, maxLength: 3 }), fc.boolean())
  .map(([line, edits, drop]) => {
    const t = line.split(' ');
    for (const [k, x] of edits) {
      if (drop) t.splice(k % t.length, 1);
      else t[k % t.length] = x;
    }
    return t.join(' ');
  });

function checkLine(text: string): void {
  try {
    const r = parseCarmenLine(text, 7);
    if (r && r.type !== 'COMMENT' && r.type !== 'OTHER' && r.type !== 'PARAM') expect(allFinite(r), text).toBe(true);
    if (r && 'ranges' in r) expect(r.ranges.length).toBeLessThanOrEqual(LIDAR_BEAMS.max);
  } catch (e) {
    expect(e, text).toBeInstanceOf(CarmenParseError);
    expect(isOneLine((e as Error).message), (e as Error).message).toBe(true);
    expect((e as CarmenParseError).line).toBe(7);
  }
}

async function drain(bytes: Uint8Array): Promise<{ records: number; error: unknown }> {
  let records = 0;
  try {
    for await (const _ of readCarmenEntries([bytes])) records++;
    return { records, error: null };
  } catch (e) {
    return { records, error: e };
  }
}

describe('fuzz: CARMEN log lines', () => {
  it('random lines: a record with finite numbers, or a one-line CarmenParseError', () => {
    fc.assert(fc.property(randomLine, checkLine), budget(1500));
  });

  it('mutated lines rumbo writes: the same', () => {
    fc.assert(fc.property(mutatedLine, checkLine), budget(1500));
  });
});

describe('fuzz: CARMEN log streams', () => {
  it('any bytes, plain or gzipped, whole, cut or with flipped bytes: records or a CarmenParseError', async () => {
    const body = fc.oneof(fc.uint8Array({ maxLength: 3000 }), fc.array(fc.oneof(mutatedLine, fc.constantFrom(...goodLines)), { maxLength: 30 }).map((l) => new TextEncoder().encode(l.join('\n'))));
    const damage = fc.record({ gzip: fc.boolean(), cut: fc.option(fc.nat()), flips: fc.array(fc.tuple(fc.nat(), fc.integer({ min: 1, max: 255 })), { maxLength: 3 }) });
    await fc.assert(
      fc.asyncProperty(body, damage, async (b, d) => {
        let bytes: Uint8Array = d.gzip ? new Uint8Array(gzipSync(b)) : b;
        if (d.cut !== null && bytes.length > 0) bytes = bytes.subarray(0, d.cut % bytes.length);
        if (d.flips.length) {
          bytes = bytes.slice();
          for (const [i, x] of d.flips) if (bytes.length) bytes[i % bytes.length]! ^= x;
        }
        const r = await drain(bytes);
        if (r.error) {
          expect(r.error).toBeInstanceOf(CarmenParseError);
          expect(isOneLine((r.error as Error).message)).toBe(true);
        }
      }),
      budget(300),
    );
  });

  it('a compression bomb stops at the inflation limit, having yielded no more text than it allows', async () => {
    const bomb = new Uint8Array(gzipSync(Buffer.alloc(MIN_INFLATE_CHECK_BYTES * 2, 0x0a), { level: 9 }));
    let text = 0;
    let error: unknown = null;
    try {
      for await (const l of carmenLines([bomb])) text += l.text.length;
    } catch (e) {
      error = e;
    }
    expect((error as Error).message).toMatch(new RegExp(`the gzip data inflates more than ${MAX_INFLATE_RATIO}×`));
    expect(text).toBe(0);
  });
});
