#include "scc/rheology/rebar_restraint.hpp"

#include <algorithm>

#include "checks.hpp"

namespace scc::rheology {

double restraint_stress(const RebarRestraint& r, double gamma) {
  const double g = std::clamp(gamma, 0.0, r.gamma_f);
  return (r.b - r.a * g) * g;
}

void validate(const RebarRestraint& r, const std::string& where) {
  detail::require_non_negative(r.a, where + ".a");
  detail::require_non_negative(r.b, where + ".b");
  detail::require_positive(r.gamma_f, where + ".gamma_f");
}

RebarRestraint rebar_restraint_table(const std::string& row) {
  if (row == "concrete_1") return {1090, 1180, 0.76};
  if (row == "concrete_2") return {1100, 1200, 0.38};
  if (row == "crushed_stone") return {1800, 2000, 0.76};
  if (row == "lca") return {2000, 2200, 0.38};
  throw ConfigError(
      "rebar_restraint_table: expected \"concrete_1\", \"concrete_2\", \"crushed_stone\" or "
      "\"lca\", got \"" + row + "\"");
}

}  // namespace scc::rheology
