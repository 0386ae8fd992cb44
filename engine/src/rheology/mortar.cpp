#include "scc/rheology/mortar.hpp"

#include <algorithm>
#include <cmath>

#include "checks.hpp"

namespace scc::rheology {

double yield_stress(const Mortar& law, double normal_stress) {
  return std::max(normal_stress, 0.0) * std::tan(law.friction_angle) + law.cohesion;
}

Response evaluate(const Mortar& law, const PointState& s) {
  return evaluate_bi_viscosity(
      yield_stress(law, s.normal_stress), law.plastic_viscosity,
      effective_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity), s.shear_rate);
}

void validate(const Mortar& law, const std::string& where) {
  detail::require_angle(law.friction_angle, where + ".friction_angle");
  detail::require_positive(law.plastic_viscosity, where + ".plastic_viscosity");
  detail::require_non_negative(law.cohesion, where + ".cohesion");
  validate_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity,
                              where + ".preyield_viscosity");
}

Mortar mortar_table4() {
  Mortar m;
  m.friction_angle = 0.12;
  m.plastic_viscosity = 172;
  m.cohesion = 0;
  return m;
}

}  // namespace scc::rheology
