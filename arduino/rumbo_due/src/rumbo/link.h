// The link protocol (docs/link-protocol.md), byte-compatible with src/serial/link/.
// Frame before COBS: version u8, type u8, seq u16 LE, length u8, payload, CRC-16 LE.
// On the wire: COBS(frame) then 0x00. All integers little-endian.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace rumbo {

constexpr uint8_t kProtocolVersion = 2;
constexpr size_t kHeaderBytes = 5;
constexpr size_t kCrcBytes = 2;
constexpr size_t kMaxPayload = 240;
constexpr size_t kMaxRawFrame = kHeaderBytes + kMaxPayload + kCrcBytes;
constexpr size_t kMaxEncodedFrame = kMaxRawFrame + 1;  // one COBS block, no delimiter
constexpr size_t kMaxLdsFramesPerMessage = 10;

enum MsgType : uint8_t {
  MSG_HELLO = 0x01,
  MSG_LDS = 0x02,
  MSG_ODOM = 0x03,
  MSG_STATUS = 0x04,
  MSG_ECHO = 0x05,
  MSG_DRIVE = 0x10,
  MSG_STOP = 0x11,
  MSG_HEARTBEAT = 0x12,
  MSG_SET = 0x13,
};

enum WatchdogState : uint8_t { WD_IDLE = 0, WD_OK = 1, WD_TRIPPED = 2 };

// Field indices in wire order (Message::f), per type.
enum HelloField { HELLO_FW_MAJOR, HELLO_FW_MINOR, HELLO_FW_PATCH, HELLO_PROTOCOL, HELLO_WHEEL_RADIUS_UM, HELLO_WHEEL_BASE_UM, HELLO_STEPS_PER_REV, HELLO_MICROSTEPS, HELLO_MAX_SPEED_MM_S, HELLO_MAX_ACCEL_MM_S2, HELLO_LDS_TARGET_RPM, HELLO_STOP_DECEL_MM_S2, HELLO_UPTIME_MS, HELLO_RESET_CAUSE };
enum LdsField { LDS_DEVICE_TIME_US };
enum OdomField { ODOM_DEVICE_TIME_US, ODOM_LEFT_STEPS, ODOM_RIGHT_STEPS };
enum StatusField { STATUS_DEVICE_TIME_US, STATUS_LDS_RPM64, STATUS_LDS_PWM, STATUS_WATCHDOG, STATUS_LDS_TARGET_RPM, STATUS_TX_DROPPED, STATUS_LDS_CHECKSUM_ERRORS, STATUS_LDS_SKIPPED_BYTES, STATUS_RX_ERRORS, STATUS_STALE_DRIVES, STATUS_WATCHDOG_TRIPS, STATUS_SET_REFUSALS, STATUS_LAST_REFUSAL, STATUS_LOOP_STALLS };
enum EchoField { ECHO_TOKEN, ECHO_DEVICE_TIME_US };
enum DriveField { DRIVE_SEQ, DRIVE_LEFT_UM_S, DRIVE_RIGHT_UM_S, DRIVE_CMD_AGE_MS };
enum HeartbeatField { HEARTBEAT_TOKEN };
enum SetField { SET_LDS_TARGET_RPM, SET_MAX_ACCEL_MM_S2 };

// Why the device refused the last SET (STATUS lastRefusal).
enum Refusal : uint8_t { REFUSAL_NONE = 0, REFUSAL_LDS_RPM = 1, REFUSAL_ACCEL = 2 };
// Why the device last started (HELLO resetCause): the SAM3X's RSTC_SR.RSTTYP.
enum ResetCause : uint8_t { RESET_POWER_ON = 0, RESET_BACKUP = 1, RESET_WATCHDOG = 2, RESET_SOFTWARE = 3, RESET_USER = 4 };

constexpr size_t kMaxFields = 16;

// A decoded message: numeric fields in wire order; LDS also carries raw XV-11 bytes.
struct Message {
  uint8_t type = 0;
  uint16_t seq = 0;
  uint8_t nf = 0;
  int64_t f[kMaxFields] = {};
  const uint8_t* lds = nullptr;  // points into the decoder's buffer, valid during the callback
  uint8_t ldsLen = 0;
};

// Number of fixed fields of a type, or -1 for an unknown type.
int fieldCount(uint8_t type);
// Payload size of a fixed-layout type (LDS: the 4-byte time only), or -1.
int layoutSize(uint8_t type);

// Encodes m's payload into out (kMaxPayload bytes); returns its length or -1 if a field
// does not fit its wire type.
int encodePayload(const Message& m, uint8_t* out);
// Parses a payload; returns false for an unknown type or a wrong length.
bool decodePayload(uint8_t type, const uint8_t* p, size_t n, Message& m);
// A whole wire frame (COBS + trailing 0x00) into out (kMaxEncodedFrame + 1 bytes);
// returns its length, or 0 when the message does not encode.
size_t encodeFrame(const Message& m, uint8_t* out);

struct LinkStats {
  uint32_t frames = 0, cobsErrors = 0, crcErrors = 0, oversize = 0, badMessages = 0;
  uint32_t errors() const { return cobsErrors + crcErrors + oversize + badMessages; }
};

// Streaming decoder: splits on 0x00, bounded buffer, oversize frames dropped whole.
class LinkDecoder {
 public:
  typedef void (*Handler)(void* ctx, const Message& m);
  LinkDecoder(Handler h, void* ctx) : handler_(h), ctx_(ctx) {}
  void push(const uint8_t* data, size_t n);
  void push(uint8_t b);
  LinkStats stats;

 private:
  void frame();
  Handler handler_;
  void* ctx_;
  uint8_t buf_[kMaxEncodedFrame];
  uint8_t raw_[kMaxEncodedFrame];
  size_t len_ = 0;
  bool overflow_ = false;
};

}  // namespace rumbo
