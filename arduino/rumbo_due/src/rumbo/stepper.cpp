#include "stepper.h"

namespace rumbo {

void StepGenerator::configure(PinOut* pins, uint8_t stepPin, uint8_t dirPin, bool invertDir) {
  pins_ = pins;
  stepPin_ = stepPin;
  dirPin_ = dirPin;
  invertDir_ = invertDir;
  pins_->write(stepPin_, false);
}

void StepGenerator::setLimits(int32_t maxSpeedQ, int32_t accelQ) {
  maxSpeed_ = maxSpeedQ > kMaxSpeedQ ? kMaxSpeedQ : maxSpeedQ;
  normalAccel_ = accelQ;
  // A SET during a stop (the watchdog's, or after STOP) must not replace its ramp.
  if (!stopping_) accel_ = accelQ;
}

void StepGenerator::setTarget(int32_t speedQ) {
  if (speedQ > maxSpeed_) speedQ = maxSpeed_;
  if (speedQ < -maxSpeed_) speedQ = -maxSpeed_;
  if (stopping_ && speedQ == 0) return;
  stopping_ = false;
  accel_ = normalAccel_;
  target_ = speedQ;
}

void StepGenerator::stop() {
  stopping_ = true;
  accel_ = stopDecel_ > normalAccel_ ? stopDecel_ : normalAccel_;
  target_ = 0;
}

void StepGenerator::tick() {
  // Ramp: accel_ [q4 steps/s²] accumulated per tick, whole q4 units applied.
  int32_t target = target_;
  if (speed_ != target) {
    ramp_ += static_cast<uint32_t>(accel_);
    int32_t dv = static_cast<int32_t>(ramp_ / kTickHz);
    ramp_ -= static_cast<uint32_t>(dv) * kTickHz;
    if (speed_ < target)
      speed_ = (target - speed_ < dv) ? target : speed_ + dv;
    else
      speed_ = (speed_ - target < dv) ? target : speed_ - dv;
  } else {
    ramp_ = 0;
  }

  uint32_t v = static_cast<uint32_t>(speed_ < 0 ? -speed_ : speed_);
  if (stepHigh_) {  // end of a pulse: one tick high
    pins_->write(stepPin_, false);
    stepHigh_ = false;
    // This tick's time still counts towards the next step (else every step would take a
    // tick longer than the speed says: 10 % slow at 0.3 m/s, a third at the top rate).
    phase_ += v;
    return;
  }
  int8_t want = speed_ > 0 ? 1 : (speed_ < 0 ? -1 : dir_);
  if (want != dir_ && want != 0) {  // DIR changes on a tick of its own (setup time)
    pins_->write(dirPin_, (want > 0) != invertDir_);
    dir_ = want;
    return;
  }
  phase_ += v;
  const uint32_t full = kTickHz * kQ;
  if (phase_ >= full) {
    phase_ -= full;
    if (phase_ >= full) phase_ = 0;  // cannot keep up: drop, never double-step
    pins_->write(stepPin_, true);
    stepHigh_ = true;
    position_ += dir_;
  }
}

}  // namespace rumbo
