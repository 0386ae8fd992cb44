#include "scc/rheology/ca_assembly.hpp"

#include <algorithm>

#include "checks.hpp"

namespace scc::rheology {

double scaled_yield_stress(double normal_stress, double reference_normal_stress, double ca_density,
                           double mortar_density, double reference_yield_stress) {
  return std::max(normal_stress, 0.0) / reference_normal_stress * (ca_density / mortar_density) *
         reference_yield_stress;
}

double equivalent_friction_coefficient(const CaAssembly& law) {
  return law.ca_density / law.mortar_density * law.reference_yield_stress /
         law.reference_normal_stress;
}

double yield_stress(const CaAssembly& law, double normal_stress) {
  switch (law.mode) {
    case YieldMode::friction:
      return std::max(normal_stress, 0.0) * law.friction_coefficient;
    case YieldMode::scaled_eq16:
      return scaled_yield_stress(normal_stress, law.reference_normal_stress, law.ca_density,
                                 law.mortar_density, law.reference_yield_stress);
  }
  return 0;
}

Response evaluate(const CaAssembly& law, const PointState& s) {
  return evaluate_bi_viscosity(
      yield_stress(law, s.normal_stress), law.plastic_viscosity,
      effective_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity), s.shear_rate);
}

void validate(const CaAssembly& law, const std::string& where) {
  if (law.mode != YieldMode::friction && law.mode != YieldMode::scaled_eq16)
    throw ConfigError(expected(where + ".mode", "friction (0) or scaled_eq16 (1)",
                               static_cast<double>(law.mode)));
  detail::require_non_negative(law.friction_coefficient, where + ".friction_coefficient");
  detail::require_positive(law.plastic_viscosity, where + ".plastic_viscosity");
  detail::require_non_negative(law.reference_yield_stress, where + ".reference_yield_stress");
  detail::require_positive(law.reference_normal_stress, where + ".reference_normal_stress");
  detail::require_positive(law.ca_density, where + ".ca_density");
  detail::require_positive(law.mortar_density, where + ".mortar_density");
  validate_preyield_viscosity(law.preyield_viscosity, law.plastic_viscosity,
                              where + ".preyield_viscosity");
}

CaAssembly ca_table3(const std::string& row) {
  // Densities: rho_CA = dry density of Table 1, rho_m = D_m of Table 2; with sigma_nm0 = 400 Pa
  // these make Eq. 16 agree with Table 3's tan(phi_CA) within 1 % (docs/rheology.md).
  CaAssembly c;
  if (row == "crushed_stone") {
    c.friction_coefficient = 2.4;
    c.plastic_viscosity = 1679;
    c.reference_yield_stress = 772;
    c.ca_density = 2700;
  } else if (row == "lca") {
    c.friction_coefficient = 0.8;
    c.plastic_viscosity = 1336;
    c.reference_yield_stress = 524;
    c.ca_density = 1320;
  } else {
    throw ConfigError("ca_table3: expected \"crushed_stone\" or \"lca\", got \"" + row + "\"");
  }
  c.mode = YieldMode::friction;
  c.reference_normal_stress = 400;
  c.mortar_density = 2150;
  return c;
}

const char* yield_mode_name(YieldMode mode) {
  return mode == YieldMode::scaled_eq16 ? "scaled_eq16" : "friction";
}

YieldMode parse_yield_mode(const std::string& text, const std::string& field) {
  if (text == "friction") return YieldMode::friction;
  if (text == "scaled_eq16") return YieldMode::scaled_eq16;
  throw ConfigError(field + ": expected \"friction\" or \"scaled_eq16\", got \"" + text + "\"");
}

}  // namespace scc::rheology
