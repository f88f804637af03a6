import { Gunzip } from 'fflate';
import { MAX_INFLATE_RATIO, MAX_LOG_LINE_CHARS, MIN_INFLATE_CHECK_BYTES } from '../../core/limits.js';
import { CarmenParseError, LASER_TIMING_PARAM, laserTimingOf, parseCarmenLine } from './parse.js';
import type { CarmenError, CarmenLaserTiming, CarmenRecord } from './types.js';

/**
 * Streaming CARMEN reader over byte chunks: works on a Node stream, a web ReadableStream (the
 * browser's File.stream()) or any (async) iterable of Uint8Array, without holding the file in
 * memory. Gzip is detected by its magic bytes (1f 8b) and inflated on the fly with fflate,
 * which runs the same in Node, browsers and workers.
 *
 * Work and memory stay in proportion to the file, whatever it holds (src/core/limits.ts): the
 * gzip data is inflated a slice at a time and refused once it has inflated more than
 * MAX_INFLATE_RATIO times the compressed bytes read (past MIN_INFLATE_CHECK_BYTES); a line
 * longer than MAX_LOG_LINE_CHARS is refused as soon as it is; blank lines cost no more than a
 * byte scan. Damaged or cut gzip data is a CarmenStreamError naming the line it reached.
 */

export type ByteSource = AsyncIterable<Uint8Array> | Iterable<Uint8Array> | ReadableStream<Uint8Array>;

export interface CarmenEntry {
  /** 1-based line number in the (decompressed) text. */
  line: number;
  record: CarmenRecord;
}

export interface ReadCarmenOptions {
  /**
   * Called for each malformed line instead of throwing; the line is then skipped. Without it,
   * the first malformed line throws a CarmenParseError naming the line and field.
   */
  onError?: (e: CarmenError) => void;
}

async function* chunksOf(source: ByteSource): AsyncGenerator<Uint8Array> {
  if (typeof (source as ReadableStream<Uint8Array>).getReader === 'function') {
    const reader = (source as ReadableStream<Uint8Array>).getReader();
    try {
      for (;;) {
        const { done, value } = await reader.read();
        if (done) return;
        if (value) yield value;
      }
    } finally {
      reader.releaseLock();
    }
  }
  for await (const c of source as AsyncIterable<Uint8Array>) yield c;
}

/**
 * The file itself is not a log: damaged gzip data, a line too long, an inflation like a
 * compression bomb's. A CarmenParseError (so callers report it the same way), but never
 * skipped by `onError`: nothing after it can be trusted.
 */
export class CarmenStreamError extends CarmenParseError {
  constructor(line: number, message: string) {
    super({ line, message });
    this.name = 'CarmenStreamError';
  }
}

/** Compressed bytes handed to the inflater at a time: at most ~1000× this comes out of one push. */
const INFLATE_SLICE = 64 * 1024;

/** Counts inflated and compressed bytes and refuses an inflation no log has. */
class InflateGuard {
  compressed = 0;
  inflated = 0;
  /** Line reached so far (for messages): set by the line splitter. */
  line = 0;

  check(): void {
    if (this.inflated > MIN_INFLATE_CHECK_BYTES && this.inflated > MAX_INFLATE_RATIO * this.compressed) {
      throw new CarmenStreamError(
        this.line + 1,
        `the gzip data inflates more than ${MAX_INFLATE_RATIO}× (${this.compressed} bytes → ${this.inflated} so far); CARMEN logs inflate 4–6×, so this is not one (gunzip it first if it is)`,
      );
    }
  }
}

function gzipFailure(guard: InflateGuard, e: unknown, final: boolean): CarmenStreamError {
  const why = (e as Error).message || String(e);
  const cut = final || /unexpected EOF/i.test(why);
  return new CarmenStreamError(
    guard.line + 1,
    cut ? 'the gzip data ends early (the file was cut short: an interrupted download or copy?)' : `the gzip data is damaged (${why})`,
  );
}

