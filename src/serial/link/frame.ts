/**
 * Link framing (docs/link-protocol.md): header (version u8, type u8, seq u16, length u8),
 * payload, CRC-16/CCITT-FALSE (u16 LE) over header and payload; COBS-encoded; each frame
 * followed by 0x00. The streaming decoder splits on 0x00 and never holds more than one
 * maximum frame: an oversize frame is dropped whole and counted.
 */
import { cobsDecode, cobsEncode } from './cobs.js';
import { crc16 } from './crc16.js';
import { decodePayload, encodePayload, MAX_PAYLOAD, MsgType, PROTOCOL_VERSION, type LinkMessage } from './messages.js';

export const HEADER_BYTES = 5;
export const CRC_BYTES = 2;
/** Largest COBS-encoded frame without its delimiter: one block, one code byte. */
export const MAX_ENCODED_FRAME = HEADER_BYTES + MAX_PAYLOAD + CRC_BYTES + 1;

/** The raw (pre-COBS) frame for a payload. */
export function rawFrame(type: number, seq: number, payload: Uint8Array, version = PROTOCOL_VERSION): Uint8Array {
  if (payload.length > MAX_PAYLOAD) throw new RangeError(`payload ${payload.length} bytes > ${MAX_PAYLOAD}`);
  const raw = new Uint8Array(HEADER_BYTES + payload.length + CRC_BYTES);
  raw[0] = version;
  raw[1] = type;
  raw[2] = seq & 0xff;
  raw[3] = (seq >> 8) & 0xff;
  raw[4] = payload.length;
  raw.set(payload, HEADER_BYTES);
  const c = crc16(raw, 0, HEADER_BYTES + payload.length);
  raw[HEADER_BYTES + payload.length] = c & 0xff;
  raw[HEADER_BYTES + payload.length + 1] = c >> 8;
  return raw;
}

/** A wire frame: COBS(raw) followed by the 0x00 delimiter. */
export function encodeFrame(msg: LinkMessage, seq: number): Uint8Array {
  const enc = cobsEncode(rawFrame(msg.type, seq, encodePayload(msg)));
  const out = new Uint8Array(enc.length + 1);
  out.set(enc);
  return out;
}

export interface LinkDecoderStats {
  frames: number;
  /** Frames dropped for bad COBS. */
  cobsErrors: number;
  crcErrors: number;
  /** Frames longer than MAX_ENCODED_FRAME (dropped up to the next delimiter). */
  oversize: number;
  /** Good CRC but a wrong version, unknown type or wrong length. */
  badMessages: number;
  /** Gaps in the sender's sequence numbers (messages lost in between), since its last boot. */
  lost: number;
  /** New boots of the sender seen (HELLO: uptime went backwards, or a boot's seq-0 HELLO). */
  reboots: number;
  bytesIn: number;
}

export interface DecodedFrame {
  seq: number;
  msg: LinkMessage;
  /** This HELLO starts a new boot of the sender: its sequence and clock started again. */
  newBoot?: boolean;
}

/** A boot's first message is its HELLO with seq 0; 65 536 messages take minutes, not this. */
const BOOT_HELLO_MAX_UPTIME_MS = 60_000;

export class LinkDecoder {
  private readonly buf = new Uint8Array(MAX_ENCODED_FRAME);
  private len = 0;
  private overflow = false;
  private lastSeq = -1;
  private lastUptimeMs: number | null = null;
  readonly stats: LinkDecoderStats = { frames: 0, cobsErrors: 0, crcErrors: 0, oversize: 0, badMessages: 0, lost: 0, reboots: 0, bytesIn: 0 };
  /** The last problem, for a message to the user. */
  lastError = '';

  constructor(private readonly onMessage: (f: DecodedFrame) => void) {}

  get errors(): number {
    const s = this.stats;
    return s.cobsErrors + s.crcErrors + s.oversize + s.badMessages;
  }

  push(chunk: Uint8Array): void {
    this.stats.bytesIn += chunk.length;
    for (let i = 0; i < chunk.length; i++) {
      const b = chunk[i]!;
      if (b !== 0) {
        if (this.len < this.buf.length) this.buf[this.len++] = b;
        else this.overflow = true;
        continue;
      }
      if (this.overflow) {
        this.stats.oversize++;
        this.lastError = `frame longer than ${MAX_ENCODED_FRAME} bytes`;
      } else if (this.len > 0) this.frame();
      this.len = 0;
      this.overflow = false;
    }
  }

  private frame(): void {
    const raw = cobsDecode(this.buf, 0, this.len);
    if (!raw) {
      this.stats.cobsErrors++;
      this.lastError = 'bad COBS block';
      return;
    }
    if (raw.length < HEADER_BYTES + CRC_BYTES) {
      this.stats.badMessages++;
      this.lastError = `frame of ${raw.length} bytes is shorter than a header and CRC`;
      return;
    }
    const n = raw.length - CRC_BYTES;
    const want = raw[n]! | (raw[n + 1]! << 8);
    if (crc16(raw, 0, n) !== want) {
      this.stats.crcErrors++;
      this.lastError = 'CRC mismatch';
      return;
    }
    const version = raw[0]!;
    const type = raw[1]!;
    const seq = raw[2]! | (raw[3]! << 8);
    const length = raw[4]!;
    if (version !== PROTOCOL_VERSION) {
      this.stats.badMessages++;
      this.lastError = `protocol version ${version}, expected ${PROTOCOL_VERSION}: the firmware and the app differ (flash this version's firmware: make -C arduino flash)`;
      return;
    }
    if (length !== n - HEADER_BYTES) {
      this.stats.badMessages++;
      this.lastError = `header length ${length} but ${n - HEADER_BYTES} payload bytes`;
      return;
    }
    const msg = decodePayload(type, raw.subarray(HEADER_BYTES, n));
    if (typeof msg === 'string') {
      this.stats.badMessages++;
      this.lastError = msg;
      return;
    }
    // A sender that restarted numbers its messages from 0 again: 40000 → 0 is a new boot,
    // not 25 535 lost messages. Its HELLO says so (uptime smaller than the last HELLO's, or
    // the boot's own HELLO, seq 0): the loss count starts again for the new boot.
    let newBoot = false;
    if (msg.type === MsgType.HELLO) {
      newBoot =
        this.lastSeq >= 0 &&
        ((this.lastUptimeMs !== null && msg.uptimeMs < this.lastUptimeMs) || (seq === 0 && msg.uptimeMs < BOOT_HELLO_MAX_UPTIME_MS));
      this.lastUptimeMs = msg.uptimeMs;
    }
    if (newBoot) {
      this.stats.lost = 0;
      this.stats.reboots++;
    } else if (this.lastSeq >= 0) {
      const gap = (seq - this.lastSeq - 1) & 0xffff;
      // A jump backwards is not a loss. (A reset whose boot HELLO was lost looks like a jump
      // forwards until its next HELLO, at most a second later, resets the count.)
      if (gap < 0x8000) this.stats.lost += gap;
    }
    this.lastSeq = seq;
    this.stats.frames++;
    this.onMessage(newBoot ? { seq, msg, newBoot } : { seq, msg });
  }
}
