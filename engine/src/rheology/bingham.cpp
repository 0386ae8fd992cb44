#include "scc/rheology/bingham.hpp"

#include <cstdio>

#include "checks.hpp"

namespace scc::rheology {

double effective_preyield_viscosity(double preyield_viscosity, double plastic_viscosity) {
  return preyield_viscosity > 0 ? preyield_viscosity : default_preyield_ratio * plastic_viscosity;
}

double critical_shear_rate(const Bingham& law) {
  const double eta0 = effective_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity);
  return law.yield_stress / (eta0 - law.plastic_viscosity);
}

Response evaluate_bi_viscosity(double yield_stress, double plastic_viscosity,
                               double preyield_viscosity, double shear_rate) {
  SCC_ASSERT(preyield_viscosity > plastic_viscosity && plastic_viscosity > 0);
  Response r;
  r.preyield_viscosity = preyield_viscosity;
  if (yield_stress <= 0) {
    // No yield stress: the Bingham line through the origin, exactly Newtonian (also at rate 0).
    r.viscosity = plastic_viscosity;
    r.stress = plastic_viscosity * shear_rate;
    r.branch = Branch::yielded;
    return r;
  }
  const double critical_rate = yield_stress / (preyield_viscosity - plastic_viscosity);
  if (shear_rate < critical_rate) {
    r.viscosity = preyield_viscosity;
    r.stress = preyield_viscosity * shear_rate;
    r.branch = Branch::preyield;
  } else {
    // shear_rate >= critical_rate > 0: the division is safe.
    r.viscosity = yield_stress / shear_rate + plastic_viscosity;
    r.stress = yield_stress + plastic_viscosity * shear_rate;
    r.branch = Branch::yielded;
  }
  return r;
}

Response evaluate(const Bingham& law, const PointState& s) {
  return evaluate_bi_viscosity(
      law.yield_stress, law.plastic_viscosity,
      effective_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity), s.shear_rate);
}

void validate_preyield_viscosity(double preyield_viscosity, double plastic_viscosity,
                                 const std::string& field) {
  if (preyield_viscosity == 0) return;
  if (!(preyield_viscosity > plastic_viscosity) || !std::isfinite(preyield_viscosity)) {
    char bound[64];
    std::snprintf(bound, sizeof bound, "%.6g", plastic_viscosity);
    throw ConfigError(expected(field, std::string("0 (auto) or > plastic_viscosity = ") + bound,
                               preyield_viscosity));
  }
}

void validate(const Bingham& law, const std::string& where) {
  detail::require_non_negative(law.yield_stress, where + ".yield_stress");
  detail::require_positive(law.plastic_viscosity, where + ".plastic_viscosity");
  validate_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity,
                              where + ".preyield_viscosity");
}

}  // namespace scc::rheology
