#include "link.h"

#include <string.h>

#include "cobs.h"
#include "crc16.h"

namespace rumbo {

namespace {

enum Kind : uint8_t { U8 = 1, U16 = 2, U32 = 4, I32 = 0x84 };

struct Layout {
  uint8_t type;
  uint8_t n;
  Kind kinds[kMaxFields];
};

// Wire order, as src/serial/link/messages.ts LAYOUTS.
const Layout kLayouts[] = {
    {MSG_HELLO, 14, {U8, U8, U8, U8, U32, U32, U16, U8, U16, U16, U16, U16, U32, U8}},
    {MSG_LDS, 1, {U32}},
    {MSG_ODOM, 3, {U32, I32, I32}},
    {MSG_STATUS, 14, {U32, U16, U8, U8, U16, U32, U32, U32, U32, U32, U16, U16, U8, U16}},
    {MSG_ECHO, 2, {U32, U32}},
    {MSG_DRIVE, 4, {U16, I32, I32, U16}},
    {MSG_STOP, 0, {}},
    {MSG_HEARTBEAT, 1, {U32}},
    {MSG_SET, 2, {U16, U16}},
};

const Layout* layoutOf(uint8_t type) {
  for (const Layout& l : kLayouts)
    if (l.type == type) return &l;
  return nullptr;
}

int bytesOf(Kind k) { return k & 0x0F; }

}  // namespace

int fieldCount(uint8_t type) {
  const Layout* l = layoutOf(type);
  return l ? l->n : -1;
}

int layoutSize(uint8_t type) {
  const Layout* l = layoutOf(type);
  if (!l) return -1;
  int s = 0;
  for (int i = 0; i < l->n; i++) s += bytesOf(l->kinds[i]);
  return s;
}

int encodePayload(const Message& m, uint8_t* out) {
  const Layout* l = layoutOf(m.type);
  if (!l) return -1;
  int o = 0;
  for (int i = 0; i < l->n; i++) {
    int64_t v = m.f[i];
    switch (l->kinds[i]) {
      case U8:
        if (v < 0 || v > 0xFF) return -1;
        break;
      case U16:
        if (v < 0 || v > 0xFFFF) return -1;
        break;
      case U32:
        if (v < 0 || v > 0xFFFFFFFFLL) return -1;
        break;
      case I32:
        if (v < -2147483648LL || v > 2147483647LL) return -1;
        break;
    }
    uint32_t u = static_cast<uint32_t>(v);
    for (int b = 0; b < bytesOf(l->kinds[i]); b++) out[o++] = static_cast<uint8_t>(u >> (8 * b));
  }
  if (m.type == MSG_LDS) {
    if (m.ldsLen == 0 || m.ldsLen % 22 != 0 || m.ldsLen / 22 > kMaxLdsFramesPerMessage) return -1;
    memcpy(out + o, m.lds, m.ldsLen);
    o += m.ldsLen;
  }
  return o;
}

bool decodePayload(uint8_t type, const uint8_t* p, size_t n, Message& m) {
  const Layout* l = layoutOf(type);
  if (!l) return false;
  size_t fixed = static_cast<size_t>(layoutSize(type));
  if (type == MSG_LDS) {
    if (n <= fixed || (n - fixed) % 22 != 0) return false;
  } else if (n != fixed) {
    return false;
  }
  m.type = type;
  m.nf = l->n;
  size_t o = 0;
  for (int i = 0; i < l->n; i++) {
    uint32_t u = 0;
    int nb = bytesOf(l->kinds[i]);
    for (int b = 0; b < nb; b++) u |= static_cast<uint32_t>(p[o + b]) << (8 * b);
    o += nb;
    m.f[i] = l->kinds[i] == I32 ? static_cast<int64_t>(static_cast<int32_t>(u)) : static_cast<int64_t>(u);
  }
  if (type == MSG_LDS) {
    m.lds = p + o;
    m.ldsLen = static_cast<uint8_t>(n - o);
  } else {
    m.lds = nullptr;
    m.ldsLen = 0;
  }
  return true;
}

size_t encodeFrame(const Message& m, uint8_t* out) {
  uint8_t raw[kMaxRawFrame];
  int n = encodePayload(m, raw + kHeaderBytes);
  if (n < 0 || static_cast<size_t>(n) > kMaxPayload) return 0;
  raw[0] = kProtocolVersion;
  raw[1] = m.type;
  raw[2] = static_cast<uint8_t>(m.seq);
  raw[3] = static_cast<uint8_t>(m.seq >> 8);
  raw[4] = static_cast<uint8_t>(n);
  uint16_t c = crc16(raw, kHeaderBytes + n);
  raw[kHeaderBytes + n] = static_cast<uint8_t>(c);
  raw[kHeaderBytes + n + 1] = static_cast<uint8_t>(c >> 8);
  size_t len = cobsEncode(raw, kHeaderBytes + n + kCrcBytes, out);
  out[len++] = 0;
  return len;
}

void LinkDecoder::push(const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; i++) push(data[i]);
}

void LinkDecoder::push(uint8_t b) {
  if (b != 0) {
    if (len_ < sizeof buf_)
      buf_[len_++] = b;
    else
      overflow_ = true;
    return;
  }
  if (overflow_)
    stats.oversize++;
  else if (len_ > 0)
    frame();
  len_ = 0;
  overflow_ = false;
}

void LinkDecoder::frame() {
  int n = cobsDecode(buf_, len_, raw_);
  if (n < 0) {
    stats.cobsErrors++;
    return;
  }
  if (n < static_cast<int>(kHeaderBytes + kCrcBytes)) {
    stats.badMessages++;
    return;
  }
  size_t body = static_cast<size_t>(n) - kCrcBytes;
  uint16_t want = static_cast<uint16_t>(raw_[body] | (raw_[body + 1] << 8));
  if (crc16(raw_, body) != want) {
    stats.crcErrors++;
    return;
  }
  if (raw_[0] != kProtocolVersion || raw_[4] != body - kHeaderBytes) {
    stats.badMessages++;
    return;
  }
  Message m;
  if (!decodePayload(raw_[1], raw_ + kHeaderBytes, body - kHeaderBytes, m)) {
    stats.badMessages++;
    return;
  }
  m.seq = static_cast<uint16_t>(raw_[2] | (raw_[3] << 8));
  stats.frames++;
  handler_(ctx_, m);
}

}  // namespace rumbo
