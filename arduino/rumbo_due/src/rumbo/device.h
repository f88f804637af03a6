// The firmware's behaviour, free of Arduino headers: the link, the LDS relay, the wheel
// steppers, the LDS motor loop, the watchdog, the output queue. The sketch feeds it bytes
// and time and calls stepTick() from a timer interrupt; the host tests and the virtual board
// (arduino/virtual/, the browser's Virtual robot in WebAssembly) do the same.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "link.h"
#include "motor_pi.h"
#include "pins_out.h"
#include "stepper.h"
#include "tx_queue.h"
#include "xv11.h"

namespace rumbo {

struct DeviceConfig {
  uint8_t fwMajor = 1, fwMinor = 0, fwPatch = 0;
  // The thesis's robot (DESIGN.md defaults, src/core/params.ts DEFAULT_ROBOT).
  uint32_t wheelRadiusUm = 35000;
  uint32_t wheelBaseUm = 200000;
  uint16_t stepsPerRev = 200;
  uint8_t microsteps = 16;
  uint16_t maxWheelSpeedMmS = 300;
  uint16_t maxWheelAccelMmS2 = 500;
  // 300 rpm = 5 Hz scans, the LDS's nominal speed.
  uint16_t ldsTargetRpm = 300;
  // Host silence before the wheels stop. 200 ms (the host sends DRIVE and HEARTBEAT at
  // 10 Hz each, so two or three lost messages are tolerated) plus the emergency ramp
  // (0.3 m/s at 4 m/s² = 75 ms) keeps "stopped within 300 ms of the last DRIVE/HEARTBEAT".
  uint32_t watchdogUs = 200000;
  uint16_t emergencyDecelMmS2 = 4000;
  uint32_t odomPeriodUs = 20000;
  uint32_t statusPeriodUs = 200000;
  uint32_t helloPeriodUs = 1000000;
  uint32_t piPeriodUs = 50000;
  // XV-11 frames per LDS message: 3 frames is one message per ~6.7 ms at 300 rpm.
  uint8_t ldsBatch = 3;
  uint32_t ldsFlushUs = 20000;
  // No LDS frame for this long means the motor is not turning (rpm 0 for the PI loop).
  uint32_t ldsSilentUs = 200000;
};

struct DevicePins {
  uint8_t leftStep, leftDir, rightStep, rightDir;
  // The wheels face opposite ways: one motor turns backwards for "forward".
  bool leftInvert, rightInvert;
};

class DeviceHal : public ByteSink {
 public:
  virtual void setLdsPwm(uint8_t duty) = 0;

 protected:
  ~DeviceHal() = default;
};

struct DeviceCounters {
  uint32_t staleDrives = 0, watchdogTrips = 0, drives = 0, heartbeats = 0;
};

class Device {
 public:
  Device(const DeviceConfig& cfg, const DevicePins& pins, PinOut& out, DeviceHal& hal);
  void begin(uint32_t nowUs);
  void onHostBytes(const uint8_t* data, size_t n, uint32_t nowUs);
  void onLdsByte(uint8_t b, uint32_t nowUs);
  // Main loop: watchdog, periodic messages, PI loop, output. Never blocks.
  void poll(uint32_t nowUs);
  // The step timer interrupt, at StepGenerator::kTickHz.
  void stepTick() {
    left_.tick();
    right_.tick();
  }

  WatchdogState watchdog() const { return wd_; }
  const StepGenerator& left() const { return left_; }
  const StepGenerator& right() const { return right_; }
  const TxQueue& tx() const { return tx_; }
  const Xv11Sync& lds() const { return lds_; }
  const LinkStats& rx() const { return rx_.stats; }
  const DeviceCounters& counters() const { return counters_; }
  uint8_t ldsPwm() const { return pwm_; }
  // Device time of the last DRIVE or HEARTBEAT [µs].
  uint32_t lastHostUs() const { return lastHostUs_; }
  float ldsRpm() const { return rpm_; }
  // Wheel speed [µm/s] → steps/s × 16.
  int32_t speedQ(int64_t umPerS) const;

 private:
  static void onMessage(void* self, const Message& m);
  void handle(const Message& m);
  void hostAlive();
  void send(Message& m);
  void sendHello();
  void sendStatus();
  void flushLds();
  void applyAccel();

  DeviceConfig cfg_;
  DeviceHal& hal_;
  StepGenerator left_, right_;
  LinkDecoder rx_;
  Xv11Sync lds_;
  TxQueue tx_;
  MotorPi pi_;
  DeviceCounters counters_;
  WatchdogState wd_ = WD_IDLE;
  uint32_t now_ = 0, lastHostUs_ = 0, lastOdomUs_ = 0, lastStatusUs_ = 0, lastHelloUs_ = 0, lastPiUs_ = 0;
  uint32_t lastLdsFrameUs_ = 0, ldsBatchStartUs_ = 0;
  bool haveDriveSeq_ = false;
  uint16_t lastDriveSeq_ = 0;
  uint16_t txSeq_ = 0;
  uint16_t ldsTargetRpm_;
  uint8_t pwm_ = 0;
  float rpm_ = 0;
  float stepsPerUm_;
  uint8_t ldsBuf_[kMaxLdsFramesPerMessage * kXv11FrameBytes];
  uint8_t ldsFrames_ = 0;
  uint8_t frameBuf_[kMaxEncodedFrame + 1];
};

}  // namespace rumbo
