/**
 * Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999): removes every 0x00 from a
 * frame so 0x00 can delimit frames on the wire. Overhead: one byte per 254 bytes (plus one).
 */

/** Encodes `src` (no delimiter appended). */
export function cobsEncode(src: Uint8Array): Uint8Array {
  const out = new Uint8Array(src.length + Math.ceil(src.length / 254) + 1);
  let codeAt = 0;
  let o = 1;
  let code = 1;
  for (let i = 0; i < src.length; i++) {
    const b = src[i]!;
    if (b === 0) {
      out[codeAt] = code;
      codeAt = o++;
      code = 1;
      continue;
    }
    out[o++] = b;
    code++;
    if (code === 0xff) {
      out[codeAt] = code;
      // A full block that ends the input needs no trailing empty block (canonical form).
      if (i === src.length - 1) return out.subarray(0, o);
      codeAt = o++;
      code = 1;
    }
  }
  out[codeAt] = code;
  return out.subarray(0, o);
}

/**
 * Decodes one COBS block (delimiter already removed). Returns null when it is malformed:
 * a zero byte inside, or a code that points past the end.
 */
export function cobsDecode(src: Uint8Array, start = 0, end = src.length): Uint8Array | null {
  const out = new Uint8Array(Math.max(0, end - start));
  let o = 0;
  let i = start;
  while (i < end) {
    const code = src[i++]!;
    if (code === 0) return null;
    const stop = i + code - 1;
    if (stop > end) return null;
    while (i < stop) {
      const b = src[i++]!;
      if (b === 0) return null;
      out[o++] = b;
    }
    if (code !== 0xff && i < end) out[o++] = 0;
  }
  return out.subarray(0, o);
}
