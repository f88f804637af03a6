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
  // The frame's last byte goes at the next drain, not when another frame comes.
  one.room = 10;
  q.drain(one);
  CHECK_EQ(one.got.size(), 2u);
  CHECK_EQ(one.got.back(), 0x32);
  CHECK_EQ(q.used(), 0u);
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

// Anti-windup at its exact edges, with gains that keep the arithmetic exact in float
// (kp = ki = 1, no feed-forward unless said): the integrator holds from the moment the
// duty reaches full (255) or zero, and only for errors that would push it further.
TEST(motor_pi_integrator_holds_exactly_at_full_and_zero_duty_and_moves_just_inside) {
  const PiGains g = {1.0f, 1.0f, 0.0f};
  // Full duty exactly, error pushing up: not integrated, so a zero error next gives 0.
  MotorPi full(g);
  CHECK_EQ(full.update(300, 130, 0.5f), 255);  // 170 + 1 · (0 + 85) = 255.0
  CHECK_EQ(full.update(300, 300, 0.0f), 0);
  // Zero duty exactly, error pushing down: not integrated either.
  MotorPi zero(g);
  CHECK_EQ(zero.update(300, 200, 0.5f), 150);  // 100 + 50; integrator 50
  CHECK_EQ(zero.update(300, 325, 1.0f), 0);    // -25 + (50 - 25) = 0.0
  CHECK_EQ(zero.update(300, 300, 0.0f), 50);
  // Just above zero duty (1.0), pushing down: still inside the range, integrated.
  MotorPi low(g);
  CHECK_EQ(low.update(300, 296, 1.0f), 8);  // 4 + 4; integrator 4
  CHECK_EQ(low.update(300, 301, 2.0f), 1);  // -1 + (4 - 2) = 1.0; integrator 2
  CHECK_EQ(low.update(300, 300, 0.0f), 2);
  // Saturated high with a small error (0.5 rpm) pushing up: held.
  MotorPi small(g);
  CHECK_EQ(small.update(300, 299, 253.0f), 254);  // 1 + 253; integrator 253
  CHECK_EQ(small.update(300, 299.5f, 2.0f), 255);  // 0.5 + 254 = 254.5 < 255: integrator 254
  CHECK_EQ(small.update(300, 299.5f, 2.0f), 255);  // 0.5 + 255 = 255.5: held at 254
  CHECK_EQ(small.update(300, 300, 0.0f), 254);
  // Below zero duty with a small error (1 rpm) pushing up: integrated (it helps). The
  // integrator went negative while a higher target's feed-forward kept the duty positive.
  MotorPi rising({1.0f, 1.0f, 1.0f});
  CHECK_EQ(rising.update(200, 250, 1.0f), 100);  // 200 - 50 + (0 - 50); integrator -50
  CHECK_EQ(rising.update(200, 260, 1.0f), 30);   // 200 - 60 + (-50 - 60); integrator -110
  CHECK_EQ(rising.update(10, 9, 4.0f), 0);       // 10 + 1 + (-110 + 4) < 0; integrator -106
  CHECK_EQ(rising.update(200, 200, 0.0f), 94);
}
