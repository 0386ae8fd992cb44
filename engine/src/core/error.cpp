#include "scc/core/error.hpp"

#include <cstdio>

namespace scc {

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string format_vec(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g, %.4g)", v.x(), v.y(), v.z());
  return buf;
}

std::string expected(const std::string& field, const std::string& expectation, double got) {
  std::string s = field;
  s.append(": expected ").append(expectation).append(", got ").append(format_number(got));
  return s;
}

}  // namespace scc
