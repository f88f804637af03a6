// The WebAssembly face of the virtual board (src/serial/firmware/ loads it): one board per
// instance, plain C functions over numbers and buffers in linear memory. Bytes in, bytes
// out, a clock the caller advances; the wheels' microsteps and the LDS motor's duty out.
// Also the link codec alone, so the shared link vectors run against this build too.
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "../rumbo_due/src/rumbo/cobs.h"
#include "../rumbo_due/src/rumbo/crc16.h"
#include "../rumbo_due/src/rumbo/link.h"
#include "virtual_board.h"

#define EXPORT extern "C" __attribute__((visibility("default")))

using namespace rumbo;

namespace {
VirtualBoard board;
uint8_t inBuf[4096];
uint8_t scratch[1024];
double fields[kMaxFields];
}  // namespace

// The board --------------------------------------------------------------------------------

EXPORT uint8_t* rumbo_in_buf() { return inBuf; }
EXPORT uint32_t rumbo_in_buf_size() { return sizeof inBuf; }

// Power-on with the robot's numbers (DeviceConfig's defaults for the rest), clock at nowUs.
EXPORT void rumbo_boot(uint32_t wheelRadiusUm, uint32_t wheelBaseUm, uint32_t stepsPerRev, uint32_t microsteps,
                       uint32_t maxSpeedMmS, uint32_t maxAccelMmS2, uint32_t ldsTargetRpm, uint32_t nowUs) {
  DeviceConfig c;
  c.wheelRadiusUm = wheelRadiusUm;
  c.wheelBaseUm = wheelBaseUm;
  c.stepsPerRev = static_cast<uint16_t>(stepsPerRev);
  c.microsteps = static_cast<uint8_t>(microsteps);
  c.maxWheelSpeedMmS = static_cast<uint16_t>(maxSpeedMmS);
  c.maxWheelAccelMmS2 = static_cast<uint16_t>(maxAccelMmS2);
  c.ldsTargetRpm = static_cast<uint16_t>(ldsTargetRpm);
  board.boot(c, nowUs);
}

// n bytes from rumbo_in_buf(): host → device (USB) or LDS → device (UART). 1 if taken.
EXPORT uint32_t rumbo_host_bytes(uint32_t n) { return n <= sizeof inBuf && board.hostBytes(inBuf, n); }
EXPORT uint32_t rumbo_lds_bytes(uint32_t n) { return n <= sizeof inBuf && board.ldsBytes(inBuf, n); }
EXPORT void rumbo_run(uint32_t us) { board.run(us); }
EXPORT void rumbo_set_usb(uint32_t state) { board.setUsb(static_cast<UsbState>(state)); }
EXPORT const uint8_t* rumbo_out_buf() { return board.usbOut(); }
EXPORT uint32_t rumbo_out_len() { return static_cast<uint32_t>(board.usbOutLen()); }
EXPORT void rumbo_out_take() { board.takeUsbOut(); }

EXPORT uint32_t rumbo_now_us() { return board.nowUs(); }
EXPORT uint32_t rumbo_watchdog() { return board.device().watchdog(); }
// The wheels as their drivers saw them [microsteps, forward positive], and as the firmware counts them.
EXPORT int32_t rumbo_left_position() { return board.leftMotor().position; }
EXPORT int32_t rumbo_right_position() { return board.rightMotor().position; }
EXPORT int32_t rumbo_left_steps() { return board.device().left().position(); }
EXPORT int32_t rumbo_right_steps() { return board.device().right().position(); }
EXPORT uint32_t rumbo_pulse_violations() { return board.leftMotor().violations + board.rightMotor().violations; }
// Speeds and targets [steps/s × 16], and the conversion the firmware uses.
EXPORT int32_t rumbo_left_speed_q() { return board.device().left().speedQ(); }
EXPORT int32_t rumbo_right_speed_q() { return board.device().right().speedQ(); }
EXPORT int32_t rumbo_left_target_q() { return board.device().left().targetQ(); }
EXPORT int32_t rumbo_right_target_q() { return board.device().right().targetQ(); }
EXPORT int32_t rumbo_speed_q(int32_t umPerS) { return board.device().speedQ(umPerS); }
EXPORT uint32_t rumbo_lds_pwm() { return board.ldsPwm(); }
EXPORT uint32_t rumbo_stale_drives() { return board.device().counters().staleDrives; }
EXPORT uint32_t rumbo_watchdog_trips() { return board.device().counters().watchdogTrips; }
EXPORT uint32_t rumbo_drives() { return board.device().counters().drives; }
EXPORT uint32_t rumbo_heartbeats() { return board.device().counters().heartbeats; }
EXPORT uint32_t rumbo_rx_errors() { return board.device().rx().errors(); }
EXPORT uint32_t rumbo_tx_dropped() { return board.device().tx().dropped; }
EXPORT uint32_t rumbo_last_host_us() { return board.device().lastHostUs(); }
EXPORT uint32_t rumbo_last_trip_us() { return board.lastTripUs(); }
EXPORT uint32_t rumbo_wheels_stopped_us() { return board.wheelsStoppedUs(); }
EXPORT uint32_t rumbo_lds_checksum_errors() { return board.device().lds().checksumErrors; }
EXPORT uint32_t rumbo_set_refusals() { return board.device().counters().setRefusals; }
EXPORT uint32_t rumbo_last_refusal() { return board.device().counters().lastRefusal; }
EXPORT uint32_t rumbo_loop_stalls() { return board.device().counters().loopStalls; }
EXPORT uint32_t rumbo_stale_commands() { return board.device().counters().staleCommands; }
EXPORT uint32_t rumbo_watchdog_resets() { return board.watchdogResets(); }
// loop() stops running for us; the step interrupt and the hardware watchdog carry on.
EXPORT void rumbo_stall_loop(uint32_t us) { board.stallLoop(us); }

