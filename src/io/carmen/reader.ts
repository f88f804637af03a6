import { Gunzip } from 'fflate';
import { CarmenParseError, LASER_TIMING_PARAM, laserTimingOf, parseCarmenLine } from './parse.js';
import type { CarmenError, CarmenLaserTiming, CarmenRecord } from './types.js';

/**
 * Streaming CARMEN reader over byte chunks: works on a Node stream, a web ReadableStream (the
 * browser's File.stream()) or any (async) iterable of Uint8Array, without holding the file in
 * memory. Gzip is detected by its magic bytes (1f 8b) and inflated on the fly with fflate,
 * which runs the same in Node, browsers and workers.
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

/** Byte chunks with gzip undone when the stream starts with the gzip magic bytes. */
export async function* maybeGunzip(source: ByteSource): AsyncGenerator<Uint8Array> {
  let gz: Gunzip | null = null;
  let out: Uint8Array[] = [];
  let head: Uint8Array | null = new Uint8Array(0); // bytes held until the magic can be checked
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
    gz.push(chunk, false);
    if (out.length) {
      const ready = out;
      out = [];
      yield* ready;
    }
  }
  if (head && head.length) yield head;
  if (gz) {
    gz.push(new Uint8Array(0), true);
    yield* out;
  }
}

/** Text lines (without the line break) with their 1-based numbers. */
export async function* carmenLines(source: ByteSource): AsyncGenerator<{ line: number; text: string }> {
  const decoder = new TextDecoder('utf-8');
  let rest = '';
  let line = 0;
  for await (const chunk of maybeGunzip(source)) {
    const text = rest + decoder.decode(chunk, { stream: true });
    let start = 0;
    for (;;) {
      const nl = text.indexOf('\n', start);
      if (nl < 0) break;
      line++;
      const end = nl > start && text.charCodeAt(nl - 1) === 13 ? nl - 1 : nl;
      yield { line, text: text.slice(start, end) };
      start = nl + 1;
    }
    rest = text.slice(start);
  }
  rest += decoder.decode();
  if (rest !== '') yield { line: line + 1, text: rest.endsWith('\r') ? rest.slice(0, -1) : rest };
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
