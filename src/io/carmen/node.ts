/**
 * Node-only adapters for CARMEN logs: open a file as a byte stream for the pure reader, and a
 * writer that gzips when the file name ends in .gz. The browser uses File.stream() instead.
 * The writer is atomic (src/io/files/node.ts): the file appears, whole, at close().
 */
import { createReadStream, createWriteStream } from 'node:fs';
import { once } from 'node:events';
import { createGzip } from 'node:zlib';
import type { Writable } from 'node:stream';
import { readCarmen, readCarmenEntries, type CarmenEntry, type ReadCarmenOptions } from './reader.js';
import { formatCarmenRecord } from './format.js';
import type { CarmenRecord } from './types.js';
import { AtomicFile, type OutputBatch } from '../files/node.js';

export function openCarmenFile(path: string): AsyncIterable<Uint8Array> {
  return createReadStream(path, { highWaterMark: 1 << 20 });
}

export function readCarmenFile(path: string, options: ReadCarmenOptions = {}): AsyncGenerator<CarmenRecord> {
  return readCarmen(openCarmenFile(path), options);
}

export function readCarmenFileEntries(path: string, options: ReadCarmenOptions = {}): AsyncGenerator<CarmenEntry> {
  return readCarmenEntries(openCarmenFile(path), options);
}

export interface CarmenFileWriter {
  write(rec: CarmenRecord): Promise<void>;
  /** Finishes the file and puts it in place of `path`. */
  close(): Promise<void>;
  /** Drops what was written: `path` keeps what it held. */
  abort(): Promise<void>;
}

/**
 * Writes records to `path` (gzipped when it ends in .gz), respecting back-pressure, through a
 * temporary file beside it that close() renames onto it (or, given a batch, that the batch's
 * commit renames with the command's other outputs).
 */
export function createCarmenFileWriter(path: string, batch?: OutputBatch): CarmenFileWriter {
  const target = batch ? batch.add(path) : new AtomicFile(path);
  const file = createWriteStream(target.tmpPath);
  const sink: Writable = path.endsWith('.gz') ? createGzip() : file;
  if (sink !== file) sink.pipe(file);
  const failed: Error[] = [];
  file.on('error', (e) => {
    failed.push(e);
    // A pipe does not pass its destination's error back: the gzip stream would fill and never
    // drain, and a write waiting for it would wait for ever. Failing it wakes that wait.
    if (sink !== file) sink.destroy(e);
  });
  if (sink !== file) sink.on('error', () => undefined); // the file's error, already in `failed`
  let buf: string[] = [];
  const flush = async (): Promise<void> => {
    if (failed[0]) throw failed[0];
    if (!buf.length) return;
    const ok = sink.write(buf.join('\n') + '\n');
    buf = [];
    if (!ok) await once(sink, 'drain');
  };
  return {
    async write(rec) {
      buf.push(formatCarmenRecord(rec));
      if (buf.length >= 256) await flush();
    },
    async close() {
      try {
        await flush();
        sink.end();
        if (!file.closed) await once(file, 'close');
        if (failed[0]) throw failed[0];
        if (!batch) target.commit();
      } catch (e) {
        target.abort();
        throw e;
      }
    },
    async abort() {
      sink.destroy();
      file.destroy();
      if (!file.closed) await once(file, 'close').catch(() => undefined);
      target.abort();
    },
  };
}
