// PI speed loop for the LDS motor: the sensor has no speed control of its own, it reports
// its speed in every frame and the host (this) sets the motor's PWM duty.
#pragma once
#include <stdint.h>

namespace rumbo {

struct PiGains {
  float kp;  // PWM counts per rpm of error
  float ki;  // PWM counts per rpm·s of error
  float ff;  // feed-forward PWM counts per rpm of target
};

// Tuned on the simulated motor of arduino/tests/test_device.cpp (first order, τ 0.4 s,
// 1.6 rpm per PWM count, i.e. ~400 rpm at full duty): from rest it peaks near 313 rpm and
// stays within ±2 rpm of 300 after 3 s. Feed-forward does most of the work; the integrator
// removes the motor-to-motor gain error.
constexpr PiGains kDefaultLdsGains = {0.4f, 1.0f, 0.55f};

class MotorPi {
 public:
  explicit MotorPi(PiGains g = kDefaultLdsGains) : g_(g) {}
  // One control step of dt seconds; returns the PWM duty 0..255.
  uint8_t update(float targetRpm, float measuredRpm, float dt);
  void reset() { integ_ = 0; }

 private:
  PiGains g_;
  float integ_ = 0;
};

}  // namespace rumbo
