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
  // 1.1: protocol 2 (the stop that always stops, SET limits, command age, reset cause).
  uint8_t fwMajor = 1, fwMinor = 1, fwPatch = 0;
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
  // 10 Hz each, so two or three lost messages are tolerated) plus the stop ramp
  // (0.3 m/s at 4 m/s² = 75 ms) keeps "stopped within 300 ms of the last DRIVE/HEARTBEAT".
  uint32_t watchdogUs = 200000;
  // The stop ramp of STOP, the watchdog and a stalled loop. Fixed here: no message changes
  // it, and the device raises it if it is below kMaxSetAccelMmS2 or too slow to stop from
  // full speed in kMaxStopUs (stopDecelOf()).
  uint16_t stopDecelMmS2 = 4000;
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

// What a SET may ask for; anything else is refused whole, with a STATUS saying which field.
// The LDS02RR is specified for about 5 Hz (300 rpm) and its motor tops out near 400 rpm;
// 0 turns it off. Steppers lose steps when ramped too hard: 2 m/s² is four times the
// thesis robot's limit; below 50 mm/s² a 0.3 m/s command takes six seconds to arrive.
constexpr uint16_t kMinSetLdsRpm = 180, kMaxSetLdsRpm = 360;
constexpr uint16_t kMinSetAccelMmS2 = 50, kMaxSetAccelMmS2 = 2000;
// The longest the stop ramp may take from full speed: watchdog (200 ms) + this ≤ 300 ms.
constexpr uint32_t kMaxStopUs = 100000;
// A DRIVE whose command is older than this (the host's Pilot has gone quiet) stops the wheels.
constexpr uint16_t kMaxCommandAgeMs = 300;
// The step interrupt stops the wheels when loop() has not run for this long (it normally
// runs every few microseconds); the hardware watchdog (due_board.cpp) resets the board later.
constexpr uint32_t kLoopStallUs = 40000;
// The SAM3X hardware watchdog's period (due_board.cpp): loop() kicks it every pass; a loop
// stuck this long resets the board (the interrupt has stopped the wheels long before).
constexpr uint32_t kHardwareWatchdogMs = 250;

// The stop ramp the device uses for cfg [mm/s²]: cfg.stopDecelMmS2, raised to at least the
// steepest ramp a SET may ask for and to what stops full speed within kMaxStopUs.
uint16_t stopDecelOf(const DeviceConfig& cfg);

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
  // SETs refused (out of range), and why the last one was (Refusal).
  uint32_t setRefusals = 0;
  uint8_t lastRefusal = REFUSAL_NONE;
  // Times the step interrupt found loop() stalled and stopped the wheels.
  uint32_t loopStalls = 0;
  // DRIVEs whose command was older than kMaxCommandAgeMs (they stopped the wheels).
  uint32_t staleCommands = 0;
};

class Device {
 public:
  Device(const DeviceConfig& cfg, const DevicePins& pins, PinOut& out, DeviceHal& hal);
  // Power-on: resetCause (ResetCause) is what the board's reset controller says.
  void begin(uint32_t nowUs, uint8_t resetCause = RESET_POWER_ON);
  void onHostBytes(const uint8_t* data, size_t n, uint32_t nowUs);
  void onLdsByte(uint8_t b, uint32_t nowUs);
  // Main loop: watchdog, periodic messages, PI loop, output. Never blocks.
  void poll(uint32_t nowUs);
  // The step timer interrupt, at StepGenerator::kTickHz. It also watches loop(): poll()
  // not run for kLoopStallUs means the loop is stuck, and nothing else would stop the wheels.
  void stepTick() {
    if (++ticksSincePoll_ == kLoopStallTicks) {
      left_.stop();
      right_.stop();
      loopStalled_ = true;
    }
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
  uint16_t stopDecelMmS2() const { return stopDecelMmS2_; }
  uint32_t uptimeMs() const { return uptimeMs_; }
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
  void stopWheels();
  bool refuseSet(const Message& m);
  static constexpr uint32_t kLoopStallTicks = kLoopStallUs / (1000000 / StepGenerator::kTickHz);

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
  uint16_t stopDecelMmS2_;
  uint8_t resetCause_ = RESET_POWER_ON;
  uint32_t uptimeMs_ = 0, uptimeRemUs_ = 0, lastUptimeUs_ = 0;
  volatile uint32_t ticksSincePoll_ = 0;
  volatile bool loopStalled_ = false;
  uint8_t pwm_ = 0;
  float rpm_ = 0;
  float stepsPerUm_;
  uint8_t ldsBuf_[kMaxLdsFramesPerMessage * kXv11FrameBytes];
  uint8_t ldsFrames_ = 0;
  uint8_t frameBuf_[kMaxEncodedFrame + 1];
};

}  // namespace rumbo
