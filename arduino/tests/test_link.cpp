// The link codec against the vectors shared with the TypeScript codec
// (tests/vectors/link.json, written by tests/vectors/generate.ts), plus a randomised
// decoder fuzz test.
#include <cstring>
#include <sstream>

#include "../rumbo_due/src/rumbo/cobs.h"
#include "../rumbo_due/src/rumbo/crc16.h"
#include "../rumbo_due/src/rumbo/link.h"
#include "check.h"
#include "json_field.h"

using namespace rumbo;

namespace {

std::vector<std::string> vectorLines(const std::string& kind) {
  std::stringstream ss(readFile("../tests/vectors/link.json"));
  std::vector<std::string> out;
  std::string line;
  while (std::getline(ss, line))
    if (field(line, "kind") == kind) out.push_back(line);
  return out;
}

struct Collected {
  std::vector<Message> msgs;
  std::vector<std::vector<uint8_t>> lds;
};
void collect(void* ctx, const Message& m) {
  auto* c = static_cast<Collected*>(ctx);
  c->msgs.push_back(m);
  c->lds.emplace_back(m.lds, m.lds + m.ldsLen);
}

}  // namespace

TEST(crc16_check_value) {
  const char* s = "123456789";
  CHECK_EQ(crc16(reinterpret_cast<const uint8_t*>(s), 9), 0x29B1);
  CHECK_EQ(kCrc16Check, 0x29B1);
  auto v = vectorLines("crc");
  CHECK_EQ(v.size(), 1u);
  CHECK_EQ(std::stol(field(v[0], "value")), 0x29B1);
}

TEST(cobs_vectors) {
  auto v = vectorLines("cobs");
  CHECK(v.size() >= 5);
  for (auto& line : v) {
    auto raw = fromHex(field(line, "raw"));
    uint8_t enc[600], dec[600];
    size_t n = cobsEncode(raw.data(), raw.size(), enc);
    CHECK(toHex(enc, n) == field(line, "frame"));
    auto fr = fromHex(field(line, "frame"));
    int m = cobsDecode(fr.data(), fr.size(), dec);
    CHECK(m >= 0 && toHex(dec, static_cast<size_t>(m)) == field(line, "raw"));
  }
}

TEST(cobs_block_boundaries) {
  // Each buffer is followed by a non-zero byte the decoder must not read (n excludes it).
  uint8_t dec[300];
  const uint8_t exact[] = {0x03, 0x11, 0x22, 0x55};
  CHECK_EQ(cobsDecode(exact, 3, dec), 2);
  const uint8_t overrun[] = {0x04, 0x11, 0x22, 0x55};
  CHECK_EQ(cobsDecode(overrun, 3, dec), -1);
  const uint8_t second[] = {0x02, 0x07, 0x03, 0x01, 0x55};
  CHECK_EQ(cobsDecode(second, 4, dec), -1);
  const uint8_t lone[] = {0x02, 0x55};
  CHECK_EQ(cobsDecode(lone, 1, dec), -1);
  const uint8_t zero[] = {0x03, 0x11, 0x00};
  CHECK_EQ(cobsDecode(zero, 3, dec), -1);
  uint8_t full[257];
  full[0] = 0xFF;
  for (int i = 1; i < 256; i++) full[i] = static_cast<uint8_t>(i);
  full[256] = 0x55;
  CHECK_EQ(cobsDecode(full, 255, dec), 254);
  CHECK_EQ(cobsDecode(full, 254, dec), -1);
}

TEST(cobs_rejects_a_zero_code_byte) {
  uint8_t dec[8];
  const uint8_t zeroCode[] = {0x00};
  CHECK_EQ(cobsDecode(zeroCode, 1, dec), -1);
  const uint8_t zeroSecond[] = {0x02, 0x11, 0x00, 0x11};
  CHECK_EQ(cobsDecode(zeroSecond, 4, dec), -1);
}

