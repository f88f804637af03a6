// The device at the edges of what docs/link-protocol.md promises: a wheel command's step rate
// and direction, SET's ranges at their ends, the watchdog and the stalled-loop stop at their
// exact times, the LDS relay's partial batches, the LDS motor loop's period and the speed
// STATUS reports, uptime, and the counters the Virtual robot shows.
#include <cmath>

#include "check.h"
#include "device_rig.h"
#include "xv11_encode.h"

namespace {

// The thesis robot (DeviceConfig's defaults): 200 steps/rev, 1/16 microsteps, r = 35 mm.
// A wheel speed [µm/s] as the step generator's q4 rate, worked out here, not by the device.
int32_t expectedQ(double umPerS) {
  double q = umPerS * 200 * 16 / (2 * M_PI * 35000) * StepGenerator::kQ;
  return static_cast<int32_t>(std::lround(q));
}

int countType(const std::vector<Message>& m, uint8_t type) {
  int n = 0;
  for (auto& x : m) n += x.type == type;
  return n;
}

const Message* lastOf(const std::vector<Message>& m, uint8_t type) {
  const Message* out = nullptr;
  for (auto& x : m)
    if (x.type == type) out = &x;
  return out;
}

}  // namespace

TEST(a_wheel_command_is_its_step_rate_rounded_to_nearest_and_its_sign_the_direction) {
  // Each speed's q4 rate has a different fractional part (0.70, 0.82, 0.17, 0.38, 0.28):
  // rounding half up, half down or towards zero gives a different rate for one of them.
  const int32_t speeds[] = {3, 1000, 12345, 123457, 300000};
  for (int32_t v : speeds) {
    Rig r;
    r.drive(1, v, -v);
    CHECK_EQ(r.dev.left().targetQ(), expectedQ(v));
    CHECK_EQ(r.dev.right().targetQ(), -expectedQ(v));
  }
  CHECK_EQ(expectedQ(3), 1);  // 3 µm/s is 0.7 q4: still a (very slow) motion, not 0
  // At 0.3 m/s for a second after the ramp, each wheel makes the steps that speed asks for
  // (69846 q4 = 4365.4 steps/s), forward on the left and backward on the right.
  Rig r;
  r.drive(1, 300000, -300000);
  for (int i = 0; i < 10; i++) {
    r.run(100000);
    r.heartbeat(static_cast<uint32_t>(i));
  }
  CHECK_EQ(r.dev.left().speedQ(), expectedQ(300000));
  int32_t l0 = r.dev.left().position(), r0 = r.dev.right().position();
  for (int i = 0; i < 10; i++) {
    r.run(100000);
    r.heartbeat(static_cast<uint32_t>(i));
  }
  double perS = expectedQ(300000) / static_cast<double>(StepGenerator::kQ);
  CHECK(std::fabs((r.dev.left().position() - l0) - perS) <= 1.0);
  CHECK(std::fabs((r.dev.right().position() - r0) + perS) <= 1.0);
}

TEST(a_host_that_comes_back_with_a_heartbeat_first_may_restart_its_drive_sequence) {
  Rig r;
  r.drive(500, 100000, 100000);
  r.run(300000);  // the host goes away: the watchdog trips
  CHECK_EQ(r.dev.watchdog(), WD_TRIPPED);
  r.heartbeat(7);  // a new session, heartbeat first
  CHECK_EQ(r.dev.watchdog(), WD_OK);
  r.drive(0, 50000, 60000);  // its DRIVE sequence starts again at 0: obeyed, not stale
  CHECK_EQ(r.dev.counters().staleDrives, 0u);
  CHECK_EQ(r.dev.left().targetQ(), expectedQ(50000));
  CHECK_EQ(r.dev.right().targetQ(), expectedQ(60000));
  // Within a session the sequence does matter.
  r.drive(0, 10000, 10000);
  CHECK_EQ(r.dev.counters().staleDrives, 1u);
  CHECK_EQ(r.dev.left().targetQ(), expectedQ(50000));
}

