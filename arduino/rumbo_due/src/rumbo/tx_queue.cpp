#include "tx_queue.h"

namespace rumbo {

bool TxQueue::push(const uint8_t* data, size_t n) {
  if (n > kBytes - used_) {
    dropped++;
    return false;
  }
  size_t tail = (head_ + used_) % kBytes;
  for (size_t i = 0; i < n; i++) buf_[(tail + i) % kBytes] = data[i];
  used_ += n;
  return true;
}

void TxQueue::drain(ByteSink& sink) {
  while (used_ > 0) {
    size_t room = sink.availableForWrite();
    if (room == 0) return;
    size_t run = kBytes - head_;
    if (run > used_) run = used_;
    if (run > room) run = room;
    size_t wrote = sink.write(buf_ + head_, run);
    if (wrote == 0) return;
    head_ = (head_ + wrote) % kBytes;
    used_ -= wrote;
  }
}

}  // namespace rumbo
