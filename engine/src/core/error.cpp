#include "scc/core/error.hpp"

#include <cstdio>

namespace scc {

std::string expected(const std::string& field, const std::string& expectation, double got) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", got);
  std::string s = field;
  s.append(": expected ").append(expectation).append(", got ").append(buf);
  return s;
}

}  // namespace scc
