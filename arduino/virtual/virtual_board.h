// A Due on the bench, in software: rumbo::Device with two emulated DRV8825s on its step
// pins, the native USB port and the LDS UART as byte queues, a loop() pass every
// millisecond and the step interrupt every 25 µs, on a clock the caller advances (the
// simulator's in the browser, the test's on the host). The browser's Virtual robot runs it
// compiled to WebAssembly (wasm_api.cpp); the host tests run the same code natively.
// Only the Due glue (rumbo_due/due_board.cpp) is not in it: that is SAM core peripherals.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "../rumbo_due/src/rumbo/device.h"

#if __has_include(<new>)
#include <new>
#else
// Freestanding (the wasm build has no C++ library): placement new is all the board needs.
inline void* operator new(size_t, void* p) noexcept { return p; }
#endif

namespace rumbo {

// What one DRV8825 sees on its STEP and DIR inputs: a microstep per STEP rising edge, in
// the direction DIR gives (the right motor is mounted mirrored: DIR high is backwards), and
// every breach of its timing rules (datasheet: STEP high and low ≥ 1.9 µs, DIR set up
// ≥ 650 ns before a rising edge and held ≥ 650 ns after it). Writes in the same 25 µs tick
// are 0 µs apart, the ISR's worst case.
struct Drv8825 {
  bool mirrored = false;
  bool step = false, dir = false;
  int32_t position = 0;  // microsteps, forward positive
  uint32_t violations = 0;
  uint32_t lastRise = 0xFFFFFFFF, lastFall = 0xFFFFFFFF, lastDirChange = 0xFFFFFFFF;
  void write(bool isStep, bool level, uint32_t tick);
};

// The host end of the USB cable.
enum UsbState : uint8_t {
  USB_READING = 0,      // port open, host reads everything
  USB_NOT_READING = 1,  // port open but nobody reads, or the cable is pulled: IN banks stay full
  USB_CLOSED = 2,       // no host has the port open: CDC write() drops the bytes
};

class VirtualBoard : public PinOut, public DeviceHal {
 public:
  static constexpr uint32_t kTickUs = 1000000 / StepGenerator::kTickHz;
  static constexpr uint32_t kLoopUs = 1000;
  static constexpr size_t kHostRxBytes = 1024;  // SerialUSB's receive buffer is 512; a pass per ms drains it
  static constexpr size_t kLdsRxBytes = 4096;   // a whole LDS turn (1980 bytes) can arrive at once
  static constexpr size_t kUsbOutBytes = 16384; // what the host has not collected yet
  // The step and direction pins the board wires (any distinct numbers: the core only passes them back).
  static constexpr uint8_t kLeftStep = 22, kLeftDir = 23, kRightStep = 24, kRightDir = 25;

  // Power-on: a fresh Device at device time nowUs, its output queue empty, wheels at 0.
  void boot(const DeviceConfig& cfg, uint32_t nowUs);
  // loop() stops running for us (a bug, a blocking call); the step interrupt runs on. After
  // kHardwareWatchdogMs without a pass the hardware watchdog resets the board: a new boot
  // (resetCause RESET_WATCHDOG), its clock from 0, the wheels where they stopped. (The
  // virtual USB link survives the reset; a real Due's native port re-enumerates.)
  void stallLoop(uint32_t us) { stallUntil_ = now_ + us; stalled_ = true; }
  uint32_t watchdogResets() const { return resets_; }
  // Bytes the host writes / the LDS sends; false when the receive buffer is full (counted).
  bool hostBytes(const uint8_t* d, size_t n);
  bool ldsBytes(const uint8_t* d, size_t n);
  // Advances the clock by us: the step interrupt each 25 µs tick, a loop() pass each ms.
  void run(uint32_t us);
  void setUsb(UsbState s) { usb_ = s; }
  // What the host received since the last take; valid until the next run().
  const uint8_t* usbOut() const { return out_; }
  size_t usbOutLen() const { return outLen_; }
  void takeUsbOut() { outLen_ = 0; }

  Device& device() { return *dev_; }
  const Drv8825& leftMotor() const { return motors_[0]; }
  const Drv8825& rightMotor() const { return motors_[1]; }
  uint32_t nowUs() const { return now_; }
  uint8_t ldsPwm() const { return pwm_; }
  uint32_t hostRxDropped() const { return hostRxDropped_; }
  uint32_t ldsRxDropped() const { return ldsRxDropped_; }
  // Device time of the last watchdog trip, and when both wheels were at rest after it
  // (0xFFFFFFFF: not yet), seen at every tick.
  uint32_t lastTripUs() const { return lastTripUs_; }
  uint32_t wheelsStoppedUs() const { return wheelsStoppedUs_; }

  // PinOut: the step interrupt's writes go to the drivers.
  void write(uint8_t pin, bool level) override;
  // DeviceHal: the USB port and the LDS motor's PWM.
  size_t availableForWrite() override;
  size_t write(const uint8_t* d, size_t n) override;
  void setLdsPwm(uint8_t duty) override { pwm_ = duty; }

 private:
  void loopPass();
  void start(uint32_t nowUs, uint8_t resetCause);
  DeviceConfig cfg_;
  uint32_t lastLoopUs_ = 0, stallUntil_ = 0, resets_ = 0;
  bool stalled_ = false;
  alignas(Device) uint8_t storage_[sizeof(Device)] = {};
  Device* dev_ = nullptr;
  Drv8825 motors_[2];
  UsbState usb_ = USB_READING;
  uint32_t now_ = 0, tick_ = 0, sinceLoop_ = 0;
  uint8_t pwm_ = 0;
  uint8_t hostRx_[kHostRxBytes] = {};
  size_t hostRxLen_ = 0;
  uint8_t ldsRx_[kLdsRxBytes] = {};
  size_t ldsRxLen_ = 0;
  uint8_t out_[kUsbOutBytes] = {};
  size_t outLen_ = 0;
  uint32_t hostRxDropped_ = 0, ldsRxDropped_ = 0;
  uint32_t lastTripUs_ = 0xFFFFFFFF, wheelsStoppedUs_ = 0xFFFFFFFF;
  uint32_t trips_ = 0;
};

}  // namespace rumbo