TEST(the_counters_the_virtual_robot_shows_count_drives_and_heartbeats) {
  Rig r;
  for (uint16_t s = 1; s <= 5; s++) r.drive(s, 1000, 1000);
  r.drive(3, 1000, 1000);  // stale: not a drive
  for (int i = 0; i < 4; i++) r.heartbeat(static_cast<uint32_t>(i));
  CHECK_EQ(r.dev.counters().drives, 5u);
  CHECK_EQ(r.dev.counters().staleDrives, 1u);
  CHECK_EQ(r.dev.counters().heartbeats, 4u);
}

TEST(set_takes_lds_speeds_and_ramps_at_both_ends_of_its_ranges_and_refuses_one_past) {
  struct Case {
    int64_t rpm, accel;
    uint8_t refusal;  // REFUSAL_NONE: taken
  };
  const Case cases[] = {
      {kMinSetLdsRpm, 500, REFUSAL_NONE},      {kMaxSetLdsRpm, 500, REFUSAL_NONE},
      {0, 500, REFUSAL_NONE},                  {kMinSetLdsRpm - 1, 500, REFUSAL_LDS_RPM},
      {kMaxSetLdsRpm + 1, 500, REFUSAL_LDS_RPM}, {1, 500, REFUSAL_LDS_RPM},
      {300, kMinSetAccelMmS2, REFUSAL_NONE},   {300, kMaxSetAccelMmS2, REFUSAL_NONE},
      {300, kMinSetAccelMmS2 - 1, REFUSAL_ACCEL}, {300, kMaxSetAccelMmS2 + 1, REFUSAL_ACCEL},
  };
  for (const Case& c : cases) {
    Rig r;
    r.set(c.rpm, c.accel);
    r.run(200000);  // the next periodic STATUS
    auto m = r.received();
    const Message* st = lastOf(m, MSG_STATUS);
    CHECK(st != nullptr);
    if (!st) continue;
    bool taken = c.refusal == REFUSAL_NONE;
    CHECK_EQ(st->f[STATUS_SET_REFUSALS], taken ? 0 : 1);
    CHECK_EQ(st->f[STATUS_LAST_REFUSAL], c.refusal);
    // A refused SET changes nothing: the LDS target stays at the build's 300 rpm.
    CHECK_EQ(st->f[STATUS_LDS_TARGET_RPM], taken ? c.rpm : 300);
  }
}

TEST(the_watchdog_trips_on_the_first_poll_more_than_200ms_after_the_last_heartbeat) {
  Rig r;
  r.run(10000);
  r.drive(1, 100000, 100000);
  r.run(200000);  // exactly 200 ms of silence: still fine
  CHECK_EQ(r.dev.watchdog(), WD_OK);
  CHECK_EQ(r.dev.left().stopping(), false);
  r.run(1000);  // 201 ms
  CHECK_EQ(r.dev.watchdog(), WD_TRIPPED);
  CHECK(r.dev.left().stopping() && r.dev.right().stopping());
}

TEST(the_step_interrupt_stops_the_wheels_when_loop_has_not_run_for_40ms) {
  Rig r;
  r.drive(1, 200000, 200000);
  r.run(100000);  // ends on a loop() pass
  const uint32_t ticks = kLoopStallUs / (1000000 / StepGenerator::kTickHz);
  for (uint32_t i = 1; i < ticks; i++) r.dev.stepTick();  // 39.975 ms: loop() is just late
  CHECK(!r.dev.left().stopping());
  CHECK_EQ(r.dev.left().targetQ(), expectedQ(200000));
  r.dev.stepTick();  // 40 ms
  CHECK(r.dev.left().stopping() && r.dev.right().stopping());
  CHECK_EQ(r.dev.left().targetQ(), 0);
  r.host.got.clear();
  r.dev.poll(r.now + 40000);  // loop() comes back: it counts the stall and says so at once
  CHECK_EQ(r.dev.counters().loopStalls, 1u);
  CHECK_EQ(countType(r.received(), MSG_STATUS), 1);
}

