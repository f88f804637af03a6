#include "device.h"

#include <string.h>

namespace rumbo {

namespace {
constexpr float kTwoPi = 6.2831853f;
}

uint16_t stopDecelOf(const DeviceConfig& cfg) {
  uint32_t d = cfg.stopDecelMmS2;
  if (d < kMaxSetAccelMmS2) d = kMaxSetAccelMmS2;
  // v / d ≤ kMaxStopUs, i.e. d ≥ v / kMaxStopUs, rounded up.
  uint32_t least = (static_cast<uint32_t>(cfg.maxWheelSpeedMmS) * 1000000u + kMaxStopUs - 1) / kMaxStopUs;
  if (d < least) d = least;
  return static_cast<uint16_t>(d > 0xFFFF ? 0xFFFF : d);
}

Device::Device(const DeviceConfig& cfg, const DevicePins& pins, PinOut& out, DeviceHal& hal)
    : cfg_(cfg), hal_(hal), rx_(&Device::onMessage, this), ldsTargetRpm_(cfg.ldsTargetRpm), stopDecelMmS2_(stopDecelOf(cfg)) {
  stepsPerUm_ = static_cast<float>(cfg.stepsPerRev) * cfg.microsteps / (kTwoPi * static_cast<float>(cfg.wheelRadiusUm));
  // The build's own acceleration limit obeys the same range a SET must.
  if (cfg_.maxWheelAccelMmS2 < kMinSetAccelMmS2) cfg_.maxWheelAccelMmS2 = kMinSetAccelMmS2;
  if (cfg_.maxWheelAccelMmS2 > kMaxSetAccelMmS2) cfg_.maxWheelAccelMmS2 = kMaxSetAccelMmS2;
  left_.configure(&out, pins.leftStep, pins.leftDir, pins.leftInvert);
  right_.configure(&out, pins.rightStep, pins.rightDir, pins.rightInvert);
  int32_t stopQ = speedQ(static_cast<int64_t>(stopDecelMmS2_) * 1000);
  left_.setStopDecel(stopQ);
  right_.setStopDecel(stopQ);
  applyAccel();
}

int32_t Device::speedQ(int64_t umPerS) const {
  float q = static_cast<float>(umPerS) * stepsPerUm_ * StepGenerator::kQ;
  return static_cast<int32_t>(q < 0 ? q - 0.5f : q + 0.5f);
}

void Device::applyAccel() {
  int32_t maxQ = speedQ(static_cast<int64_t>(cfg_.maxWheelSpeedMmS) * 1000);
  int32_t accQ = speedQ(static_cast<int64_t>(cfg_.maxWheelAccelMmS2) * 1000);
  left_.setLimits(maxQ, accQ);
  right_.setLimits(maxQ, accQ);
}

void Device::begin(uint32_t nowUs, uint8_t resetCause) {
  resetCause_ = resetCause;
  now_ = lastOdomUs_ = lastStatusUs_ = lastPiUs_ = lastUptimeUs_ = nowUs;
  sendHello();
  lastHelloUs_ = nowUs;
}

void Device::onHostBytes(const uint8_t* data, size_t n, uint32_t nowUs) {
  now_ = nowUs;
  rx_.push(data, n);
}

void Device::onMessage(void* self, const Message& m) { static_cast<Device*>(self)->handle(m); }

void Device::hostAlive() {
  if (wd_ != WD_OK) {
    // A new session: its first DRIVE sets the sequence reference, and the host hears HELLO
    // (it may have opened the port after the boot-time one).
    haveDriveSeq_ = false;
    sendHello();
  }
  wd_ = WD_OK;
  lastHostUs_ = now_;
}

void Device::handle(const Message& m) {
  switch (m.type) {
    case MSG_DRIVE: {
      uint16_t seq = static_cast<uint16_t>(m.f[DRIVE_SEQ]);
      if (wd_ == WD_OK && haveDriveSeq_ && static_cast<int16_t>(seq - lastDriveSeq_) <= 0) {
        counters_.staleDrives++;
        return;
      }
      hostAlive();
      haveDriveSeq_ = true;
      lastDriveSeq_ = seq;
      counters_.drives++;
      // The host is alive but its Pilot has not produced a command for a while: the
      // command is not one to keep driving on.
      if (m.f[DRIVE_CMD_AGE_MS] > kMaxCommandAgeMs) {
        counters_.staleCommands++;
        stopWheels();
        break;
      }
      left_.setTarget(speedQ(m.f[DRIVE_LEFT_UM_S]));
      right_.setTarget(speedQ(m.f[DRIVE_RIGHT_UM_S]));
      break;
    }
    case MSG_STOP:
      stopWheels();
      break;
    case MSG_HEARTBEAT: {
      hostAlive();
      counters_.heartbeats++;
      Message e;
      e.type = MSG_ECHO;
      e.f[ECHO_TOKEN] = m.f[HEARTBEAT_TOKEN];
      e.f[ECHO_DEVICE_TIME_US] = now_;
      send(e);
      break;
    }
    case MSG_SET:
      if (refuseSet(m)) {
        counters_.setRefusals++;
        sendStatus();  // says why, at once
        break;
      }
      ldsTargetRpm_ = static_cast<uint16_t>(m.f[SET_LDS_TARGET_RPM]);
      cfg_.maxWheelAccelMmS2 = static_cast<uint16_t>(m.f[SET_MAX_ACCEL_MM_S2]);
      applyAccel();
      break;
    default:
      break;  // device-to-host types from a host: ignored (they decoded, so not an rx error)
  }
}

// Whole or not at all: a SET with one bad field changes nothing.
bool Device::refuseSet(const Message& m) {
  int64_t rpm = m.f[SET_LDS_TARGET_RPM], acc = m.f[SET_MAX_ACCEL_MM_S2];
  if (rpm != 0 && (rpm < kMinSetLdsRpm || rpm > kMaxSetLdsRpm)) {
    counters_.lastRefusal = REFUSAL_LDS_RPM;
    return true;
  }
  if (acc < kMinSetAccelMmS2 || acc > kMaxSetAccelMmS2) {
    counters_.lastRefusal = REFUSAL_ACCEL;
    return true;
  }
  return false;
}

void Device::stopWheels() {
  left_.stop();
  right_.stop();
}

void Device::send(Message& m) {
  m.seq = txSeq_++;
  size_t n = encodeFrame(m, frameBuf_);
  if (n > 0) tx_.push(frameBuf_, n);
}

void Device::sendHello() {
  Message m;
  m.type = MSG_HELLO;
  m.f[HELLO_FW_MAJOR] = cfg_.fwMajor;
  m.f[HELLO_FW_MINOR] = cfg_.fwMinor;
  m.f[HELLO_FW_PATCH] = cfg_.fwPatch;
  m.f[HELLO_PROTOCOL] = kProtocolVersion;
  m.f[HELLO_WHEEL_RADIUS_UM] = cfg_.wheelRadiusUm;
  m.f[HELLO_WHEEL_BASE_UM] = cfg_.wheelBaseUm;
  m.f[HELLO_STEPS_PER_REV] = cfg_.stepsPerRev;
  m.f[HELLO_MICROSTEPS] = cfg_.microsteps;
  m.f[HELLO_MAX_SPEED_MM_S] = cfg_.maxWheelSpeedMmS;
  m.f[HELLO_MAX_ACCEL_MM_S2] = cfg_.maxWheelAccelMmS2;
  m.f[HELLO_LDS_TARGET_RPM] = ldsTargetRpm_;
  m.f[HELLO_STOP_DECEL_MM_S2] = stopDecelMmS2_;
  m.f[HELLO_UPTIME_MS] = uptimeMs_;
  m.f[HELLO_RESET_CAUSE] = resetCause_;
  send(m);
}

void Device::sendStatus() {
  Message m;
  m.type = MSG_STATUS;
  m.f[STATUS_DEVICE_TIME_US] = now_;
  m.f[STATUS_LDS_RPM64] = static_cast<int64_t>(rpm_ * 64 + 0.5f);
  m.f[STATUS_LDS_PWM] = pwm_;
  m.f[STATUS_WATCHDOG] = wd_;
  m.f[STATUS_LDS_TARGET_RPM] = ldsTargetRpm_;
  m.f[STATUS_TX_DROPPED] = tx_.dropped;
  m.f[STATUS_LDS_CHECKSUM_ERRORS] = lds_.checksumErrors;
  m.f[STATUS_LDS_SKIPPED_BYTES] = lds_.skippedBytes;
  m.f[STATUS_RX_ERRORS] = rx_.stats.errors();
  m.f[STATUS_STALE_DRIVES] = counters_.staleDrives;
  m.f[STATUS_WATCHDOG_TRIPS] = counters_.watchdogTrips & 0xFFFF;
  m.f[STATUS_SET_REFUSALS] = counters_.setRefusals & 0xFFFF;
  m.f[STATUS_LAST_REFUSAL] = counters_.lastRefusal;
  m.f[STATUS_LOOP_STALLS] = counters_.loopStalls & 0xFFFF;
  send(m);
}

void Device::onLdsByte(uint8_t b, uint32_t nowUs) {
  const uint8_t* f = lds_.push(b);
  if (!f) return;
  now_ = nowUs;
  lastLdsFrameUs_ = nowUs;
  rpm_ = lds_.lastRpm64 / 64.0f;
  if (ldsFrames_ == 0) ldsBatchStartUs_ = nowUs;
  memcpy(ldsBuf_ + ldsFrames_ * kXv11FrameBytes, f, kXv11FrameBytes);
  if (++ldsFrames_ >= cfg_.ldsBatch) flushLds();
}

void Device::flushLds() {
  if (ldsFrames_ == 0) return;
  Message m;
  m.type = MSG_LDS;
  m.f[LDS_DEVICE_TIME_US] = lastLdsFrameUs_;
  m.lds = ldsBuf_;
  m.ldsLen = static_cast<uint8_t>(ldsFrames_ * kXv11FrameBytes);
  send(m);
  ldsFrames_ = 0;
}

void Device::poll(uint32_t nowUs) {
  uptimeRemUs_ += nowUs - lastUptimeUs_;
  lastUptimeUs_ = nowUs;
  uptimeMs_ += uptimeRemUs_ / 1000;
  uptimeRemUs_ %= 1000;
  now_ = nowUs;
  ticksSincePoll_ = 0;
  if (loopStalled_) {
    // The interrupt stopped the wheels while this loop was stuck; they stay stopped until
    // the host asks for motion again.
    loopStalled_ = false;
    counters_.loopStalls++;
    sendStatus();
  }
  if (wd_ == WD_OK && nowUs - lastHostUs_ > cfg_.watchdogUs) {
    wd_ = WD_TRIPPED;
    counters_.watchdogTrips++;
    stopWheels();
    sendStatus();  // tell the host at once, should it still be listening
  }
  if (ldsFrames_ > 0 && nowUs - ldsBatchStartUs_ > cfg_.ldsFlushUs) flushLds();
  if (nowUs - lastOdomUs_ >= cfg_.odomPeriodUs) {
    lastOdomUs_ = nowUs;
    Message m;
    m.type = MSG_ODOM;
    m.f[ODOM_DEVICE_TIME_US] = nowUs;
    m.f[ODOM_LEFT_STEPS] = left_.position();
    m.f[ODOM_RIGHT_STEPS] = right_.position();
    send(m);
  }
  if (nowUs - lastPiUs_ >= cfg_.piPeriodUs) {
    float dt = (nowUs - lastPiUs_) * 1e-6f;
    lastPiUs_ = nowUs;
    if (nowUs - lastLdsFrameUs_ > cfg_.ldsSilentUs) rpm_ = 0;
    pwm_ = pi_.update(ldsTargetRpm_, rpm_, dt);
    hal_.setLdsPwm(pwm_);
  }
  if (nowUs - lastStatusUs_ >= cfg_.statusPeriodUs) {
    lastStatusUs_ = nowUs;
    sendStatus();
  }
  if (wd_ != WD_OK && nowUs - lastHelloUs_ >= cfg_.helloPeriodUs) {
    lastHelloUs_ = nowUs;
    sendHello();
  }
  tx_.drain(hal_);
}

}  // namespace rumbo
