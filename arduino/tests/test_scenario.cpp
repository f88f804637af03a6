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

void onStatus(void* ctx, const Message& m);

struct Run {
  VirtualBoard board;
  uint32_t nowMs = 0;
  uint16_t seq = 0;
  std::vector<double> trips;
  WatchdogState last = WD_IDLE;
  std::string name;
  // A HEARTBEAT every `every` ms from `from` to `until` (the host's link keeping the device alive).
  long beatFrom = -1, beatEvery = 0, beatUntil = -1;
  // What the device said: the last STATUS it sent.
  LinkDecoder fromDevice{&onStatus, this};
  Message lastStatus, lastHello;
  bool haveStatus = false, haveHello = false;

  void boot() {
    DeviceConfig cfg;
    board.boot(cfg, 0);
    nowMs = 0;
    seq = 0;
    trips.clear();
    beatFrom = beatUntil = -1;
    haveStatus = haveHello = false;
    last = board.device().watchdog();
  }
  void heartbeat() {
    Message m;
    m.type = MSG_HEARTBEAT;
    m.f[HEARTBEAT_TOKEN] = seq;
    send(m);
  }
  void advance(long ms) {
    while (nowMs < static_cast<uint32_t>(ms)) {
      board.run(1000);
      nowMs++;
      fromDevice.push(board.usbOut(), board.usbOutLen());
      board.takeUsbOut();
      WatchdogState w = board.device().watchdog();
      if (w != last && w == WD_TRIPPED) trips.push_back(nowMs);
      last = w;
      long t = static_cast<long>(nowMs);
      if (beatFrom >= 0 && t >= beatFrom && t <= beatUntil && (t - beatFrom) % beatEvery == 0) heartbeat();
    }
  }
  void send(Message m) {
    m.seq = seq++;
    uint8_t buf[kMaxEncodedFrame + 1];
    size_t n = encodeFrame(m, buf);
    board.hostBytes(buf, n);
  }
};

void onStatus(void* ctx, const Message& m) {
  Run* r = static_cast<Run*>(ctx);
  if (m.type == MSG_HELLO) {
    r->lastHello = m;
    r->haveHello = true;
  }
  if (m.type != MSG_STATUS) return;
  r->lastStatus = m;
  r->haveStatus = true;
}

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
    if (msg == "heartbeats") {
      r.beatFrom = std::stol(t);
      r.beatEvery = num(line, "every");
      r.beatUntil = num(line, "until");
      r.heartbeat();
    } else if (msg == "stall") {
      r.board.stallLoop(static_cast<uint32_t>(num(line, "ms")) * 1000);
    } else if (!msg.empty()) {
      Message m;
      if (msg == "drive") {
        m.type = MSG_DRIVE;
        m.f[DRIVE_SEQ] = num(line, "seq");
        m.f[DRIVE_LEFT_UM_S] = num(line, "left");
        m.f[DRIVE_RIGHT_UM_S] = num(line, "right");
        m.f[DRIVE_CMD_AGE_MS] = field(line, "age").empty() ? 0 : num(line, "age");
      } else if (msg == "heartbeat") {
        m.type = MSG_HEARTBEAT;
        m.f[HEARTBEAT_TOKEN] = r.seq;
      } else if (msg == "stop") {
        m.type = MSG_STOP;
      } else if (msg == "set") {
        m.type = MSG_SET;
        m.f[SET_LDS_TARGET_RPM] = num(line, "rpm");
        m.f[SET_MAX_ACCEL_MM_S2] = num(line, "accel");
      } else {
        std::fprintf(stderr, "  unknown msg %s\n", msg.c_str());
        CHECK(false);
        continue;
      }
      r.send(m);
    } else if (probe == "speed") {
      CHECK_EQ(r.board.device().left().speedQ(), r.board.device().speedQ(num(line, "left")));
      CHECK_EQ(r.board.device().right().speedQ(), r.board.device().speedQ(num(line, "right")));
      checked++;
    } else if (probe == "moving") {
      bool moving = r.board.device().left().speedQ() != 0 || r.board.device().right().speedQ() != 0;
      CHECK_EQ(moving ? 1 : 0, std::stoi(field(line, "value")));
      checked++;
    } else if (exp == "setRefusals" || exp == "lastRefusal" || exp == "loopStalls" || exp == "staleCommands" || exp == "watchdogResets") {
      const DeviceCounters& c = r.board.device().counters();
      long got = exp == "setRefusals" ? c.setRefusals : exp == "lastRefusal" ? c.lastRefusal : exp == "loopStalls" ? c.loopStalls : exp == "staleCommands" ? c.staleCommands : r.board.watchdogResets();
      CHECK_EQ(got, num(line, "value"));
      checked++;
    } else if (exp == "hello") {
      CHECK(r.haveHello);
      CHECK_EQ(r.lastHello.f[HELLO_RESET_CAUSE], num(line, "resetCause"));
      CHECK(r.lastHello.f[HELLO_UPTIME_MS] < 10);
      CHECK_EQ(r.lastHello.f[HELLO_STOP_DECEL_MM_S2], 4000);
      checked++;
    } else if (exp == "statusRefusal") {
      CHECK(r.haveStatus);
      CHECK_EQ(r.lastStatus.f[STATUS_SET_REFUSALS], num(line, "count"));
      CHECK_EQ(r.lastStatus.f[STATUS_LAST_REFUSAL], num(line, "value"));
      checked++;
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
  CHECK(scenarios >= 8);
  CHECK(checked >= 40);
}
