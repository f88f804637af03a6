// The LDS relay's frame sync: the shared capture (tests/vectors/xv11-capture.bin, made by
// tests/vectors/generate-capture.ts from a simulated seed-floor run with garbage) must give
// the same counts as the TypeScript decoder; and a randomised fuzz test.
#include <cstring>

#include "check.h"
#include "xv11_encode.h"

using namespace rumbo;

namespace {
long jsonNumber(const std::string& s, const std::string& key) {
  size_t p = s.find("\"" + key + "\":");
  if (p == std::string::npos) return -1;
  return std::stol(s.substr(p + key.size() + 3));
}
}  // namespace

TEST(xv11_checksum_matches_the_documented_formula) {
  int mm[4] = {1234, -1, 5000, 150};
  auto f = xv11Frame(0, 300, mm);
  uint32_t c = 0;
  for (int i = 0; i < 10; i++) c = (c << 1) + f[2 * i] + 256u * f[2 * i + 1];
  CHECK_EQ(xv11Checksum(f.data()), ((c & 0x7FFF) + (c >> 15)) & 0x7FFF);
}

TEST(xv11_shared_capture_gives_the_typescript_counts) {
  std::string bin = readFile("../tests/vectors/xv11-capture.bin");
  std::string expect = readFile("../tests/vectors/xv11-capture.json");
  Xv11Sync s;
  for (unsigned char b : bin) s.push(b);
  CHECK_EQ(static_cast<long>(s.packets), jsonNumber(expect, "packets"));
  CHECK_EQ(static_cast<long>(s.checksumErrors), jsonNumber(expect, "checksumErrors"));
  CHECK_EQ(static_cast<long>(s.skippedBytes + s.pending()), jsonNumber(expect, "skippedBytes") + jsonNumber(expect, "pendingBytes"));
  CHECK_EQ(static_cast<long>(s.packets * 22 + s.skippedBytes + s.pending()), static_cast<long>(bin.size()));
}

TEST(xv11_sync_fuzz_never_loses_count_and_resyncs_within_one_frame) {
  TestRng rng(7);
  for (int run = 0; run < 3000; run++) {
    std::vector<uint8_t> s;
    int parts = static_cast<int>(rng.below(20));
    for (int p = 0; p < parts; p++) {
      int g = static_cast<int>(rng.below(50));
      for (int i = 0; i < g; i++) s.push_back(static_cast<uint8_t>(rng.below(8) == 0 ? 0xFA : rng.below(256)));
      int mm[4] = {static_cast<int>(rng.below(6000)), static_cast<int>(rng.below(6000)), -1, static_cast<int>(rng.below(16384))};
      auto f = xv11Frame(static_cast<int>(rng.below(90)), 250 + rng.below(100), mm);
      if (rng.below(3) == 0) f[rng.below(22)] ^= static_cast<uint8_t>(1u << rng.below(8));
      size_t cut = rng.below(4) == 0 ? rng.below(22) : 22;
      s.insert(s.end(), f.begin(), f.begin() + static_cast<long>(cut));
    }
    int mm[4] = {1000, 1001, 1002, 1003};
    auto a = xv11Frame(0, 300, mm), b = xv11Frame(1, 300, mm);
    s.insert(s.end(), a.begin(), a.end());
    s.insert(s.end(), b.begin(), b.end());
    Xv11Sync sync;
    int lastIndex = -1;
    for (uint8_t x : s) {
      const uint8_t* f = sync.push(x);
      if (f) lastIndex = f[1];
      CHECK(sync.pending() < 22);
    }
    CHECK_EQ(lastIndex, 0xA1);
    CHECK_EQ(sync.packets * 22 + sync.skippedBytes + sync.pending(), s.size());
  }
}

// A start byte followed by a byte outside the index range (0xA0–0xF9, either side) is no
// frame: both are skipped at once, without a checksum error, and the next frame decodes.
TEST(xv11_sync_skips_a_start_byte_with_an_out_of_range_index) {
  const int mm[4] = {1000, 1200, -1, 300};
  for (uint8_t badIndex : {uint8_t{0x9F}, uint8_t{0xFB}, uint8_t{0x00}}) {
    Xv11Sync s;
    std::vector<uint8_t> bytes = {0xFA, badIndex};
    auto good = xv11Frame(3, 300, mm);
    bytes.insert(bytes.end(), good.begin(), good.end());
    int got = 0;
    for (uint8_t b : bytes)
      if (s.push(b)) got++;
    CHECK_EQ(got, 1);
    CHECK_EQ(s.packets, 1u);
    CHECK_EQ(s.checksumErrors, 0u);
    CHECK_EQ(s.skippedBytes, 2u);
  }
  // The index range's own ends are frames.
  for (int idx : {0, 89}) {
    Xv11Sync s;
    auto f = xv11Frame(idx, 300, mm);
    int got = 0;
    for (uint8_t b : f)
      if (s.push(b)) got++;
    CHECK_EQ(got, 1);
    CHECK_EQ(s.skippedBytes, 0u);
  }
}
