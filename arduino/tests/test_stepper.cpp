// Step pulses against the DRV8825's timing limits, and the acceleration limit.
#include <cmath>

#include "../rumbo_due/src/rumbo/device.h"
#include "../rumbo_due/src/rumbo/stepper.h"
#include "check.h"

using namespace rumbo;

namespace {

constexpr double kTickUs = 1e6 / StepGenerator::kTickHz;

// Records every pin write with the tick it happened on.
struct Recorder : PinOut {
  struct Ev {
    long tick;
    uint8_t pin;
    bool level;
  };
  std::vector<Ev> ev;
  long tick = 0;
  void write(uint8_t pin, bool level) override { ev.push_back({tick, pin, level}); }
};

constexpr uint8_t STEP = 2, DIR = 5;

// Checks the DRV8825 limits on a recorded pin history (datasheet SLVSA73F, 7.6):
// STEP high ≥ 1.9 µs, STEP low ≥ 1.9 µs, DIR setup ≥ 650 ns before and hold ≥ 650 ns after
// a STEP rising edge. A write in tick k happens at k·25 µs; two writes in the same tick are
// 0 µs apart (the worst case for the ISR).
void checkTiming(const Recorder& r) {
  double lastRise = -1e9, lastFall = -1e9, lastDir = -1e9;
  bool high = false;
  for (auto& e : r.ev) {
    double t = e.tick * kTickUs;
    if (e.pin == STEP && e.level && !high) {
      CHECK(t - lastFall >= 1.9);
      CHECK(t - lastDir >= 0.65);
      lastRise = t;
      high = true;
    } else if (e.pin == STEP && !e.level && high) {
      CHECK(t - lastRise >= 1.9);
      lastFall = t;
      high = false;
    } else if (e.pin == DIR) {
      CHECK(!high);
      CHECK(t - lastRise >= 0.65);
      lastDir = t;
    }
  }
}

}  // namespace

TEST(step_pulses_respect_drv8825_timing_through_reversals_and_top_speed) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  g.setLimits(StepGenerator::kMaxSpeedQ, 400000 * StepGenerator::kQ);  // brutal ramp: worst case
  int32_t targets[] = {StepGenerator::kMaxSpeedQ, -StepGenerator::kMaxSpeedQ, 30 * StepGenerator::kQ, -5 * StepGenerator::kQ, 0};
  for (int32_t t : targets) {
    g.setTarget(t);
    for (int i = 0; i < 20000; i++, r.tick++) g.tick();
  }
  checkTiming(r);
  // It stepped, in both directions, at up to half the tick rate.
  int rises = 0;
  for (auto& e : r.ev) rises += (e.pin == STEP && e.level);
  CHECK(rises > 10000);
}

TEST(position_counts_steps_with_direction) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, true);
  g.setLimits(StepGenerator::kMaxSpeedQ, 100000 * StepGenerator::kQ);
  g.setTarget(1000 * StepGenerator::kQ);
  for (int i = 0; i < 80000; i++, r.tick++) g.tick();
  int32_t fwd = g.position();
  g.setTarget(-1000 * StepGenerator::kQ);
  for (int i = 0; i < 80000; i++, r.tick++) g.tick();
  // Replay the pins as the driver sees them: each rising STEP edge moves one step in the
  // direction DIR says (invertDir: forward is DIR low).
  int32_t replay = 0;
  bool dirHigh = false;
  for (auto& e : r.ev) {
    if (e.pin == DIR) dirHigh = e.level;
    if (e.pin == STEP && e.level) replay += dirHigh ? -1 : 1;
  }
  // 2 s at ~1000 steps/s forward then 2 s backward: about 2000 and back near 0.
  CHECK(fwd > 1900 && fwd <= 2000);
  CHECK(std::abs(g.position()) < 40);
  CHECK_EQ(replay, g.position());
  // invertDir: forward is DIR low.
  bool sawLowDir = false;
  for (auto& e : r.ev)
    if (e.pin == DIR && !e.level) {
      sawLowDir = true;
      break;
    }
  CHECK(sawLowDir);
}

