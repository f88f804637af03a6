#include "cobs.h"

namespace rumbo {

size_t cobsEncode(const uint8_t* src, size_t n, uint8_t* dst) {
  size_t codeAt = 0, o = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < n; i++) {
    if (src[i] == 0) {
      dst[codeAt] = code;
      codeAt = o++;
      code = 1;
      continue;
    }
    dst[o++] = src[i];
    if (++code == 0xFF) {
      dst[codeAt] = code;
      if (i == n - 1) return o;
      codeAt = o++;
      code = 1;
    }
  }
  dst[codeAt] = code;
  return o;
}

int cobsDecode(const uint8_t* src, size_t n, uint8_t* dst) {
  size_t i = 0, o = 0;
  while (i < n) {
    uint8_t code = src[i++];
    if (code == 0) return -1;
    size_t stop = i + code - 1;
    if (stop > n) return -1;
    while (i < stop) {
      if (src[i] == 0) return -1;
      dst[o++] = src[i++];
    }
    if (code != 0xFF && i < n) dst[o++] = 0;
  }
  return static_cast<int>(o);
}

}  // namespace rumbo
