#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "check.h"

std::vector<TestCase>& registry() {
  static std::vector<TestCase> r;
  return r;
}
int g_failures = 0;
const char* g_current = "";

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "cannot read %s (run from arduino/: make -C arduino test)\n", path.c_str());
    std::exit(2);
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<unsigned char> fromHex(const std::string& hex) {
  std::vector<unsigned char> out;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<unsigned char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

std::string toHex(const unsigned char* b, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; i++) {
    s += d[b[i] >> 4];
    s += d[b[i] & 15];
  }
  return s;
}

int main(int argc, char** argv) {
  const char* only = argc > 1 ? argv[1] : nullptr;
  int ran = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (const TestCase& t : registry()) {
    if (only && !std::strstr(t.name, only)) continue;
    g_current = t.name;
    int before = g_failures;
    t.fn();
    ran++;
    std::printf("%s %s\n", g_failures == before ? "ok  " : "FAIL", t.name);
  }
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d tests, %d failed checks, %.0f ms\n", ran, g_failures, ms);
  return g_failures == 0 && ran > 0 ? 0 : 1;
}
