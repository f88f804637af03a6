// Non-blocking output to the USB port. SerialUSB.write blocks when the host stops
// reading; this queue only ever writes what availableForWrite() says fits, and accepts
// whole frames or drops them (counted), so what does reach the host stays decodable.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace rumbo {

class ByteSink {
 public:
  virtual size_t availableForWrite() = 0;
  virtual size_t write(const uint8_t* data, size_t n) = 0;

 protected:
  ~ByteSink() = default;
};

class TxQueue {
 public:
  // 4 KB: 0.2 s of LDS relay at full rate, enough to ride out host scheduling hiccups.
  static constexpr size_t kBytes = 4096;
  // Queues a whole frame; false (and dropped++) when it does not fit.
  bool push(const uint8_t* data, size_t n);
  // Writes as much as the sink takes right now, never more.
  void drain(ByteSink& sink);
  size_t used() const { return used_; }
  uint32_t dropped = 0;

 private:
  uint8_t buf_[kBytes];
  size_t head_ = 0, used_ = 0;
};

}  // namespace rumbo
