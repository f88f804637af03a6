/**
 * CRC-16/CCITT-FALSE (a.k.a. CRC-16/IBM-3740): poly 0x1021, init 0xFFFF, no reflection,
 * no final xor. Check value: crc16("123456789") = 0x29B1. Table-driven, the same table
 * as arduino/rumbo_due/src/rumbo/crc16.cpp.
 */
const TABLE = (() => {
  const t = new Uint16Array(256);
  for (let i = 0; i < 256; i++) {
    let c = i << 8;
    for (let k = 0; k < 8; k++) c = c & 0x8000 ? ((c << 1) ^ 0x1021) & 0xffff : (c << 1) & 0xffff;
    t[i] = c;
  }
  return t;
})();

export const CRC16_CHECK = 0x29b1;

export function crc16(bytes: Uint8Array, start = 0, end = bytes.length, init = 0xffff): number {
  let c = init;
  for (let i = start; i < end; i++) c = ((c << 8) & 0xffff) ^ TABLE[((c >> 8) ^ bytes[i]!) & 0xff]!;
  return c;
}
