#include "motor_pi.h"

namespace rumbo {

uint8_t MotorPi::update(float targetRpm, float measuredRpm, float dt) {
  if (targetRpm <= 0) {
    integ_ = 0;
    return 0;
  }
  float e = targetRpm - measuredRpm;
  float u = g_.ff * targetRpm + g_.kp * e + g_.ki * (integ_ + e * dt);
  // Anti-windup: integrate only while the output is not saturated in the error's direction.
  if ((u < 255 || e < 0) && (u > 0 || e > 0)) integ_ += e * dt;
  if (u < 0) u = 0;
  if (u > 255) u = 255;
  return static_cast<uint8_t>(u + 0.5f);
}

}  // namespace rumbo
