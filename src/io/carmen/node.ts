/**
 * Node-only adapters for CARMEN logs: open a file as a byte stream for the pure reader, and a
 * writer that gzips when the file name ends in .gz. The browser uses File.stream() instead.
 */
import { createReadStream, createWriteStream } from 'node:fs';
import { once } from 'node:events';
import { createGzip } from 'node:zlib';
import type { Writable } from 'node:stream';
import { readCarmen, readCarmenEntries, type CarmenEntry, type ReadCarmenOptions } from './reader.js';
import { formatCarmenRecord } from './format.js';
import type { CarmenRecord } from './types.js';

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
  close(): Promise<void>;
}

/** Writes records to `path` (gzipped when it ends in .gz), respecting back-pressure. */
export function createCarmenFileWriter(path: string): CarmenFileWriter {
  const file = createWriteStream(path);
  const sink: Writable = path.endsWith('.gz') ? createGzip() : file;
  if (sink !== file) sink.pipe(file);
  const failed: Error[] = [];
  file.on('error', (e) => failed.push(e));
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
      await flush();
      sink.end();
      await once(file, 'close');
      if (failed[0]) throw failed[0];
    },
  };
}
