#include "virtual_board.h"

#include <string.h>

namespace rumbo {

void Drv8825::write(bool isStep, bool level, uint32_t tick) {
  if (isStep) {
    if (level == step) return;
    step = level;
    if (level) {
      if (tick == lastFall || tick == lastDirChange) violations++;
      lastRise = tick;
      // DIR high turns the shaft forward; a mirrored motor turns its wheel the other way.
      position += (dir != mirrored) ? 1 : -1;
    } else {
      if (tick == lastRise) violations++;
      lastFall = tick;
    }
    return;
  }
  if (level == dir) return;
  // DIR may change only while STEP is low, and not on the tick of a rising edge.
  if (step || tick == lastRise) violations++;
  dir = level;
  lastDirChange = tick;
}

void VirtualBoard::boot(const DeviceConfig& cfg, uint32_t nowUs) {
  cfg_ = cfg;
  motors_[0] = Drv8825();
  motors_[1] = Drv8825();
  // The right motor faces the other way: the firmware inverts its DIR (pins.h), the driver
  // turns it back; a wrong invert flag drives this wheel backwards.
  motors_[1].mirrored = true;
  resets_ = 0;
  outLen_ = 0;
  start(nowUs, RESET_POWER_ON);
}

// A reset: the MCU starts again (buffers, step counts, clock); the motors stay where they are.
void VirtualBoard::start(uint32_t nowUs, uint8_t resetCause) {
  if (dev_) dev_->~Device();
  now_ = lastLoopUs_ = nowUs;
  stalled_ = false;
  sinceLoop_ = 0;
  hostRxLen_ = ldsRxLen_ = 0;
  lastTripUs_ = wheelsStoppedUs_ = 0xFFFFFFFF;
  trips_ = 0;
  pwm_ = 0;
  const DevicePins pins = {kLeftStep, kLeftDir, kRightStep, kRightDir, false, true};
  dev_ = new (storage_) Device(cfg_, pins, *this, *this);
  dev_->begin(nowUs, resetCause);
}

bool VirtualBoard::hostBytes(const uint8_t* d, size_t n) {
  if (n > kHostRxBytes - hostRxLen_) {
    hostRxDropped_ += static_cast<uint32_t>(n);
    return false;
  }
  memcpy(hostRx_ + hostRxLen_, d, n);
  hostRxLen_ += n;
  return true;
}

bool VirtualBoard::ldsBytes(const uint8_t* d, size_t n) {
  if (n > kLdsRxBytes - ldsRxLen_) {
    ldsRxDropped_ += static_cast<uint32_t>(n);
    return false;
  }
  memcpy(ldsRx_ + ldsRxLen_, d, n);
  ldsRxLen_ += n;
  return true;
}

void VirtualBoard::write(uint8_t pin, bool level) {
  switch (pin) {
    case kLeftStep: motors_[0].write(true, level, tick_); break;
    case kLeftDir: motors_[0].write(false, level, tick_); break;
    case kRightStep: motors_[1].write(true, level, tick_); break;
    case kRightDir: motors_[1].write(false, level, tick_); break;
    default: break;
  }
}

size_t VirtualBoard::availableForWrite() {
  if (usb_ == USB_NOT_READING) return 0;
  if (usb_ == USB_CLOSED) return 64;
  size_t room = kUsbOutBytes - outLen_;
  return room < 64 ? room : 64;
}

size_t VirtualBoard::write(const uint8_t* d, size_t n) {
  if (usb_ == USB_CLOSED) return n;
  size_t room = availableForWrite();
  if (n > room) n = room;
  memcpy(out_ + outLen_, d, n);
  outLen_ += n;
  return n;
}

// One pass of the sketch's loop(): what arrived on USB, what the LDS sent, then poll().
// The sketch reads at most 64 USB and 22 LDS bytes a pass, but runs thousands of passes a
// millisecond; one pass a millisecond takes everything that is waiting instead.
void VirtualBoard::loopPass() {
  if (hostRxLen_ > 0) {
    dev_->onHostBytes(hostRx_, hostRxLen_, now_);
    hostRxLen_ = 0;
  }
  for (size_t i = 0; i < ldsRxLen_; i++) dev_->onLdsByte(ldsRx_[i], now_);
  ldsRxLen_ = 0;
  dev_->poll(now_);
}

void VirtualBoard::run(uint32_t us) {
  for (uint32_t t = 0; t < us; t += kTickUs) {
    now_ += kTickUs;
    tick_++;
    dev_->stepTick();
    sinceLoop_ += kTickUs;
    if (stalled_ && static_cast<int32_t>(now_ - stallUntil_) >= 0) stalled_ = false;
    if (sinceLoop_ >= kLoopUs && !stalled_) {
      sinceLoop_ = 0;
      lastLoopUs_ = now_;
      loopPass();
    }
    if (now_ - lastLoopUs_ >= kHardwareWatchdogMs * 1000) {
      resets_++;
      start(0, RESET_WATCHDOG);
      continue;
    }
    if (dev_->counters().watchdogTrips != trips_) {
      trips_ = dev_->counters().watchdogTrips;
      lastTripUs_ = now_;
      wheelsStoppedUs_ = 0xFFFFFFFF;
    }
    if (trips_ > 0 && wheelsStoppedUs_ == 0xFFFFFFFF && dev_->left().speedQ() == 0 && dev_->right().speedQ() == 0) wheelsStoppedUs_ = now_;
  }
}

}  // namespace rumbo