// The link codec alone --------------------------------------------------------------------

namespace {
LinkDecoder* decoder = nullptr;
alignas(LinkDecoder) uint8_t decoderStorage[sizeof(LinkDecoder)] = {};
uint32_t decoded = 0, lastType = 0, lastSeq = 0, lastLdsLen = 0;

void onDecoded(void*, const Message& m) {
  decoded++;
  lastType = m.type;
  lastSeq = m.seq;
  for (size_t i = 0; i < kMaxFields; i++) fields[i] = static_cast<double>(m.f[i]);
  lastLdsLen = m.ldsLen;
  if (m.ldsLen) memcpy(scratch, m.lds, m.ldsLen);
}
}  // namespace

EXPORT double* rumbo_fields() { return fields; }
EXPORT uint32_t rumbo_max_fields() { return kMaxFields; }
EXPORT uint8_t* rumbo_scratch() { return scratch; }
EXPORT uint32_t rumbo_crc16(uint32_t n) { return crc16(inBuf, n); }
EXPORT uint32_t rumbo_cobs_encode(uint32_t n) { return n <= 600 ? static_cast<uint32_t>(cobsEncode(inBuf, n, scratch)) : 0; }
EXPORT int32_t rumbo_cobs_decode(uint32_t n) { return n <= sizeof scratch ? cobsDecode(inBuf, n, scratch) : -1; }

// A fresh decoder; then rumbo_link_push feeds it bytes from rumbo_in_buf(). After each push:
// how many messages it delivered, the last one's type, seq, fields (rumbo_fields()) and LDS
// bytes (rumbo_scratch()), and its error counters by kind.
EXPORT void rumbo_link_reset() {
  decoder = new (decoderStorage) LinkDecoder(&onDecoded, nullptr);
  decoded = lastType = lastSeq = lastLdsLen = 0;
}
EXPORT void rumbo_link_push(uint32_t n) {
  if (decoder && n <= sizeof inBuf) decoder->push(inBuf, n);
}
EXPORT uint32_t rumbo_link_decoded() { return decoded; }
EXPORT uint32_t rumbo_link_type() { return lastType; }
EXPORT uint32_t rumbo_link_seq() { return lastSeq; }
EXPORT uint32_t rumbo_link_lds_len() { return lastLdsLen; }
EXPORT uint32_t rumbo_link_errors(uint32_t kind) {
  if (!decoder) return 0;
  const LinkStats& s = decoder->stats;
  switch (kind) {
    case 0: return s.cobsErrors;
    case 1: return s.crcErrors;
    case 2: return s.oversize;
    case 3: return s.badMessages;
    default: return s.errors();
  }
}
// Encodes type/seq with rumbo_fields() (and, for LDS, ldsLen bytes from rumbo_in_buf()) as
// a wire frame into rumbo_scratch(); returns its length, 0 when it does not encode.
EXPORT uint32_t rumbo_link_encode(uint32_t type, uint32_t seq, uint32_t ldsLen) {
  Message m;
  m.type = static_cast<uint8_t>(type);
  m.seq = static_cast<uint16_t>(seq);
  for (size_t i = 0; i < kMaxFields; i++) m.f[i] = static_cast<int64_t>(fields[i]);
  if (ldsLen > 240) return 0;
  m.lds = inBuf;
  m.ldsLen = static_cast<uint8_t>(ldsLen);
  return static_cast<uint32_t>(encodeFrame(m, scratch));
}
