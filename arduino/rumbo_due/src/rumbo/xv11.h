// XV-11 frame sync for the LDS relay: finds valid 22-byte frames in the UART byte
// stream (same algorithm and counters as src/serial/xv11/decoder.ts).
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace rumbo {

constexpr size_t kXv11FrameBytes = 22;

uint16_t xv11Checksum(const uint8_t* frame);

class Xv11Sync {
 public:
  // Feeds one byte; returns the 22-byte frame when this byte completed a valid one
  // (valid until the next call), else nullptr.
  const uint8_t* push(uint8_t b);
  uint32_t packets = 0, checksumErrors = 0, skippedBytes = 0;
  size_t pending() const { return len_; }
  // The speed field of the last valid frame [1/64 rpm].
  uint16_t lastRpm64 = 0;

 private:
  const uint8_t* resync();
  uint8_t buf_[kXv11FrameBytes];
  uint8_t out_[kXv11FrameBytes];
  size_t len_ = 0;
};

}  // namespace rumbo
