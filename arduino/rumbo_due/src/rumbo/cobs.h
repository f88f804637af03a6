// Consistent Overhead Byte Stuffing (Cheshire & Baker 1999), canonical form: a full
// 254-byte block that ends the input gets no trailing empty block. Same as
// src/serial/link/cobs.ts.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace rumbo {

// Writes COBS(src) to dst (room for n + n/254 + 1 bytes); returns the encoded length.
size_t cobsEncode(const uint8_t* src, size_t n, uint8_t* dst);
// Decodes one block (no delimiter) into dst (room for n bytes); returns the decoded
// length, or -1 when malformed (a zero inside, or a code past the end).
int cobsDecode(const uint8_t* src, size_t n, uint8_t* dst);

}  // namespace rumbo
