// A minimal test runner: TEST(name) { CHECK(cond); CHECK_EQ(a, b); } — main() in run.cpp.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

struct TestCase {
  const char* name;
  void (*fn)();
};
std::vector<TestCase>& registry();
extern int g_failures;
extern const char* g_current;

struct TestRegistrar {
  TestRegistrar(const char* n, void (*f)()) { registry().push_back({n, f}); }
};

#define TEST(name)                                       \
  static void name();                                    \
  static TestRegistrar name##_registrar(#name, &name);   \
  static void name()

#define CHECK(cond)                                                                         \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "  FAIL %s:%d [%s]: %s\n", __FILE__, __LINE__, g_current, #cond); \
      g_failures++;                                                                         \
    }                                                                                       \
  } while (0)

#define CHECK_EQ(a, b)                                                                                  \
  do {                                                                                                  \
    auto va_ = (a);                                                                                     \
    auto vb_ = (b);                                                                                     \
    if (!(va_ == vb_)) {                                                                                \
      std::fprintf(stderr, "  FAIL %s:%d [%s]: %s == %s (%lld vs %lld)\n", __FILE__, __LINE__, g_current, \
                   #a, #b, (long long)va_, (long long)vb_);                                             \
      g_failures++;                                                                                     \
    }                                                                                                   \
  } while (0)

// Reads a whole file; exits with a clear message when it is missing.
std::string readFile(const std::string& path);
std::vector<unsigned char> fromHex(const std::string& hex);
std::string toHex(const unsigned char* b, size_t n);
// Deterministic random numbers for the randomised tests (xorshift64*).
struct TestRng {
  unsigned long long s;
  explicit TestRng(unsigned long long seed) : s(seed * 2685821657736338717ULL + 1) {}
  unsigned long long next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 2685821657736338717ULL;
  }
  unsigned int below(unsigned int n) { return static_cast<unsigned int>(next() % n); }
};