// Each wire type at its limits: the largest and smallest values encode, one beyond does not.
TEST(encode_field_ranges_at_their_limits) {
  uint8_t out[kMaxPayload];
  auto fits = [&](uint8_t type, int idx, int64_t v) {
    Message m;
    m.type = type;
    m.f[idx] = v;
    return encodePayload(m, out) >= 0;
  };
  // HELLO field 0 fwMajor u8, 6 stepsPerRev u16, 12 uptimeMs u32; DRIVE field 1 leftUmS i32.
  CHECK(fits(MSG_HELLO, 0, 0xFF));
  CHECK(!fits(MSG_HELLO, 0, 0x100));
  CHECK(!fits(MSG_HELLO, 0, -1));
  CHECK(fits(MSG_HELLO, 6, 0xFFFF));
  CHECK(!fits(MSG_HELLO, 6, 0x10000));
  CHECK(!fits(MSG_HELLO, 6, -1));
  CHECK(fits(MSG_HELLO, 12, 0xFFFFFFFFLL));
  CHECK(!fits(MSG_HELLO, 12, 0x100000000LL));
  CHECK(!fits(MSG_HELLO, 12, -1));
  CHECK(fits(MSG_DRIVE, 1, 2147483647LL));
  CHECK(fits(MSG_DRIVE, 1, -2147483648LL));
  CHECK(!fits(MSG_DRIVE, 1, 2147483648LL));
  CHECK(!fits(MSG_DRIVE, 1, -2147483649LL));
  CHECK_EQ(fieldCount(MSG_HELLO), 14);
  CHECK_EQ(fieldCount(0x7F), -1);
  CHECK_EQ(layoutSize(MSG_HELLO), 28);
  CHECK_EQ(layoutSize(MSG_STATUS), 37);
  CHECK_EQ(layoutSize(0x7F), -1);
  Message unknown;
  unknown.type = 0x7F;
  CHECK_EQ(encodePayload(unknown, out), -1);
}

// LDS carries 1 to kMaxLdsFramesPerMessage whole 22-byte XV-11 frames, both ways.
TEST(lds_payload_lengths_at_their_limits) {
  uint8_t frames[22 * (kMaxLdsFramesPerMessage + 1)];
  for (size_t i = 0; i < sizeof frames; i++) frames[i] = static_cast<uint8_t>(i | 1);
  uint8_t out[kMaxPayload + 32];
  auto encodes = [&](size_t len) {
    Message m;
    m.type = MSG_LDS;
    m.lds = frames;
    m.ldsLen = static_cast<uint8_t>(len);
    return encodePayload(m, out);
  };
  CHECK_EQ(encodes(22), 4 + 22);
  CHECK_EQ(encodes(22 * kMaxLdsFramesPerMessage), static_cast<int>(4 + 22 * kMaxLdsFramesPerMessage));
  CHECK_EQ(encodes(0), -1);
  CHECK_EQ(encodes(23), -1);
  CHECK_EQ(encodes(21), -1);
  CHECK_EQ(encodes(22 * (kMaxLdsFramesPerMessage + 1)), -1);
  Message back;
  uint8_t p[4 + 44] = {1, 2, 3, 4};
  CHECK(decodePayload(MSG_LDS, p, 4 + 22, back));
  CHECK_EQ(back.ldsLen, 22);
  CHECK(decodePayload(MSG_LDS, p, 4 + 44, back));
  CHECK(!decodePayload(MSG_LDS, p, 4, back));
  CHECK(!decodePayload(MSG_LDS, p, 4 + 21, back));
  CHECK(!decodePayload(MSG_LDS, p, 4 + 23, back));
  CHECK(!decodePayload(MSG_ECHO, p, 7, back));
  CHECK(decodePayload(MSG_ECHO, p, 8, back));
  CHECK(!decodePayload(0x7F, p, 0, back));
}

