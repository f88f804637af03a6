/**
 * Node-only: an MCAP sink writing to a file (the CLI's edge; the browser writes into a
 * TempBuffer instead). Writes are synchronous: McapWriter hands over whole chunks (~1 MiB),
 * and a mission loop that never yields to the event loop would otherwise pile every
 * chunk up in memory until it ends.
 */
import { closeSync, openSync, writeSync } from 'node:fs';
import type { IWritable } from '@mcap/core';
import { AtomicFile, type OutputBatch } from '../files/node.js';

/** The file appears, whole, at close(); abort() (or the process dying first) leaves `path` as it was. */
export class McapFileSink implements IWritable {
  private pos = 0n;
  private fd: number | null;
  private readonly file: AtomicFile;

  /** Given a batch, close() leaves the rename to the batch's commit. */
  constructor(
    readonly path: string,
    private readonly batch?: OutputBatch,
  ) {
    this.file = batch ? batch.add(path) : new AtomicFile(path);
    this.fd = openSync(this.file.tmpPath, 'w');
  }

  async write(buffer: Uint8Array): Promise<void> {
    if (this.fd === null) throw new Error(`${this.path}: closed`);
    let off = 0;
    while (off < buffer.length) off += writeSync(this.fd, buffer, off, buffer.length - off);
    this.pos += BigInt(buffer.length);
  }

  position(): bigint {
    return this.pos;
  }

  close(): void {
    if (this.fd !== null) closeSync(this.fd);
    this.fd = null;
    if (!this.batch) this.file.commit();
  }

  abort(): void {
    if (this.fd !== null) closeSync(this.fd);
    this.fd = null;
    this.file.abort();
  }
}
