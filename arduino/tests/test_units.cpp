// Small units of the core at their edges: the USB transmit queue and the LDS motor's PI loop.
#include <vector>

#include "../rumbo_due/src/rumbo/motor_pi.h"
#include "../rumbo_due/src/rumbo/tx_queue.h"
#include "check.h"

using namespace rumbo;

namespace {
// A USB port that takes at most `room` bytes per write call, and `perCall` per write.
struct Sink : ByteSink {
  size_t room = 0, perCall = SIZE_MAX;
  std::vector<uint8_t> got;
  size_t availableForWrite() override { return room; }
  size_t write(const uint8_t* d, size_t n) override {
    size_t k = n < perCall ? n : perCall;
    got.insert(got.end(), d, d + k);
    room -= k;
    return k;
  }
};
}  // namespace

TEST(tx_queue_takes_whole_frames_up_to_exactly_its_size) {
  TxQueue q;
  std::vector<uint8_t> a(TxQueue::kBytes - 10, 0x11);
  CHECK(q.push(a.data(), a.size()));
  uint8_t b[11] = {};
  CHECK(!q.push(b, 11));  // one byte too many: refused whole, counted
  CHECK_EQ(q.dropped, 1u);
  CHECK_EQ(q.used(), TxQueue::kBytes - 10);
  CHECK(q.push(b, 10));  // exactly fills it
  CHECK_EQ(q.used(), TxQueue::kBytes);
  CHECK_EQ(q.dropped, 1u);
  CHECK(!q.push(b, 1));
  CHECK_EQ(q.dropped, 2u);
  // Full to the byte: what drains is exactly what went in, the oldest byte untouched.
  Sink s;
  s.room = 2 * TxQueue::kBytes;
  q.drain(s);
  CHECK_EQ(s.got.size(), TxQueue::kBytes);
  CHECK_EQ(s.got.front(), 0x11);
  CHECK_EQ(s.got[TxQueue::kBytes - 11], 0x11);
  CHECK_EQ(s.got[TxQueue::kBytes - 10], 0x00);
  CHECK_EQ(q.used(), 0u);
  // A port with room for exactly one byte gets that byte.
  const uint8_t two[2] = {0x31, 0x32};
  CHECK(q.push(two, 2));
  Sink one;
  one.room = 1;
  q.drain(one);
  CHECK_EQ(one.got.size(), 1u);
  CHECK_EQ(q.used(), 1u);
}

TEST(tx_queue_writes_only_what_the_port_takes_and_keeps_byte_order_across_the_wrap) {
  TxQueue q;
  Sink s;
  std::vector<uint8_t> first(TxQueue::kBytes - 3);
  for (size_t i = 0; i < first.size(); i++) first[i] = static_cast<uint8_t>(i);
  CHECK(q.push(first.data(), first.size()));
  s.room = 0;
  q.drain(s);  // the host is not reading: nothing written, nothing lost
  CHECK(s.got.empty());
  CHECK_EQ(q.used(), first.size());
  s.room = first.size() - 5;
  q.drain(s);
  CHECK_EQ(s.got.size(), first.size() - 5);
  CHECK_EQ(q.used(), 5u);
  // This frame wraps round the end of the ring.
  const uint8_t wrap[8] = {0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6, 0xA7, 0xA8};
  CHECK(q.push(wrap, 8));
  s.room = 1000;
  s.perCall = 3;  // a port that takes a few bytes per call
  q.drain(s);
  CHECK_EQ(q.used(), 0u);
  CHECK_EQ(s.got.size(), first.size() + 8);
  bool same = true;
  for (size_t i = 0; i < first.size(); i++) same = same && s.got[i] == first[i];
  for (size_t i = 0; i < 8; i++) same = same && s.got[first.size() + i] == wrap[i];
  CHECK(same);
}

TEST(motor_pi_stops_at_zero_target_and_saturates_without_winding_up) {
  MotorPi pi;
  CHECK_EQ(pi.update(0, 0, 0.01f), 0);
  CHECK_EQ(pi.update(-5, 0, 0.01f), 0);
  // Feed-forward alone at zero error: 0.55 · 300 = 165.
  CHECK_EQ(pi.update(300, 300, 0.01f), 165);
  // Far below target for a long time: the output saturates at 255, and the integrator does
  // not wind up, so reaching the target brings the duty straight back near feed-forward.
  MotorPi w;
  for (int i = 0; i < 1000; i++) CHECK_EQ(w.update(300, 0, 0.01f), 255);
  int back = w.update(300, 300, 0.01f);
  CHECK(back >= 165 && back < 200);
  // Far above target: clamps at 0, same rule the other way.
  MotorPi over;
  for (int i = 0; i < 1000; i++) CHECK_EQ(over.update(10, 400, 0.01f), 0);
  int down = over.update(10, 10, 0.01f);
  CHECK(down <= 6 && down >= 0);
  // Integral action: a steady error of 10 rpm raises the duty by ki·e·dt per step.
  // 165 feed-forward + 0.4 · 10 + 1.0 · (0 + 1) = 170, then the integrator holds 1 rpm·s: 171.
  MotorPi i1;
  CHECK_EQ(i1.update(300, 290, 0.1f), 170);
  CHECK_EQ(i1.update(300, 290, 0.1f), 171);
  // A zero target resets the integrator.
  i1.update(0, 0, 0.1f);
  CHECK_EQ(i1.update(300, 300, 0.01f), 165);
  // Rounds to nearest: 0.55 · 301 = 165.55 → 166.
  MotorPi r;
  CHECK_EQ(r.update(301, 301, 0.0f), 166);
  // Any positive target runs the motor: 1 rpm is 0.55 counts, rounded to 1.
  CHECK_EQ(r.update(1, 1, 0.0f), 1);
}