// Empty frames are ignored; a frame too short for a header and CRC is a bad message (not a
// CRC error); the largest buffer is kMaxEncodedFrame bytes, one more is oversize.
TEST(stream_empty_short_and_oversize_frames) {
  Collected c;
  LinkDecoder d(collect, &c);
  const uint8_t empties[] = {0x00, 0x00, 0x00};
  d.push(empties, sizeof empties);
  CHECK_EQ(d.stats.errors(), 0u);
  // COBS of 02 11 05 (three raw bytes) and of six raw bytes 02 11 05 00 00 01.
  const uint8_t three[] = {0x04, 0x02, 0x11, 0x05, 0x00};
  d.push(three, sizeof three);
  const uint8_t six[] = {0x04, 0x02, 0x11, 0x05, 0x01, 0x02, 0x01, 0x00};
  d.push(six, sizeof six);
  CHECK_EQ(d.stats.badMessages, 2u);
  CHECK_EQ(d.stats.crcErrors, 0u);
  std::vector<uint8_t> big(kMaxEncodedFrame, 0x42);
  big.push_back(0);
  d.push(big.data(), big.size());
  CHECK_EQ(d.stats.oversize, 0u);
  std::vector<uint8_t> bigger(kMaxEncodedFrame + 1, 0x42);
  bigger.push_back(0);
  d.push(bigger.data(), bigger.size());
  CHECK_EQ(d.stats.oversize, 1u);
  // Still in step: a good frame decodes and is counted once.
  Message stop;
  stop.type = MSG_STOP;
  uint8_t out[kMaxEncodedFrame + 1];
  size_t len = encodeFrame(stop, out);
  d.push(out, len);
  CHECK_EQ(c.msgs.size(), 1u);
  CHECK_EQ(d.stats.frames, 1u);
  // A message with a field that does not fit makes no frame at all.
  Message drive;
  drive.type = MSG_DRIVE;
  drive.f[0] = 0x10000;
  CHECK_EQ(encodeFrame(drive, out), 0u);
}

TEST(stream_rejects_a_block_one_byte_short_after_a_longer_frame) {
  // A longer frame first leaves non-zero bytes in the receive buffer past the short one's end.
  Collected c;
  LinkDecoder d(collect, &c);
  std::vector<uint8_t> echo;
  for (auto& line : vectorLines("msg"))
    if (field(line, "name") == "echo") echo = fromHex(field(line, "frame"));
  CHECK(echo.size() > 10);
  d.push(echo.data(), echo.size());
  const uint8_t bad[] = {0x04, 0x01, 0x02, 0x00, 0x02, 0x07, 0x03, 0x01, 0x00};
  d.push(bad, sizeof bad);
  CHECK_EQ(c.msgs.size(), 1u);
  CHECK_EQ(d.stats.cobsErrors, 2u);
  CHECK_EQ(d.stats.errors(), 2u);
}

TEST(message_vectors_decode_and_reencode_byte_for_byte) {
  auto v = vectorLines("msg");
  CHECK(v.size() >= 9);
  for (auto& line : v) {
    Collected c;
    LinkDecoder d(collect, &c);
    auto fr = fromHex(field(line, "frame"));
    d.push(fr.data(), fr.size());
    CHECK_EQ(d.stats.errors(), 0u);
    CHECK_EQ(c.msgs.size(), 1u);
    if (c.msgs.size() != 1) continue;
    Message m = c.msgs[0];
    CHECK_EQ(m.type, std::stoi(field(line, "type")));
    CHECK_EQ(m.seq, std::stoi(field(line, "seq")));
    std::stringstream fs(field(line, "fields"));
    std::string item;
    int i = 0;
    while (std::getline(fs, item, ',')) {
      CHECK_EQ(m.f[i], std::stoll(item));
      i++;
    }
    CHECK_EQ(i, fieldCount(m.type));
    m.lds = c.lds[0].data();
    uint8_t payload[kMaxPayload];
    int n = encodePayload(m, payload);
    CHECK(n >= 0 && toHex(payload, static_cast<size_t>(n)) == field(line, "payload"));
    uint8_t out[kMaxEncodedFrame + 1];
    size_t len = encodeFrame(m, out);
    CHECK(toHex(out, len) == field(line, "frame"));
  }
}