TEST(a_partial_lds_batch_goes_on_the_first_poll_more_than_20ms_after_its_first_frame) {
  Rig r;
  const int mm[4] = {500, 600, 700, 800};
  r.run(100000);
  // One frame alone.
  for (uint8_t b : xv11Frame(0, 300, mm)) r.dev.onLdsByte(b, r.now);
  r.host.got.clear();
  r.run(20000);
  CHECK_EQ(countType(r.received(), MSG_LDS), 0);
  r.run(1000);
  auto m = r.received();
  CHECK_EQ(countType(m, MSG_LDS), 1);
  const Message* lds = lastOf(m, MSG_LDS);
  if (lds) CHECK_EQ(lds->ldsLen, kXv11FrameBytes);
  // Two frames 15 ms apart: the clock runs from the first.
  r.run(50000);
  r.host.got.clear();
  uint32_t first = r.now;
  for (uint8_t b : xv11Frame(1, 300, mm)) r.dev.onLdsByte(b, r.now);
  r.run(15000);
  for (uint8_t b : xv11Frame(2, 300, mm)) r.dev.onLdsByte(b, r.now);
  r.run(6000);  // 21 ms after the first
  m = r.received();
  CHECK_EQ(countType(m, MSG_LDS), 1);
  lds = lastOf(m, MSG_LDS);
  if (lds) {
    CHECK_EQ(lds->ldsLen, 2 * kXv11FrameBytes);
    CHECK_EQ(lds->f[LDS_DEVICE_TIME_US], first + 15000);  // stamped with its last frame
  }
}

TEST(the_lds_motor_duty_is_set_every_50ms_and_status_reports_the_speed_the_lds_last_gave) {
  Rig r;
  r.run(1000000);
  CHECK_EQ(r.host.pwmWrites, 20);
  // A frame at 301 rpm (19264 in the LDS's 1/64 rpm) at t = 1 s, then silence.
  const int mm[4] = {500, 600, 700, 800};
  for (uint8_t b : xv11Frame(0, 301, mm)) r.dev.onLdsByte(b, r.now);
  r.host.got.clear();
  r.run(200000);  // 200 ms of silence: the speed still stands
  const Message* st = lastOf(r.received(), MSG_STATUS);
  CHECK(st != nullptr);
  if (st) CHECK_EQ(st->f[STATUS_LDS_RPM64], 19264);
  r.host.got.clear();
  r.run(200000);  // more than 200 ms: the motor is taken to be stopped
  auto m = r.received();
  st = lastOf(m, MSG_STATUS);
  CHECK(st != nullptr);
  if (st) CHECK_EQ(st->f[STATUS_LDS_RPM64], 0);
  CHECK_EQ(r.host.pwmWrites, 28);
}

TEST(hello_carries_the_milliseconds_since_boot_whatever_the_loop_rate) {
  Rig r;
  r.run(3000000);  // no host: HELLO at boot and every second
  std::vector<int64_t> up;
  for (auto& x : r.received())
    if (x.type == MSG_HELLO) up.push_back(x.f[HELLO_UPTIME_MS]);
  CHECK_EQ(up.size(), 4u);
  if (up.size() == 4) {
    CHECK_EQ(up[0], 0);
    CHECK_EQ(up[1], 1000);
    CHECK_EQ(up[2], 2000);
    CHECK_EQ(up[3], 3000);
  }
  // loop() passes at an uneven 1.337 ms: the sub-millisecond remainders add up.
  uint32_t t = r.now;
  for (int i = 0; i < 1000; i++) r.dev.poll(t += 1337);
  CHECK_EQ(r.dev.uptimeMs(), 3000u + 1337u);
}
