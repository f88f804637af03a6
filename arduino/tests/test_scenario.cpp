// The firmware core against the shared device scenario (tests/vectors/device-scenario.json),
// which the VirtualDue (TypeScript) must follow too: same stale-DRIVE drops, same watchdog.
#include <cstdlib>
#include <sstream>

#include "../rumbo_due/src/rumbo/device.h"
#include "check.h"
#include "json_field.h"

using namespace rumbo;

namespace {

struct NullPins : PinOut {
  void write(uint8_t, bool) override {}
};
struct NullHal : DeviceHal {
  size_t availableForWrite() override { return 1 << 20; }
  size_t write(const uint8_t*, size_t n) override { return n; }
  void setLdsPwm(uint8_t) override {}
};

}  // namespace

TEST(firmware_follows_the_shared_device_scenario) {
  NullPins pins;
  NullHal hal;
  DeviceConfig cfg;
  const DevicePins p = {2, 5, 3, 6, false, true};
  Device dev(cfg, p, pins, hal);
  dev.begin(0);
  uint32_t nowUs = 0;
  uint16_t seq = 0;
  std::vector<double> trips;
  WatchdogState last = dev.watchdog();
  auto advance = [&](long ms) {
    while (nowUs < static_cast<uint32_t>(ms) * 1000) {
      nowUs += 1000;
      dev.poll(nowUs);
      if (dev.watchdog() != last && dev.watchdog() == WD_TRIPPED) trips.push_back(nowUs / 1000.0);
      last = dev.watchdog();
    }
  };
  std::stringstream ss(readFile("../tests/vectors/device-scenario.json"));
  std::string line;
  int checked = 0;
  while (std::getline(ss, line)) {
    std::string t = field(line, "t");
    if (t.empty()) continue;
    advance(std::stol(t));
    std::string msg = field(line, "msg"), probe = field(line, "probe"), exp = field(line, "expect");
    if (!msg.empty()) {
      Message m;
      m.seq = seq++;
      if (msg == "drive") {
        m.type = MSG_DRIVE;
        m.f[DRIVE_SEQ] = std::stol(field(line, "seq"));
        m.f[DRIVE_LEFT_UM_S] = std::stol(field(line, "left"));
        m.f[DRIVE_RIGHT_UM_S] = std::stol(field(line, "right"));
      } else if (msg == "heartbeat") {
        m.type = MSG_HEARTBEAT;
        m.f[HEARTBEAT_TOKEN] = m.seq;
      } else {
        m.type = MSG_STOP;
      }
      uint8_t buf[kMaxEncodedFrame + 1];
      size_t n = encodeFrame(m, buf);
      dev.onHostBytes(buf, n, nowUs);
    } else if (probe == "target") {
      CHECK_EQ(dev.left().targetQ(), dev.speedQ(std::stol(field(line, "left"))));
      CHECK_EQ(dev.right().targetQ(), dev.speedQ(std::stol(field(line, "right"))));
      checked++;
    } else if (probe == "watchdog") {
      CHECK_EQ(static_cast<int>(dev.watchdog()), std::stoi(field(line, "value")));
      checked++;
    } else if (exp == "staleDrives") {
      CHECK_EQ(static_cast<long>(dev.counters().staleDrives), std::stol(field(line, "value")));
      checked++;
    } else if (exp == "watchdogTrips") {
      CHECK_EQ(static_cast<long>(dev.counters().watchdogTrips), std::stol(field(line, "value")));
      checked++;
    } else if (exp == "tripMs") {
      size_t i = static_cast<size_t>(std::stoi(field(line, "index")));
      CHECK(i < trips.size());
      if (i < trips.size()) CHECK(std::abs(trips[i] - std::stod(field(line, "value"))) <= std::stod(field(line, "tol")));
      checked++;
    }
  }
  CHECK(checked >= 12);
}
