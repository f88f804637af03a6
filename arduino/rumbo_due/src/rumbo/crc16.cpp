#include "crc16.h"

namespace rumbo {

// Bitwise rather than a 512-byte table: the Due has time to spare and flash is shared
// with the sketch; frames are at most 247 bytes.
uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; i++) {
    crc ^= static_cast<uint16_t>(data[i]) << 8;
    for (int k = 0; k < 8; k++) crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021) : static_cast<uint16_t>(crc << 1);
  }
  return crc;
}

}  // namespace rumbo
