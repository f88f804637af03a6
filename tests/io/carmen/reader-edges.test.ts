import { gzipSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { MAX_INFLATE_RATIO, MAX_LOG_LINE_CHARS, MIN_INFLATE_CHECK_BYTES } from '../../../src/core/limits.js';
import { CarmenStreamError, carmenLines, maybeGunzip, readCarmenEntries, type ByteSource } from '../../../src/io/carmen/reader.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';
import { failure } from '../failure.js';

const enc = (s: string): Uint8Array => new TextEncoder().encode(s);
const odom = (t: number): string => `ODOM 0 0 0 0 0 0 ${t} h ${t}`;
const flaser = (t: number): string => `FLASER 2 1 2 0 0 0 0 0 0 ${t} h ${t}`;

async function lines(source: ByteSource): Promise<{ line: number; text: string }[]> {
  const out: { line: number; text: string }[] = [];
  for await (const l of carmenLines(source)) out.push(l);
  return out;
}

async function entries(source: ByteSource): Promise<{ line: number; record: CarmenRecord }[]> {
  const out: { line: number; record: CarmenRecord }[] = [];
  for await (const e of readCarmenEntries(source)) out.push(e);
  return out;
}

async function inflated(gz: Uint8Array): Promise<number> {
  let n = 0;
  for await (const c of maybeGunzip([gz])) n += c.length;
  return n;
}

/** A gzip member whose header carries a file name of `pad` bytes (to set its compressed size exactly). */
function gzipPadded(data: Uint8Array, pad: number): Uint8Array {
  const gz = gzipSync(data, { level: 9 });
  const out = new Uint8Array(gz.length + pad + 1);
  out.set(gz.subarray(0, 10), 0);
  out[3] = out[3]! | 0x08; // FNAME
  out.fill(0x61, 10, 10 + pad);
  out[10 + pad] = 0;
  out.set(gz.subarray(10), 11 + pad);
  return out;
}

/** Exactly `total` compressed bytes of `n` newlines (inflated: n bytes). */
function newlinesGzip(n: number, total: number): Uint8Array {
  const data = new Uint8Array(n).fill(10);
  const base = gzipSync(data, { level: 9 }).length;
  const pad = total - base - 1;
  if (pad < 0) throw new Error(`cannot make ${n} newlines into ${total} bytes (${base} at best)`);
  return gzipPadded(data, pad);
}

describe('CARMEN line splitting', () => {
  it('CRLF and LF lines come out without their line break, numbered from 1; blank lines are counted only', async () => {
    const got = await lines([enc('a b\r\n\r\n\nc\n\r\nd e\r\nlast\r')]);
    expect(got).toEqual([
      { line: 1, text: 'a b' },
      { line: 4, text: 'c' },
      { line: 6, text: 'd e' },
      { line: 7, text: 'last' },
    ]);
  });

  it('a text that starts with a line break still numbers its lines right', async () => {
    expect(await lines([enc('\nx\n')])).toEqual([{ line: 2, text: 'x' }]);
    expect(await lines([enc('a\n'), enc('\nb\n')])).toEqual([
      { line: 1, text: 'a' },
      { line: 3, text: 'b' },
    ]);
  });

  it('the last line without a line break is read, with its number; a trailing break or lone CR adds none', async () => {
    expect(await lines([enc('a\nbc')])).toEqual([
      { line: 1, text: 'a' },
      { line: 2, text: 'bc' },
    ]);
    expect(await lines([enc('a\n')])).toEqual([{ line: 1, text: 'a' }]);
    expect(await lines([enc('a\n\r')])).toEqual([{ line: 1, text: 'a' }]);
    expect(await lines([enc('a\nbc\r')])).toEqual([
      { line: 1, text: 'a' },
      { line: 2, text: 'bc' },
    ]);
  });

  it('a character split between two chunks is decoded whole', async () => {
    const bytes = enc('# año ċ\n');
    const at = bytes.indexOf(0xc3) + 1;
    expect(await lines([bytes.subarray(0, at), bytes.subarray(at)])).toEqual([{ line: 1, text: '# año ċ' }]);
  });

  it('text that starts with one gzip magic byte but not both is read as text', async () => {
    expect(await lines([enc('ċ 1 2\nx\n')])).toEqual([
      { line: 1, text: 'ċ 1 2' },
      { line: 2, text: 'x' },
    ]);
    expect(await lines([enc('\u001fA 1\n')])).toEqual([{ line: 1, text: '\u001fA 1' }]);
  });
});

describe('CARMEN line length limit', () => {
  const max = 'x'.repeat(MAX_LOG_LINE_CHARS);
  const tooLong = (line: number): string => `line ${line}: longer than ${MAX_LOG_LINE_CHARS} characters without a line break: not a CARMEN log line (a binary file?)`;

  it('a line of exactly the limit is read, whole in one chunk, split across chunks or last without a break', async () => {
    expect((await lines([enc(`a\n${max}\nb\n`)])).map((l) => [l.line, l.text.length])).toEqual([
      [1, 1],
      [2, MAX_LOG_LINE_CHARS],
      [3, 1],
    ]);
    expect((await lines([enc(`a\n${max}`), enc('\nb\n')])).map((l) => l.text.length)).toEqual([1, MAX_LOG_LINE_CHARS, 1]);
    expect((await lines([enc(`a\n${max}`)])).map((l) => l.text.length)).toEqual([1, MAX_LOG_LINE_CHARS]);
  });

  it('one character more is refused with its line number, even when the whole line is in one chunk', async () => {
    const e = await failure(() => lines([enc(`a\nb\n${max}x\nc\n`)]));
    expect(e).toBeInstanceOf(CarmenStreamError);
    expect(e.name).toBe('CarmenStreamError');
    expect(e.message).toBe(tooLong(3));
  });

  it('two long lines each under the limit in one chunk are fine', async () => {
    const half = 'y'.repeat(MAX_LOG_LINE_CHARS / 2 + 10);
    expect((await lines([enc(`${half}\n${half}\n${half}\n`)])).map((l) => l.text.length)).toEqual([half.length, half.length, half.length]);
  });

  it('a last line that reaches one past the limit only when the decoder flushes is refused too', async () => {
    const bytes = new Uint8Array([...enc(`a\n${max}`), 0xc4]);
    const e = await failure(() => lines([bytes]));
    expect(e.message).toBe(tooLong(2));
  });

  it('a line too long is refused as soon as it is: the rest of the source is not read', async () => {
    let pulled = 0;
    async function* source(): AsyncGenerator<Uint8Array> {
      pulled++;
      yield enc(`${odom(1)}\n`);
      pulled++;
      yield enc(`${max}x`);
      for (;;) {
        pulled++;
        yield enc('\nmore\n');
      }
    }
    const e = await failure(() => entries(source()));
    expect(e.message).toBe(tooLong(2));
    expect(pulled).toBe(2);
  });
});

describe('CARMEN byte sources', () => {
  it('a minimal web-style stream (getReader only, not iterable) is read and its lock released', async () => {
    const chunks = [enc(`${odom(1)}\n`), undefined, enc(`${odom(2)}\n`)];
    let released = 0;
    const stream = {
      getReader: () => ({
        read: async (): Promise<{ done: boolean; value?: Uint8Array }> =>
          chunks.length ? { done: false, value: chunks.shift() } : { done: true },
        releaseLock: () => {
          released++;
        },
      }),
    } as unknown as ReadableStream<Uint8Array>;
    expect((await entries(stream)).map((e) => e.line)).toEqual([1, 2]);
    expect(released).toBe(1);
  });

  it('a real ReadableStream is unlocked once read', async () => {
    const stream = new ReadableStream<Uint8Array>({
      start(c) {
        c.enqueue(enc(`${odom(1)}\n${odom(2)}`));
        c.close();
      },
    });
    expect((await entries(stream)).map((e) => e.line)).toEqual([1, 2]);
    expect(stream.locked).toBe(false);
  });

  it('records read before the source fails reach the caller, even from a first chunk of two bytes', async () => {
    const got: number[] = [];
    async function* source(): AsyncGenerator<Uint8Array> {
      yield enc('#\n');
      throw new Error('disk gone');
    }
    const e = await failure(async () => {
      for await (const x of readCarmenEntries(source())) got.push(x.line);
    });
    expect(e.message).toBe('disk gone');
    expect(got).toEqual([1]);
  });

  it('plain chunks pass through as they came, empty ones dropped', async () => {
    const out: string[] = [];
    for await (const c of maybeGunzip([enc('ab'), new Uint8Array(0), enc('cd'), new Uint8Array(0), enc('e')])) out.push(new TextDecoder().decode(c));
    expect(out).toEqual(['ab', 'cd', 'e']);
  });
});

describe('CARMEN gzip errors', () => {
  const body = enc(Array.from({ length: 50 }, (_, i) => odom(i)).join('\n'));

  it('a wrong compression method is reported as damaged, with the inflater\'s reason', async () => {
    const gz = new Uint8Array(gzipSync(body));
    gz[2] = 9;
    const e = await failure(() => entries([gz]));
    expect(e).toBeInstanceOf(CarmenStreamError);
    expect(e.message).toBe('line 1: the gzip data is damaged (invalid gzip data)');
  });

  it('an invalid deflate block is reported as damaged', async () => {
    const gz = new Uint8Array(gzipSync(body));
    gz[10] = 0xff;
    expect((await failure(() => entries([gz]))).message).toBe('line 1: the gzip data is damaged (invalid block type)');
  });

  it('data cut inside the gzip header is reported as cut, not read as an empty log', async () => {
    const cutMsg = 'line 1: the gzip data ends early (the file was cut short: an interrupted download or copy?)';
    const gz = gzipSync(body);
    for (let n = 2; n <= 20; n++) expect((await failure(() => entries([gz.subarray(0, n)]))).message).toBe(cutMsg);
    const named = gzipPadded(body, 30);
    for (const n of [12, 25, 40]) expect((await failure(() => entries([named.subarray(0, n)]))).message).toBe(cutMsg);
    expect((await entries([named])).length).toBe(50);
  });

  it('a whole gzip of an empty log, plain or with a name, reads as no records', async () => {
    expect(gzipSync(new Uint8Array(0)).length).toBe(20);
    expect(await entries([gzipSync(new Uint8Array(0))])).toEqual([]);
    expect(await entries([gzipPadded(new Uint8Array(0), 7)])).toEqual([]);
    expect(await entries([gzipSync(enc('\n\n'))])).toEqual([]);
  });

  it('data cut short names the line the reader reached', async () => {
    const gz = gzipSync(body);
    const e = await failure(() => entries([gz.subarray(0, gz.length - 12)]));
    expect(e.message).toMatch(/^line (\d+): the gzip data ends early \(the file was cut short: an interrupted download or copy\?\)$/);
  });
});

describe('CARMEN inflation limit', () => {
  const refused = /^line 1: the gzip data inflates more than 200× \((\d+) bytes → (\d+) so far\); CARMEN logs inflate 4–6×, so this is not one \(gunzip it first if it is\)$/;

  it('inflating exactly the checked size is fine however high the ratio; one byte more is refused', async () => {
    const at = gzipSync(new Uint8Array(MIN_INFLATE_CHECK_BYTES).fill(10), { level: 9 });
    expect(MIN_INFLATE_CHECK_BYTES / at.length).toBeGreaterThan(MAX_INFLATE_RATIO);
    expect(await inflated(at)).toBe(MIN_INFLATE_CHECK_BYTES);
    const past = gzipSync(new Uint8Array(MIN_INFLATE_CHECK_BYTES + 1).fill(10), { level: 9 });
    const e = await failure(() => inflated(past));
    expect(e).toBeInstanceOf(CarmenStreamError);
    const m = refused.exec(e.message);
    expect(m).not.toBeNull();
    expect(Number(m![1])).toBeLessThanOrEqual(past.length);
    expect(Number(m![2])).toBeGreaterThan(MIN_INFLATE_CHECK_BYTES);
  });

  it('past the checked size, exactly the ratio is fine and one compressed byte fewer is refused', async () => {
    const n = MAX_INFLATE_RATIO * 84_000;
    expect(n).toBeGreaterThan(MIN_INFLATE_CHECK_BYTES);
    const at = newlinesGzip(n, n / MAX_INFLATE_RATIO);
    expect(at.length).toBe(84_000);
    expect(await inflated(at)).toBe(n);
    const past = newlinesGzip(n, n / MAX_INFLATE_RATIO - 1);
    const e = await failure(() => inflated(past));
    expect(e.message).toMatch(refused);
  });

  it('a large log inflating well within the ratio is read whole', async () => {
    const data = new Uint8Array(MIN_INFLATE_CHECK_BYTES + (1 << 20));
    let x = 12345;
    for (let i = 0; i < data.length; i++) {
      x = (x * 1103515245 + 12345) >>> 0;
      data[i] = 48 + ((x >>> 24) & 7);
    }
    const gz = gzipSync(data, { level: 1 });
    expect(await inflated(gz)).toBe(data.length);
  });

  it('a bomb read as a log names the line reached when it was refused', async () => {
    const data = enc(`${odom(1)}\n${odom(2)}\n${`${' '.repeat(1023)}\n`.repeat(MIN_INFLATE_CHECK_BYTES / 1024 + 100)}`);
    const gz = gzipSync(data, { level: 9 });
    const source = Array.from({ length: Math.ceil(gz.length / 1000) }, (_, i) => gz.subarray(i * 1000, i * 1000 + 1000));
    const got: number[] = [];
    const e = await failure(async () => {
      for await (const x of readCarmenEntries(source)) got.push(x.line);
    });
    expect(got).toEqual([1, 2]);
    const line = Number(/^line (\d+): the gzip data inflates more than 200×/.exec(e.message)?.[1]);
    expect(line).toBeGreaterThan(2);
  });
});

describe('CARMEN laser timing PARAM', () => {
  it('a timing of 0 0 means instantaneous: the lasers after it carry none; other values are carried', async () => {
    const log = [
      'PARAM rumbo_laser_timing 0.001 0.1',
      flaser(1),
      'PARAM rumbo_laser_timing 0 0',
      flaser(2),
      'PARAM rumbo_laser_timing 0 0.1',
      flaser(3),
      'PARAM rumbo_laser_timing 0.002 0',
      flaser(4),
    ].join('\n');
    const lasers = (await entries([enc(log)])).filter((e) => e.record.type === 'FLASER');
    expect(lasers.map((e) => [e.line, 'timing' in e.record ? e.record.timing : 'none'])).toEqual([
      [2, { timeIncrement: 0.001, scanTime: 0.1 }],
      [4, 'none'],
      [6, { timeIncrement: 0, scanTime: 0.1 }],
      [8, { timeIncrement: 0.002, scanTime: 0 }],
    ]);
  });
});