TEST(speed_ramp_never_exceeds_the_acceleration_limit) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  // 0.5 m/s² at r = 35 mm and 3200 steps/rev: 7276 steps/s².
  const int32_t accelQ = 7276 * StepGenerator::kQ;
  const int32_t topQ = 4365 * StepGenerator::kQ;  // 0.3 m/s
  g.setLimits(topQ, accelQ);
  g.setTarget(topQ);
  int32_t prev = 0;
  long reachedAt = -1;
  for (long i = 1; i <= StepGenerator::kTickHz; i++) {
    g.tick();
    // Per tick the speed moves by at most accel/kTickHz (+1 q4 unit of rounding).
    CHECK(g.speedQ() - prev <= accelQ / static_cast<int32_t>(StepGenerator::kTickHz) + 1);
    CHECK(g.speedQ() >= prev);
    prev = g.speedQ();
    if (reachedAt < 0 && g.speedQ() == topQ) reachedAt = i;
  }
  // 4365 / 7276 = 0.6 s to top speed.
  double t = static_cast<double>(reachedAt) / StepGenerator::kTickHz;
  CHECK(t > 0.59 && t < 0.61);
  // Reversal from full speed ramps through zero at the same limit (1.2 s).
  g.setTarget(-topQ);
  long ticks = 0;
  while (g.speedQ() != -topQ && ticks < 2 * static_cast<long>(StepGenerator::kTickHz)) {
    g.tick();
    ticks++;
  }
  double rev = static_cast<double>(ticks) / StepGenerator::kTickHz;
  CHECK(rev > 1.19 && rev < 1.21);
}

TEST(commands_above_the_speed_limit_are_clamped) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  g.setLimits(1000 * StepGenerator::kQ, 1000000 * StepGenerator::kQ);
  g.setTarget(5000 * StepGenerator::kQ);
  CHECK_EQ(g.targetQ(), 1000 * StepGenerator::kQ);
  g.setTarget(-5000 * StepGenerator::kQ);
  CHECK_EQ(g.targetQ(), -1000 * StepGenerator::kQ);
}

TEST(the_stop_ramp_is_fixed_no_limit_change_or_zero_target_slows_it) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  const int32_t v = 4000 * StepGenerator::kQ;        // ~0.27 m/s at 1/16 stepping
  const int32_t stopQ = 60000 * StepGenerator::kQ;   // the fixed stop ramp
  g.setStopDecel(stopQ);
  g.setLimits(StepGenerator::kMaxSpeedQ, 8000 * StepGenerator::kQ);
  auto tick = [&]() {
    g.tick();
    r.tick++;
  };
  g.setTarget(v);
  for (int i = 0; i < 40000; i++) tick();
  CHECK_EQ(g.speedQ(), v);
  // STOP, then every way a host used to weaken it: a flat normal ramp, a zero one, DRIVE(0).
  g.stop();
  g.setLimits(StepGenerator::kMaxSpeedQ, 0);
  g.setTarget(0);
  g.setLimits(StepGenerator::kMaxSpeedQ, 1);
  int ticks = 0;
  while (g.speedQ() != 0 && ticks < 400000) {
    tick();
    ticks++;
  }
  // v / stop ramp = 4000 / 60000 s = 67 ms = 2667 ticks.
  CHECK(std::abs(ticks - 2667) <= 2);
  CHECK(g.stopping());
  // A target that asks for motion ends the stop and uses the (now flat) normal ramp.
  g.setTarget(v);
  CHECK(!g.stopping());
  for (int i = 0; i < 4000; i++) tick();
  CHECK(g.speedQ() < 2 * StepGenerator::kQ);
  checkTiming(r);
}

TEST(the_stop_ramp_is_validated_against_the_limits_a_set_may_ask_for) {
  DeviceConfig cfg;
  CHECK_EQ(stopDecelOf(cfg), 4000);
  cfg.stopDecelMmS2 = 100;  // slower than a SET may make the normal ramp: raised
  CHECK_EQ(stopDecelOf(cfg), 3000);  // 0.3 m/s in 100 ms
  cfg.maxWheelSpeedMmS = 1000;
  CHECK_EQ(stopDecelOf(cfg), 10000);
  cfg.maxWheelSpeedMmS = 100;
  CHECK_EQ(stopDecelOf(cfg), kMaxSetAccelMmS2);
}

TEST(the_step_rate_is_the_commanded_speed_up_to_the_top_rate) {
  // Steps/s (q4 = steps/s × 16): slow, 0.3 m/s on the thesis robot, fast, the top rate.
  const int32_t ratesQ[] = {1000 * StepGenerator::kQ, 69846, 10000 * StepGenerator::kQ, StepGenerator::kMaxSpeedQ};
  for (int32_t q : ratesQ) {
    Recorder r;
    StepGenerator g;
    g.configure(&r, STEP, DIR, false);
    g.setLimits(StepGenerator::kMaxSpeedQ, 1 << 30);  // at speed on the first tick
    g.setTarget(q);
    for (long i = 0; i < 4000; i++, r.tick++) g.tick();
    int32_t p0 = g.position();
    for (long i = 0; i < static_cast<long>(StepGenerator::kTickHz); i++, r.tick++) g.tick();
    double want = q / static_cast<double>(StepGenerator::kQ);
    CHECK(std::fabs((g.position() - p0) - want) <= 1.0);
    checkTiming(r);
  }
}

