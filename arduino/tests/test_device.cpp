// The device as the host sees it: watchdog, stale DRIVEs, non-blocking output, the LDS
// relay and the LDS motor loop settling at 300 rpm on a simulated motor.
#include <cmath>
#include <cstring>

#include "../rumbo_due/src/rumbo/device.h"
#include "check.h"
#include "device_rig.h"
#include "xv11_encode.h"

using namespace rumbo;

TEST(device_says_hello_with_its_parameters) {
  Rig r;
  r.run(1000);
  auto m = r.received();
  CHECK(!m.empty() && m[0].type == MSG_HELLO);
  if (!m.empty()) {
    CHECK_EQ(m[0].f[HELLO_PROTOCOL], kProtocolVersion);
    CHECK_EQ(m[0].f[HELLO_WHEEL_RADIUS_UM], 35000);
    CHECK_EQ(m[0].f[HELLO_MICROSTEPS], 16);
  }
}

TEST(watchdog_stops_the_wheels_within_300ms_of_the_last_command) {
  Rig r;
  r.drive(1, 300000, 300000);  // full speed
  for (int i = 0; i < 10; i++) {  // host alive for 1 s: heartbeats every 100 ms
    r.run(100000);
    r.heartbeat(static_cast<uint32_t>(i));
  }
  CHECK_EQ(r.dev.watchdog(), WD_OK);
  CHECK(r.dev.left().speedQ() == r.dev.speedQ(300000));
  // The host goes silent now.
  int32_t posAtSilence = r.dev.left().position();
  r.run(190000);
  CHECK_EQ(r.dev.watchdog(), WD_OK);  // not yet
  r.run(110000);                      // 300 ms after the last heartbeat
  CHECK_EQ(r.dev.watchdog(), WD_TRIPPED);
  CHECK_EQ(r.dev.left().speedQ(), 0);
  CHECK_EQ(r.dev.right().speedQ(), 0);
  CHECK_EQ(r.dev.counters().watchdogTrips, 1u);
  int32_t stoppedAt = r.dev.left().position();
  r.run(500000);
  CHECK_EQ(r.dev.left().position(), stoppedAt);
  CHECK(stoppedAt > posAtSilence);
  // STATUS tells the host.
  auto m = r.received();
  bool sawTripped = false;
  for (auto& x : m)
    if (x.type == MSG_STATUS && x.f[STATUS_WATCHDOG] == WD_TRIPPED) sawTripped = true;
  CHECK(sawTripped);
  // A new DRIVE (even with a restarted sequence) revives it.
  r.drive(0, 100000, 100000);
  r.run(50000);
  CHECK_EQ(r.dev.watchdog(), WD_OK);
  CHECK(r.dev.left().speedQ() > 0);
}

TEST(heartbeats_alone_keep_the_watchdog_happy_and_are_echoed) {
  Rig r;
  r.drive(1, 100000, 100000);
  for (int i = 0; i < 30; i++) {
    r.run(150000);
    r.heartbeat(1000 + static_cast<uint32_t>(i));
  }
  r.run(2000);
  CHECK_EQ(r.dev.watchdog(), WD_OK);
  CHECK_EQ(r.dev.counters().watchdogTrips, 0u);
  int echoes = 0;
  for (auto& x : r.received())
    if (x.type == MSG_ECHO) echoes++;
  CHECK_EQ(echoes, 30);
}

TEST(stale_drives_are_dropped) {
  Rig r;
  r.drive(10, 100000, 100000);
  r.run(10000);
  r.drive(9, -200000, -200000);      // older: dropped
  r.drive(10, -200000, -200000);     // repeated: dropped
  r.run(10000);
  CHECK_EQ(r.dev.counters().staleDrives, 2u);
  CHECK(r.dev.left().targetQ() == r.dev.speedQ(100000));
  r.drive(11, 50000, 60000);
  CHECK(r.dev.left().targetQ() == r.dev.speedQ(50000));
  CHECK_EQ(r.dev.counters().staleDrives, 2u);
}

TEST(drive_sequence_wraps_around) {
  Rig r;
  r.drive(65534, 1000, 1000);
  r.drive(65535, 1500, 1500);
  r.drive(0, 2000, 2000);  // 65535 → 0 is newer
  r.drive(65535, 9000, 9000);  // and now 65535 is old
  CHECK(r.dev.right().targetQ() == r.dev.speedQ(2000));
  CHECK_EQ(r.dev.counters().staleDrives, 1u);
}

TEST(output_is_dropped_and_counted_when_the_host_is_not_reading) {
  Rig r;
  r.host.room = 0;  // host stopped reading
  int mm[4] = {1000, 1100, 1200, 1300};
  for (int i = 0; i < 3000; i++) {  // 6.6 s of LDS frames at 450 frames/s, never blocking
    auto f = xv11Frame(i % 90, 300, mm);
    for (uint8_t b : f) r.dev.onLdsByte(b, r.now);
    r.run(2225);
  }
  CHECK(r.dev.tx().dropped > 100);
  CHECK(r.dev.tx().used() <= TxQueue::kBytes);
  CHECK(r.host.got.empty());
  // The host reads again: what arrives is whole, decodable frames, and STATUS counts the drops.
  r.host.room = 1 << 20;
  r.run(400000);
  auto m = r.received();
  CHECK(!m.empty());
  uint32_t reported = 0;
  for (auto& x : m)
    if (x.type == MSG_STATUS) reported = static_cast<uint32_t>(x.f[STATUS_TX_DROPPED]);
  CHECK(reported > 100);
}

