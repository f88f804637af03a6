// Step pulses for one DRV8825 from a fixed-rate timer interrupt, with a speed ramp that
// never exceeds the acceleration limit. Fixed point, no floats: it runs in the ISR.
//
// Timing against the DRV8825 datasheet: STEP high ≥ 1.9 µs, STEP low ≥ 1.9 µs, DIR set up
// ≥ 650 ns before a STEP rising edge and held ≥ 650 ns after it. Each tick (25 µs) changes
// at most one of STEP or DIR, STEP goes low the tick after it went high, and DIR changes
// only while STEP is low and never on the tick of a rising edge, so every interval is at
// least one tick.
#pragma once
#include <stdint.h>

#include "pins_out.h"

namespace rumbo {

class StepGenerator {
 public:
  // Timer interrupt rate: 40 kHz (25 µs), fast enough for 20 kHz steps, far above the
  // 4.4 kHz that 0.3 m/s needs at 1/16 microstepping.
  static constexpr uint32_t kTickHz = 40000;
  // Speeds are in steps/s × 16 (q4) for a smooth ramp at low speed.
  static constexpr int32_t kQ = 16;
  // One step per two ticks at most (high one tick, low at least one).
  static constexpr int32_t kMaxSpeedQ = static_cast<int32_t>(kTickHz / 2) * kQ;

  void configure(PinOut* pins, uint8_t stepPin, uint8_t dirPin, bool invertDir);
  // The stop ramp [steps/s² × 16]: STOP, the watchdog, a stalled loop. Set once, from the
  // firmware's own validated constant; nothing a host sends reaches it.
  void setStopDecel(int32_t decelQ) { stopDecel_ = decelQ; }
  // Most speed [steps/s × 16] and the ramp [steps/s² × 16] for normal commands. Never
  // touches a stop in progress.
  void setLimits(int32_t maxSpeedQ, int32_t accelQ);
  // Target speed [steps/s × 16], forward positive; clamped to the limit. While a stop is in
  // progress a target of 0 changes nothing (it cannot slow the stop down); a target that asks
  // for motion ends the stop.
  void setTarget(int32_t speedQ);
  // Target 0 with the stop ramp (or the normal one, if that is steeper), until a target
  // that asks for motion. Safe from the interrupt.
  void stop();
  // The timer interrupt.
  void tick();

  int32_t position() const { return position_; }
  int32_t speedQ() const { return speed_; }
  int32_t targetQ() const { return target_; }
  bool stopping() const { return stopping_; }

 private:
  PinOut* pins_ = nullptr;
  uint8_t stepPin_ = 0, dirPin_ = 0;
  bool invertDir_ = false;
  volatile int32_t target_ = 0;
  volatile int32_t accel_ = 0;
  volatile int32_t position_ = 0;
  volatile int32_t speed_ = 0;
  volatile bool stopping_ = false;
  int32_t maxSpeed_ = 0;
  int32_t normalAccel_ = 0;
  int32_t stopDecel_ = 0;
  uint32_t phase_ = 0;
  uint32_t ramp_ = 0;
  bool stepHigh_ = false;
  int8_t dir_ = 0;  // direction the DIR pin currently says: +1, -1, or 0 before the first step
};

}  // namespace rumbo
