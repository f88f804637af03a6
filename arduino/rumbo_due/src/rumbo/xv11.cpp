#include "xv11.h"

#include <string.h>

namespace rumbo {

uint16_t xv11Checksum(const uint8_t* f) {
  uint32_t c = 0;
  for (int i = 0; i < 10; i++) c = (c << 1) + static_cast<uint32_t>(f[2 * i] | (f[2 * i + 1] << 8));
  return static_cast<uint16_t>(((c & 0x7FFF) + (c >> 15)) & 0x7FFF);
}

const uint8_t* Xv11Sync::push(uint8_t b) {
  if (len_ == 0) {
    if (b == 0xFA)
      buf_[len_++] = b;
    else
      skippedBytes++;
    return nullptr;
  }
  if (len_ == 1 && (b < 0xA0 || b > 0xF9)) {
    skippedBytes++;
    len_ = 0;
    return push(b);
  }
  buf_[len_++] = b;
  if (len_ < kXv11FrameBytes) return nullptr;
  if (xv11Checksum(buf_) == static_cast<uint16_t>(buf_[20] | (buf_[21] << 8))) {
    packets++;
    len_ = 0;
    memcpy(out_, buf_, kXv11FrameBytes);
    lastRpm64 = static_cast<uint16_t>(out_[2] | (out_[3] << 8));
    return out_;
  }
  checksumErrors++;
  return resync();
}

// Skip the bad frame's start byte and re-examine the rest from the next 0xFA. A frame
// can complete during the rescan only if the rescan ends exactly on its last byte.
const uint8_t* Xv11Sync::resync() {
  size_t next = 1;
  while (next < kXv11FrameBytes && buf_[next] != 0xFA) next++;
  skippedBytes += next;
  uint8_t rest[kXv11FrameBytes];
  size_t n = kXv11FrameBytes - next;
  memcpy(rest, buf_ + next, n);
  len_ = 0;
  const uint8_t* got = nullptr;
  for (size_t i = 0; i < n; i++) got = push(rest[i]);
  return got;
}

}  // namespace rumbo
