/**
 * One XV-11 / Xiaomi LDS frame (the "firmware 2.4" format every LDS02RR clone speaks).
 *
 * 22 bytes: `FA idx spdL spdH` + 4 readings × 4 bytes + checksum (little-endian u16).
 * idx 0xA0..0xF9 numbers the 90 frames of a turn; frame k carries the readings at
 * 4k..4k+3 degrees. Speed is in 1/64 rpm. Reading byte 1: bit 7 invalid, bit 6 strength
 * warning, bits 5..0 the high bits of a 14-bit distance [mm]; bytes 2–3 signal strength.
 * Checksum: over the first 20 bytes as ten little-endian words, `c = (c << 1) + w`, then
 * `((c & 0x7FFF) + (c >> 15)) & 0x7FFF`.
 * Checked against the NXV11 wiki (Xevel, "Data format for firmware V2.4") and the
 * checksum routine of public XV-11 Arduino readers; see docs/link-protocol.md.
 */

export const XV11_FRAME_BYTES = 22;
export const XV11_START = 0xfa;
export const XV11_INDEX_MIN = 0xa0;
export const XV11_INDEX_MAX = 0xf9;
export const XV11_FRAMES_PER_REV = 90;
export const XV11_READINGS_PER_FRAME = 4;
/** Largest distance a reading can carry [mm] (14 bits). */
export const XV11_MAX_DISTANCE_MM = 0x3fff;

/** One decoded reading. */
export interface Xv11Reading {
  /** Distance [mm]; meaningless when `invalid`. */
  distanceMm: number;
  invalid: boolean;
  strengthWarning: boolean;
  strength: number;
}

/** One decoded frame. */
export interface Xv11Frame {
  /** 0..89: frame number in the turn (idx − 0xA0). */
  index: number;
  /** Motor speed [rpm] as the sensor reports it. */
  rpm: number;
  readings: Xv11Reading[];
}

/** The XV-11 checksum of `bytes[offset .. offset+20)`. */
export function xv11Checksum(bytes: Uint8Array, offset = 0): number {
  let c = 0;
  for (let i = 0; i < 10; i++) {
    const w = bytes[offset + 2 * i]! | (bytes[offset + 2 * i + 1]! << 8);
    // c stays below 2^31 (ten shifts of a 16-bit sum), so plain numbers are exact.
    c = c * 2 + w;
  }
  return ((c & 0x7fff) + Math.floor(c / 0x8000)) & 0x7fff;
}

/** True when the 22 bytes at `offset` start with 0xFA, carry a valid index and checksum. */
export function isValidFrame(bytes: Uint8Array, offset = 0): boolean {
  if (bytes.length - offset < XV11_FRAME_BYTES) return false;
  if (bytes[offset] !== XV11_START) return false;
  const idx = bytes[offset + 1]!;
  if (idx < XV11_INDEX_MIN || idx > XV11_INDEX_MAX) return false;
  const sum = bytes[offset + 20]! | (bytes[offset + 21]! << 8);
  return sum === xv11Checksum(bytes, offset);
}

/** Decodes a frame already known to be valid (see isValidFrame). */
export function parseFrame(bytes: Uint8Array, offset = 0): Xv11Frame {
  const readings: Xv11Reading[] = [];
  for (let k = 0; k < XV11_READINGS_PER_FRAME; k++) {
    const o = offset + 4 + 4 * k;
    const b1 = bytes[o + 1]!;
    readings.push({
      distanceMm: bytes[o]! | ((b1 & 0x3f) << 8),
      invalid: (b1 & 0x80) !== 0,
      strengthWarning: (b1 & 0x40) !== 0,
      strength: bytes[o + 2]! | (bytes[o + 3]! << 8),
    });
  }
  return {
    index: bytes[offset + 1]! - XV11_INDEX_MIN,
    rpm: (bytes[offset + 2]! | (bytes[offset + 3]! << 8)) / 64,
    readings,
  };
}