/** Byte chunks with gzip undone when the stream starts with the gzip magic bytes. */
export async function* maybeGunzip(source: ByteSource, guard = new InflateGuard()): AsyncGenerator<Uint8Array> {
  let gz: Gunzip | null = null;
  let out: Uint8Array[] = [];
  let head: Uint8Array | null = new Uint8Array(0); // bytes held until the magic can be checked
  const last4 = new Uint8Array(4); // the last compressed bytes: a whole member ends with its size
  const push = (slice: Uint8Array, final: boolean): void => {
    try {
      gz!.push(slice, final);
    } catch (e) {
      throw gzipFailure(guard, e, final);
    }
    last4.copyWithin(0, Math.min(4, slice.length));
    last4.set(slice.subarray(Math.max(0, slice.length - 4)), 4 - Math.min(4, slice.length));
    guard.compressed += slice.length;
    for (const o of out) guard.inflated += o.length;
    guard.check();
  };
  for await (const c of chunksOf(source)) {
    let chunk = c;
    if (chunk.length === 0) continue;
    if (head) {
      const joined: Uint8Array = new Uint8Array(head.length + chunk.length);
      joined.set(head, 0);
      joined.set(chunk, head.length);
      if (joined.length < 2) {
        head = joined;
        continue;
      }
      head = null;
      chunk = joined;
      if (chunk[0] === 0x1f && chunk[1] === 0x8b) gz = new Gunzip((data) => out.push(data));
    }
    if (!gz) {
      yield chunk;
      continue;
    }
    for (let i = 0; i < chunk.length; i += INFLATE_SLICE) {
      push(chunk.subarray(i, Math.min(chunk.length, i + INFLATE_SLICE)), false);
      if (out.length) {
        const ready = out;
        out = [];
        yield* ready;
      }
    }
  }
  if (head && head.length) yield head;
  if (gz) {
    push(new Uint8Array(0), true);
    // fflate takes data cut inside the gzip header for an empty member; a whole empty one has
    // at least 20 bytes and ends with size 0.
    if (guard.inflated === 0 && (guard.compressed < 20 || last4.some((b) => b !== 0))) throw gzipFailure(guard, 'cut', true);
    yield* out;
  }
}

function lineTooLong(line: number): CarmenStreamError {
  return new CarmenStreamError(line, `longer than ${MAX_LOG_LINE_CHARS} characters without a line break: not a CARMEN log line (a binary file?)`);
}

/** Text lines (without the line break) with their 1-based numbers; blank lines are counted, not yielded. */
export async function* carmenLines(source: ByteSource): AsyncGenerator<{ line: number; text: string }> {
  const decoder = new TextDecoder('utf-8');
  const guard = new InflateGuard();
  let rest = '';
  let line = 0;
  for await (const chunk of maybeGunzip(source, guard)) {
    const text = rest + decoder.decode(chunk, { stream: true });
    let start = 0;
    for (;;) {
      const nl = text.indexOf('\n', start);
      if (nl < 0) break;
      line++;
      if (nl - start > MAX_LOG_LINE_CHARS) throw lineTooLong(line);
      const end = nl > start && text.charCodeAt(nl - 1) === 13 ? nl - 1 : nl;
      if (end > start) yield { line, text: text.slice(start, end) };
      start = nl + 1;
    }
    guard.line = line;
    rest = text.slice(start);
    if (rest.length > MAX_LOG_LINE_CHARS) throw lineTooLong(line + 1);
  }
  rest += decoder.decode();
  if (rest.length > MAX_LOG_LINE_CHARS) throw lineTooLong(line + 1);
  if (rest !== '' && rest !== '\r') yield { line: line + 1, text: rest.endsWith('\r') ? rest.slice(0, -1) : rest };
}

/**
 * Every record with its line number, in log order (blank lines skipped). Front laser records
 * (FLASER, ROBOTLASER1) carry the `timing` of the last `PARAM rumbo_laser_timing` before them
 * (none before, or one of `0 0`: instantaneous).
 */
export async function* readCarmenEntries(source: ByteSource, options: ReadCarmenOptions = {}): AsyncGenerator<CarmenEntry> {
  let timing: CarmenLaserTiming | undefined;
  for await (const { line, text } of carmenLines(source)) {
    let record: CarmenRecord | null;
    try {
      record = parseCarmenLine(text, line);
    } catch (e) {
      if (e instanceof CarmenParseError && options.onError) {
        options.onError(e.error);
        continue;
      }
      throw e;
    }
    if (!record) continue;
    if (record.type === 'PARAM' && record.name === LASER_TIMING_PARAM) {
      const t = laserTimingOf(record.value, line);
      timing = t.timeIncrement === 0 && t.scanTime === 0 ? undefined : t;
    } else if (timing && (record.type === 'FLASER' || record.type === 'ROBOTLASER1')) record.timing = timing;
    yield { line, record };
  }
}

/** Every record in log order. */
export async function* readCarmen(source: ByteSource, options: ReadCarmenOptions = {}): AsyncGenerator<CarmenRecord> {
  for await (const e of readCarmenEntries(source, options)) yield e.record;
}

/** Convenience for small logs held as a string (tests, pasted text). */
export async function parseCarmenText(text: string, options: ReadCarmenOptions = {}): Promise<CarmenRecord[]> {
  const out: CarmenRecord[] = [];
  for await (const r of readCarmen([new TextEncoder().encode(text)], options)) out.push(r);
  return out;
}
