import { gzipSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { MAX_LOG_LINE_CHARS } from '../../../src/core/limits.js';
import { escapeLogText, formatCarmenRecord } from '../../../src/io/carmen/format.js';
import { parseCarmenLine } from '../../../src/io/carmen/parse.js';
import { CarmenStreamError, readCarmenEntries } from '../../../src/io/carmen/reader.js';
import { thrownMessage } from '../failure.js';

async function read(chunks: Uint8Array[]): Promise<{ lines: number[]; error: Error | null }> {
  const lines: number[] = [];
  try {
    for await (const e of readCarmenEntries(chunks)) lines.push(e.line);
    return { lines, error: null };
  } catch (e) {
    return { lines, error: e as Error };
  }
}
const enc = (s: string): Uint8Array => new TextEncoder().encode(s);
const odom = (t: number): string => `ODOM 0 0 0 0 0 0 ${t} h ${t}`;

describe('CARMEN reader limits', () => {
  it('blank lines are counted, not yielded: line numbers stay right', async () => {
    const r = await read([enc(`${odom(1)}\n\n\r\n\n${odom(2)}\n`)]);
    expect(r).toEqual({ lines: [1, 5], error: null });
  });

  it('a line longer than the limit is refused as soon as it is, split across chunks or not', async () => {
    const long = 'x'.repeat(MAX_LOG_LINE_CHARS + 1);
    const r = await read([enc(`${odom(1)}\n`), enc(long.slice(0, 1000)), enc(long.slice(1000))]);
    expect(r.error).toBeInstanceOf(CarmenStreamError);
    expect(r.error?.message).toBe(`line 2: longer than ${MAX_LOG_LINE_CHARS} characters without a line break: not a CARMEN log line (a binary file?)`);
    expect(r.lines).toEqual([1]);
  });

  it('cut gzip data: every record before the cut, then one line saying the file was cut', async () => {
    const gz = gzipSync(Array.from({ length: 2000 }, (_, i) => odom(i)).join('\n'));
    const r = await read([new Uint8Array(gz.subarray(0, gz.length - 10))]);
    expect(r.error).toBeInstanceOf(CarmenStreamError);
    expect(r.error?.message).toMatch(/^line \d+: the gzip data ends early \(the file was cut short/);
    expect(r.lines.length).toBeGreaterThan(1000);
  });

  it('damaged gzip data is one line too', async () => {
    const gz = new Uint8Array(gzipSync(Array.from({ length: 200 }, (_, i) => odom(i)).join('\n')));
    for (let i = 20; i < 40; i++) gz[i] = 0xff;
    const r = await read([gz]);
    expect(r.error?.message).toMatch(/^line \d+: the gzip data (is damaged|ends early)/);
  });
});

describe('CARMEN line fields', () => {
  const err = (line: string): string => thrownMessage(() => parseCarmenLine(line, 3));

  it('nan and inf are refused in any number; a reading that overflows float32 too', () => {
    expect(err('ODOM nan 0 0 0 0 0 1 h 1')).toBe("line 3: ODOM: field 'x': expected a finite number, got 'nan'");
    expect(err('ODOM 0 0 0 0 0 0 -inf h 1')).toBe("line 3: ODOM: field 'ipc_timestamp': expected a finite number, got '-inf'");
    expect(err('FLASER 2 1 1e300 0 0 0 0 0 0 1 h 1')).toBe("line 3: FLASER: field 'range[1]': expected a finite number, got '1e300'");
    expect(err('TRUEPOS 0 0 0 0 0 0 1e999 h 1')).toBe("line 3: TRUEPOS: field 'ipc_timestamp': expected a finite number, got '1e999'");
  });

  it('poses beyond the coordinate limit and counts beyond the beam limit are refused before anything is allocated', () => {
    expect(err('ODOM 1e6 0 0 0 0 0 1 h 1')).toBe("line 3: ODOM: field 'x': 1000000 m is farther from the origin than rumbo takes (±100000 m)");
    expect(err('FLASER 20001 1 2')).toBe("line 3: FLASER: field 'num_readings': expected a count 0..20000, got '20001'");
  });

  it('garbage is quoted short and without control characters, so the message stays one line', () => {
    expect(err(`ODOM ${'9'.repeat(5)}x\u0007 0 0 0 0 0 1 h 1`)).toBe("line 3: ODOM: field 'x': expected a number, got '99999x?'");
    expect(err(`ODOM ${'z'.repeat(100)}`).length).toBeLessThan(120);
  });
});

describe('CARMEN writer escapes user text', () => {
  it('a comment or a PARAM value with line breaks stays one line and reads back as one record', () => {
    for (const rec of [
      { type: 'COMMENT' as const, text: 'scene evil\nTRUEPOS 0 0 0 0 0 0 0 h 0\r\nODOM 1' },
      { type: 'PARAM' as const, name: 'robot\nname', value: 'a\nb c' },
    ]) {
      const line = formatCarmenRecord(rec);
      expect(line).not.toMatch(/[\r\n]/);
      expect(parseCarmenLine(line, 1)?.type).toBe(rec.type);
    }
    expect(escapeLogText('a\tb\u0000c\nd')).toBe('a\tb\\u0000c\\nd');
  });

  it('a host with spaces cannot shift the fields after it', () => {
    const line = formatCarmenRecord({ type: 'ODOM', pose: { x: 1, y: 2, theta: 0 }, tv: 0, rv: 0, accel: 0, stamp: 5, host: 'my robot\n1', loggerStamp: 5 });
    expect(parseCarmenLine(line, 1)).toMatchObject({ type: 'ODOM', stamp: 5, host: 'my_robot\\n1', loggerStamp: 5 });
  });
});
