// Reading the shared test vectors (tests/vectors/*.json, one flat object per line).
#pragma once

#include <string>

// Value of "key" in a one-line JSON object: a string (without quotes), a number or an
// array body (without brackets). Enough for the flat objects of the vector files.
inline std::string field(const std::string& line, const std::string& key) {
  std::string k = "\"" + key + "\":";
  size_t p = line.find(k);
  if (p == std::string::npos) return "";
  p += k.size();
  if (line[p] == '"') return line.substr(p + 1, line.find('"', p + 1) - p - 1);
  if (line[p] == '[') return line.substr(p + 1, line.find(']', p) - p - 1);
  size_t e = line.find_first_of(",}", p);
  return line.substr(p, e - p);
}
