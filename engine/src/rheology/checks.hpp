#pragma once
// Input checks shared by the rheology sources (internal). NaN fails every check; so does inf
// except where a bound is one-sided from below and infinity is harmless (never, here).
#include <cmath>
#include <numbers>
#include <string>

#include "scc/core/error.hpp"

namespace scc::rheology::detail {

inline void require_positive(double x, const std::string& field) {
  if (!(x > 0) || !std::isfinite(x)) throw ConfigError(expected(field, "> 0", x));
}

inline void require_non_negative(double x, const std::string& field) {
  if (!(x >= 0) || !std::isfinite(x)) throw ConfigError(expected(field, ">= 0", x));
}

inline void require_angle(double x, const std::string& field) {
  if (!(x >= 0 && x < std::numbers::pi / 2)) throw ConfigError(expected(field, "in [0, pi/2)", x));
}

}  // namespace scc::rheology::detail
