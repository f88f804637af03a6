// The firmware on the virtual board against the shared device scenarios
// (tests/vectors/device-scenario.json). The WebAssembly build of the same board runs the
// same file in tests/serial/device-scenario.test.ts: both must pass every line.
#include <cstdlib>
#include <sstream>

#include "../virtual/virtual_board.h"
#include "check.h"
#include "json_field.h"

using namespace rumbo;

namespace {

struct Run {
  VirtualBoard board;
  uint32_t nowMs = 0;
  uint16_t seq = 0;
  std::vector<double> trips;
  WatchdogState last = WD_IDLE;
  std::string name;

  void boot() {
    DeviceConfig cfg;
    board.boot(cfg, 0);
    nowMs = 0;
    seq = 0;
    trips.clear();
    last = board.device().watchdog();
  }
  void advance(long ms) {
    while (nowMs < static_cast<uint32_t>(ms)) {
      board.run(1000);
      nowMs++;
      WatchdogState w = board.device().watchdog();
      if (w != last && w == WD_TRIPPED) trips.push_back(nowMs);
      last = w;
    }
  }
  void send(Message m) {
    m.seq = seq++;
    uint8_t buf[kMaxEncodedFrame + 1];
    size_t n = encodeFrame(m, buf);
    board.hostBytes(buf, n);
  }
};

long num(const std::string& line, const char* key) { return std::stol(field(line, key)); }

}  // namespace

TEST(firmware_follows_the_shared_device_scenarios) {
  std::stringstream ss(readFile("../tests/vectors/device-scenario.json"));
  std::string line;
  int checked = 0, scenarios = 0;
  Run r;
  while (std::getline(ss, line)) {
    std::string sc = field(line, "scenario");
    if (!sc.empty()) {
      r.boot();
      r.name = sc;
      scenarios++;
      continue;
    }
    std::string t = field(line, "t");
    if (t.empty()) continue;
    r.advance(std::stol(t));
    std::string msg = field(line, "msg"), probe = field(line, "probe"), exp = field(line, "expect");
    int before = g_failures;
    if (!msg.empty()) {
      Message m;
      if (msg == "drive") {
        m.type = MSG_DRIVE;
        m.f[DRIVE_SEQ] = num(line, "seq");
        m.f[DRIVE_LEFT_UM_S] = num(line, "left");
        m.f[DRIVE_RIGHT_UM_S] = num(line, "right");
      } else if (msg == "heartbeat") {
        m.type = MSG_HEARTBEAT;
        m.f[HEARTBEAT_TOKEN] = r.seq;
      } else if (msg == "stop") {
        m.type = MSG_STOP;
      } else {
        std::fprintf(stderr, "  unknown msg %s\n", msg.c_str());
        CHECK(false);
        continue;
      }
      r.send(m);
    } else if (probe == "target") {
      CHECK_EQ(r.board.device().left().targetQ(), r.board.device().speedQ(num(line, "left")));
      CHECK_EQ(r.board.device().right().targetQ(), r.board.device().speedQ(num(line, "right")));
      checked++;
    } else if (probe == "watchdog") {
      CHECK_EQ(static_cast<int>(r.board.device().watchdog()), std::stoi(field(line, "value")));
      checked++;
    } else if (exp == "staleDrives") {
      CHECK_EQ(static_cast<long>(r.board.device().counters().staleDrives), num(line, "value"));
      checked++;
    } else if (exp == "watchdogTrips") {
      CHECK_EQ(static_cast<long>(r.board.device().counters().watchdogTrips), num(line, "value"));
      checked++;
    } else if (exp == "tripMs") {
      size_t i = static_cast<size_t>(num(line, "index"));
      CHECK(i < r.trips.size());
      if (i < r.trips.size()) CHECK(std::abs(r.trips[i] - std::stod(field(line, "value"))) <= std::stod(field(line, "tol")));
      checked++;
    } else {
      std::fprintf(stderr, "  unknown step: %s\n", line.c_str());
      CHECK(false);
    }
    if (g_failures != before) std::fprintf(stderr, "  in scenario \"%s\" at %s\n", r.name.c_str(), line.c_str());
  }
  CHECK(scenarios >= 1);
  CHECK(checked >= 12);
}