TEST(lds_frames_are_relayed_byte_for_byte_in_order) {
  Rig r;
  std::vector<uint8_t> sent;
  int mm[4] = {500, -1, 2500, 16383};
  for (int i = 0; i < 90; i++) {
    auto f = xv11Frame(i, 301, mm);
    // Garbage between frames must not reach the host.
    r.dev.onLdsByte(0x12, r.now);
    for (uint8_t b : f) r.dev.onLdsByte(b, r.now);
    sent.insert(sent.end(), f.begin(), f.end());
    r.run(2000);
  }
  r.run(50000);
  std::vector<uint8_t> relayed;
  // Keep the LDS bytes while the decoder's buffer is valid (inside the callback).
  struct K {
    std::vector<uint8_t>* out;
  } k{&relayed};
  LinkDecoder d(
      [](void* c, const Message& m) {
        if (m.type == MSG_LDS) static_cast<K*>(c)->out->insert(static_cast<K*>(c)->out->end(), m.lds, m.lds + m.ldsLen);
      },
      &k);
  d.push(r.host.got.data(), r.host.got.size());
  CHECK(relayed == sent);
  CHECK_EQ(r.dev.lds().skippedBytes, 90u);
}

TEST(lds_motor_pi_settles_at_300rpm_on_a_simulated_motor) {
  Rig r;
  // Motor: first order, τ = 0.4 s, 1.6 rpm per PWM count; the LDS reports its speed in
  // each frame (90 frames per turn), with ±2 rpm of measurement noise.
  double rpm = 0, angle = 0;
  TestRng rng(3);
  int frame = 0;
  double maxRpm = 0;
  std::vector<double> tail;
  const double dt = 0.0005;
  for (int i = 0; i < static_cast<int>(6.0 / dt); i++) {
    double t = i * dt;
    rpm += (1.6 * r.host.pwm - rpm) / 0.4 * dt;
    maxRpm = std::fmax(maxRpm, rpm);
    angle += rpm / 60.0 * 360.0 * dt;
    while (angle >= 4.0) {  // one frame per 4°
      angle -= 4.0;
      int mm[4] = {1000, 1000, 1000, 1000};
      double noisy = rpm + (static_cast<double>(rng.below(401)) - 200) / 100.0;
      auto f = xv11Frame(frame++ % 90, noisy < 0 ? 0 : noisy, mm);
      for (uint8_t b : f) r.dev.onLdsByte(b, r.now);
    }
    r.heartbeat(0);
    r.run(500);
    if (t > 3.0) tail.push_back(rpm);
  }
  double lo = 1e9, hi = -1e9;
  for (double x : tail) {
    lo = std::fmin(lo, x);
    hi = std::fmax(hi, x);
  }
  std::printf("    pi: rpm after 3 s in [%.1f, %.1f], peak %.1f, pwm %u\n", lo, hi, maxRpm, r.host.pwm);
  CHECK(lo > 297 && hi < 303);
  CHECK(maxRpm < 330);
}

// docs/link-protocol.md "Rates": ODOM every 20 ms, STATUS every 200 ms, HELLO every 1 s while
// no host is alive (none once one is), LDS as batches of 3 frames, a partial batch after 20 ms;
// device sequence numbers count up by one per message.
TEST(messages_come_at_their_documented_rates_with_consecutive_seq) {
  Rig r;
  r.run(3000000);  // 3 s, no host
  auto m = r.received();
  auto count = [&](uint8_t type) {
    int n = 0;
    for (auto& x : m) n += x.type == type;
    return n;
  };
  // Exactly: a period late by one 1 ms poll would lose the last of each.
  CHECK_EQ(count(MSG_ODOM), 150);
  CHECK_EQ(count(MSG_STATUS), 15);
  CHECK_EQ(count(MSG_HELLO), 4);  // at boot, then at 1, 2 and 3 s
  bool consecutive = true;
  for (size_t i = 1; i < m.size(); i++) consecutive = consecutive && m[i].seq == static_cast<uint16_t>(m[i - 1].seq + 1);
  CHECK(consecutive);
  // ODOM times step by the period.
  std::vector<int64_t> odomT;
  for (auto& x : m)
    if (x.type == MSG_ODOM) odomT.push_back(x.f[ODOM_DEVICE_TIME_US]);
  bool even = odomT.size() > 2;
  for (size_t i = 1; i < odomT.size(); i++) even = even && odomT[i] - odomT[i - 1] == 20000;
  CHECK(even);
  // With a host alive (heartbeats every 100 ms): one HELLO on first contact, then none.
  r.host.got.clear();
  for (int k = 0; k < 20; k++) {
    r.heartbeat(k);
    r.run(100000);
  }
  m = r.received();
  CHECK_EQ(count(MSG_HELLO), 1);
  CHECK(count(MSG_ECHO) == 20);
  // LDS: two frames are held until 20 ms after the first, then sent as one message.
  r.host.got.clear();
  const int mm[4] = {500, 600, 700, 800};
  for (int i = 0; i < 2; i++)
    for (uint8_t b : xv11Frame(i, 300, mm)) r.dev.onLdsByte(b, r.now);
  r.run(15000);
  m = r.received();
  CHECK_EQ(count(MSG_LDS), 0);
  r.run(10000);
  m = r.received();
  CHECK_EQ(count(MSG_LDS), 1);
  for (auto& x : m)
    if (x.type == MSG_LDS) CHECK_EQ(x.ldsLen, 44);
  // Three frames go at once.
  r.host.got.clear();
  for (int i = 0; i < 3; i++)
    for (uint8_t b : xv11Frame(i, 300, mm)) r.dev.onLdsByte(b, r.now);
  r.run(1000);
  m = r.received();
  CHECK_EQ(count(MSG_LDS), 1);
}
