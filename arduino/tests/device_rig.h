// The device on the bench for the host tests: a Device, a USB port the test controls, and the
// host's side of the link (send a message, run the clock, decode what came back).
#pragma once
#include <vector>

#include "../rumbo_due/src/rumbo/device.h"
#include "check.h"

using namespace rumbo;

namespace {

struct NullPins : PinOut {
  void write(uint8_t, bool) override {}
};

// The USB port: `room` bytes the host will take right now (0 = host not reading).
struct Host : DeviceHal {
  size_t room = 1 << 20;
  std::vector<uint8_t> got;
  uint8_t pwm = 0;
  int pwmWrites = 0;  // setLdsPwm calls: one per PI step
  size_t availableForWrite() override { return room; }
  size_t write(const uint8_t* d, size_t n) override {
    if (n > room) n = room;  // like the USB core: never more than it said
    got.insert(got.end(), d, d + n);
    room -= n;
    return n;
  }
  void setLdsPwm(uint8_t duty) override {
    pwm = duty;
    pwmWrites++;
  }
};

struct Collected {
  std::vector<Message> msgs;
};
void collect(void* c, const Message& m) { static_cast<Collected*>(c)->msgs.push_back(m); }

const DevicePins kPins = {2, 5, 3, 6, false, true};

struct Rig {
  NullPins pins;
  Host host;
  DeviceConfig cfg;
  Device dev{cfg, kPins, pins, host};
  uint32_t now = 0;
  uint16_t hostSeq = 0;
  Rig() { dev.begin(0); }
  void send(Message m) {
    m.seq = hostSeq++;
    uint8_t buf[kMaxEncodedFrame + 1];
    size_t n = encodeFrame(m, buf);
    dev.onHostBytes(buf, n, now);
  }
  void drive(uint16_t seq, int32_t l, int32_t r) {
    Message m;
    m.type = MSG_DRIVE;
    m.f[DRIVE_SEQ] = seq;
    m.f[DRIVE_LEFT_UM_S] = l;
    m.f[DRIVE_RIGHT_UM_S] = r;
    send(m);
  }
  void set(int64_t rpm, int64_t accel) {
    Message m;
    m.type = MSG_SET;
    m.f[SET_LDS_TARGET_RPM] = rpm;
    m.f[SET_MAX_ACCEL_MM_S2] = accel;
    send(m);
  }
  void heartbeat(uint32_t token) {
    Message m;
    m.type = MSG_HEARTBEAT;
    m.f[HEARTBEAT_TOKEN] = token;
    send(m);
  }
  // Runs for `us` microseconds: the step ISR at its rate, poll() every 1 ms.
  void run(uint32_t us) {
    const uint32_t tickUs = 1000000 / StepGenerator::kTickHz;
    for (uint32_t t = 0; t < us; t += tickUs) {
      now += tickUs;
      dev.stepTick();
      if (now % 1000 == 0) dev.poll(now);
    }
  }
  std::vector<Message> received() {
    Collected c;
    LinkDecoder d(collect, &c);
    d.push(host.got.data(), host.got.size());
    CHECK_EQ(d.stats.errors(), 0u);
    return c.msgs;
  }
};

}  // namespace
