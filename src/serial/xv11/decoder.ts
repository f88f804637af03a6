/**
 * Streaming XV-11 frame decoder. Feed it bytes in chunks of any size (a byte at a time,
 * a whole capture, split anywhere); it emits every valid 22-byte frame once, skips
 * garbage and resyncs on the next valid frame after a gap or a corrupt frame.
 * Memory is bounded: it holds at most one frame's worth of bytes.
 *
 * Accounting invariant: bytesIn = 22·packets + skippedBytes + pendingBytes.
 */
import { XV11_FRAME_BYTES, XV11_INDEX_MAX, XV11_INDEX_MIN, XV11_START, xv11Checksum } from './frame.js';

export interface Xv11DecoderStats {
  /** Valid frames emitted. */
  packets: number;
  /** Candidates with a start byte and a valid index whose checksum did not match. */
  checksumErrors: number;
  /** Bytes that ended up in no valid frame (garbage, corrupt frames, cut frames). */
  skippedBytes: number;
  bytesIn: number;
}

export class Xv11Decoder {
  private readonly buf = new Uint8Array(XV11_FRAME_BYTES);
  private len = 0;
  readonly stats: Xv11DecoderStats = { packets: 0, checksumErrors: 0, skippedBytes: 0, bytesIn: 0 };

  /**
   * @param onFrame called with each valid frame's 22 bytes; the array is reused after the
   *   call returns, copy it to keep it.
   */
  constructor(private readonly onFrame: (frame: Uint8Array) => void) {}

  /** Bytes held waiting for the rest of a frame. */
  get pendingBytes(): number {
    return this.len;
  }

  push(chunk: Uint8Array): void {
    this.stats.bytesIn += chunk.length;
    for (let i = 0; i < chunk.length; i++) this.byte(chunk[i]!);
  }

  /** Drops a partial frame (e.g. after a known gap); its bytes count as skipped. */
  reset(): void {
    this.stats.skippedBytes += this.len;
    this.len = 0;
  }

  private byte(b: number): void {
    const buf = this.buf;
    if (this.len === 0) {
      if (b === XV11_START) buf[this.len++] = b;
      else this.stats.skippedBytes++;
      return;
    }
    if (this.len === 1 && (b < XV11_INDEX_MIN || b > XV11_INDEX_MAX)) {
      // Not a frame start after all: drop the 0xFA and look at this byte afresh.
      this.stats.skippedBytes++;
      this.len = 0;
      this.byte(b);
      return;
    }
    buf[this.len++] = b;
    if (this.len < XV11_FRAME_BYTES) return;
    const sum = buf[20]! | (buf[21]! << 8);
    if (sum === xv11Checksum(buf, 0)) {
      this.stats.packets++;
      this.len = 0;
      this.onFrame(buf);
      return;
    }
    this.stats.checksumErrors++;
    this.resync();
  }

  /** After a bad frame: skip its start byte and re-examine the rest from the next 0xFA. */
  private resync(): void {
    const buf = this.buf;
    let next = 1;
    while (next < XV11_FRAME_BYTES && buf[next] !== XV11_START) next++;
    this.stats.skippedBytes += next;
    const rest = buf.slice(next, XV11_FRAME_BYTES);
    this.len = 0;
    for (let i = 0; i < rest.length; i++) this.byte(rest[i]!);
  }
}