TEST(steps_at_1000_per_second_come_every_millisecond_the_first_one_after_dir_is_set) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  g.setLimits(StepGenerator::kMaxSpeedQ, 1 << 30);
  g.setTarget(1000 * StepGenerator::kQ);
  for (int i = 0; i < 400; i++, r.tick++) g.tick();
  std::vector<long> rises;
  long dirAt = -1;
  for (auto& e : r.ev) {
    if (e.pin == DIR && dirAt < 0) dirAt = e.tick;
    if (e.pin == STEP && e.level) rises.push_back(e.tick);
  }
  // DIR on the first tick, then 40 ticks (1 ms) of phase per step.
  CHECK_EQ(dirAt, 0);
  CHECK_EQ(rises.size(), 9u);
  for (size_t k = 0; k < rises.size(); k++) CHECK_EQ(rises[k], 40 * static_cast<long>(k + 1));
}

TEST(a_reversal_from_backwards_to_forwards_ramps_at_the_limit_and_stops_at_the_target) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  const int32_t accelQ = 7276 * StepGenerator::kQ, topQ = 4365 * StepGenerator::kQ;
  g.setLimits(topQ, accelQ);
  g.setTarget(-topQ);
  for (long i = 0; i < 2 * static_cast<long>(StepGenerator::kTickHz); i++) g.tick();
  CHECK_EQ(g.speedQ(), -topQ);
  g.setTarget(topQ);
  int32_t prev = g.speedQ();
  long ticks = 0;
  bool ok = true;
  while (g.speedQ() != topQ && ticks < 2 * static_cast<long>(StepGenerator::kTickHz)) {
    g.tick();
    ticks++;
    int32_t dv = g.speedQ() - prev;
    ok = ok && dv >= 0 && dv <= accelQ / static_cast<int32_t>(StepGenerator::kTickHz) + 1 && g.speedQ() <= topQ;
    prev = g.speedQ();
  }
  CHECK(ok);
  double t = static_cast<double>(ticks) / StepGenerator::kTickHz;
  CHECK(t > 1.19 && t < 1.21);  // 2 · 4365 / 7276 s
}

TEST(from_rest_the_speed_is_exactly_the_acceleration_times_the_time_rounded_down) {
  // After a tick at its target the generator starts a new ramp from nothing: no remainder
  // of an earlier ramp makes it faster than the limit. 39999 q4/s² is the worst case: one
  // unit short of a q4 step per tick.
  const int32_t accels[] = {39999, 7276 * StepGenerator::kQ, 123457};
  for (int32_t a : accels) {
    Recorder r;
    StepGenerator g;
    g.configure(&r, STEP, DIR, false);
    g.setLimits(StepGenerator::kMaxSpeedQ, a);
    g.setTarget(777);  // a first ramp, whose remainder is left over when it arrives
    for (int i = 0; i < 40000 && g.speedQ() != 777; i++) g.tick();
    g.tick();  // one tick at the target
    g.setTarget(StepGenerator::kMaxSpeedQ);
    bool exact = true;
    for (long n = 1; n <= 2000; n++) {
      g.tick();
      int64_t want = 777 + static_cast<int64_t>(a) * n / StepGenerator::kTickHz;
      exact = exact && g.speedQ() == want;
    }
    CHECK(exact);
  }
}

TEST(dir_changes_only_when_the_wheel_changes_direction_and_even_the_slowest_speed_steps_its_way) {
  Recorder r;
  StepGenerator g;
  g.configure(&r, STEP, DIR, false);
  g.setLimits(StepGenerator::kMaxSpeedQ, 1 << 30);
  auto run = [&](long ticks) {
    for (long i = 0; i < ticks; i++, r.tick++) g.tick();
  };
  auto dirWrites = [&]() {
    int n = 0;
    for (auto& e : r.ev) n += e.pin == DIR;
    return n;
  };
  run(1000);  // at rest from power-on: DIR is not touched
  CHECK_EQ(dirWrites(), 0);
  g.setTarget(1000 * StepGenerator::kQ);
  run(4000);
  g.setTarget(0);  // stop and start again the same way: one DIR write in all
  run(4000);
  g.setTarget(1000 * StepGenerator::kQ);
  run(4000);
  CHECK_EQ(dirWrites(), 1);
  g.setTarget(-1000 * StepGenerator::kQ);  // backwards, stop, backwards: one more
  run(4000);
  g.setTarget(0);
  run(4000);
  g.setTarget(-1000 * StepGenerator::kQ);
  run(4000);
  CHECK_EQ(dirWrites(), 2);
  // The slowest forward speed (1 q4, a step per 16 s) after running backwards: forwards.
  g.setTarget(1);
  int32_t p0 = g.position();
  run(17 * static_cast<long>(StepGenerator::kTickHz));
  // (one or two steps: the phase already held part of a step from the backward run)
  CHECK(g.position() - p0 >= 1 && g.position() - p0 <= 2);
  CHECK_EQ(dirWrites(), 3);
  checkTiming(r);
}
