// Test helper: builds real-format XV-11 frames (what the LDS would send).
#pragma once
#include <cstdint>
#include <vector>

#include "../rumbo_due/src/rumbo/xv11.h"

inline std::vector<uint8_t> xv11Frame(int index, double rpm, const int mm[4]) {
  std::vector<uint8_t> f(22, 0);
  unsigned speed = static_cast<unsigned>(rpm * 64 + 0.5);
  f[0] = 0xFA;
  f[1] = static_cast<uint8_t>(0xA0 + index);
  f[2] = static_cast<uint8_t>(speed & 0xFF);
  f[3] = static_cast<uint8_t>(speed >> 8);
  for (int k = 0; k < 4; k++) {
    bool invalid = mm[k] < 0;
    int d = invalid ? 0x35 : mm[k];
    f[4 + 4 * k] = static_cast<uint8_t>(d & 0xFF);
    f[5 + 4 * k] = static_cast<uint8_t>(((d >> 8) & 0x3F) | (invalid ? 0x80 : 0));
    f[6 + 4 * k] = invalid ? 0 : 200;
    f[7 + 4 * k] = 0;
  }
  uint16_t c = rumbo::xv11Checksum(f.data());
  f[20] = static_cast<uint8_t>(c & 0xFF);
  f[21] = static_cast<uint8_t>(c >> 8);
  return f;
}