TEST(reject_vectors_are_counted_and_the_next_frame_decodes) {
  auto v = vectorLines("reject");
  CHECK(v.size() >= 5);
  for (auto& line : v) {
    Collected c;
    LinkDecoder d(collect, &c);
    auto fr = fromHex(field(line, "frame"));
    d.push(fr.data(), fr.size());
    CHECK_EQ(c.msgs.size(), 1u);
    if (!c.msgs.empty()) CHECK_EQ(c.msgs[0].type, MSG_STOP);
    CHECK_EQ(d.stats.errors(), 1u);
    std::string r = field(line, "reason");
    uint32_t counted = r == "crc" ? d.stats.crcErrors : r == "message" ? d.stats.badMessages : r == "cobs" ? d.stats.cobsErrors : d.stats.oversize;
    CHECK_EQ(counted, 1u);
  }
}

TEST(encode_refuses_fields_that_do_not_fit) {
  Message m;
  m.type = MSG_DRIVE;
  m.f[DRIVE_SEQ] = 70000;
  uint8_t out[kMaxEncodedFrame + 1];
  CHECK_EQ(encodeFrame(m, out), 0u);
}

TEST(link_decoder_fuzz_garbage_truncation_flips_oversize) {
  auto v = vectorLines("msg");
  std::vector<std::vector<uint8_t>> frames;
  for (auto& line : v) frames.push_back(fromHex(field(line, "frame")));
  Message hb;
  hb.type = MSG_HEARTBEAT;
  hb.seq = 1;
  hb.f[HEARTBEAT_TOKEN] = 0xC0FFEE;
  uint8_t good[kMaxEncodedFrame + 1];
  size_t goodLen = encodeFrame(hb, good);
  TestRng rng(42);
  for (int run = 0; run < 2000; run++) {
    std::vector<uint8_t> s;
    int parts = static_cast<int>(rng.below(12));
    for (int p = 0; p < parts; p++) {
      int g = static_cast<int>(rng.below(5) == 0 ? 300 + rng.below(200) : rng.below(40));  // some oversize runs
      for (int i = 0; i < g; i++) s.push_back(static_cast<uint8_t>(rng.below(4) == 0 ? 1 + rng.below(255) : rng.below(256)));
      auto f = frames[rng.below(static_cast<unsigned>(frames.size()))];
      if (rng.below(2)) f[rng.below(static_cast<unsigned>(f.size()))] ^= static_cast<uint8_t>(1u << rng.below(8));
      size_t cut = rng.below(3) == 0 ? rng.below(static_cast<unsigned>(f.size())) : f.size();
      s.insert(s.end(), f.begin(), f.begin() + static_cast<long>(cut));
    }
    // No extra delimiter: the garbage may swallow the first good frame, never the second.
    Message first = hb;
    first.f[HEARTBEAT_TOKEN] = 1;
    uint8_t firstBuf[kMaxEncodedFrame + 1];
    size_t firstLen = encodeFrame(first, firstBuf);
    s.insert(s.end(), firstBuf, firstBuf + firstLen);
    s.insert(s.end(), good, good + goodLen);
    Collected c;
    LinkDecoder d(collect, &c);
    size_t o = 0;
    while (o < s.size()) {
      size_t n = 1 + rng.below(64);
      if (o + n > s.size()) n = s.size() - o;
      d.push(s.data() + o, n);
      o += n;
    }
    CHECK(!c.msgs.empty());
    if (!c.msgs.empty()) {
      CHECK_EQ(c.msgs.back().type, MSG_HEARTBEAT);
      CHECK_EQ(c.msgs.back().f[HEARTBEAT_TOKEN], 0xC0FFEE);
    }
  }
}
