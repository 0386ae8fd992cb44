#pragma once
// Rebar restraint: Xu, Li et al., SI/DPMP paper, section 2.5, Eq. (17) (after Cao et al. 2019).
// Between bars the dilatancy of the concrete is restrained, which adds a normal stress growing
// with shear strain:
//   sigma_n = sigma_n0 - a g^2 + b g     with g = min(gamma, gamma_f)
// restraint_stress() returns only the added part; the engine forms sigma_n = sigma_n0 + it.
#include <string>

namespace scc::rheology {

// Defaults: Table 4, concrete No. 1.
struct RebarRestraint {
  double a = 1090;       // Pa, >= 0
  double b = 1180;       // Pa, >= 0
  double gamma_f = 0.76; // shear strain limit at the yield point, -, > 0 (Table 4 gamma_f)
};

// -a g^2 + b g with g = gamma clamped to [0, gamma_f], Pa. Not clamped at 0: the sum sigma_n is.
double restraint_stress(const RebarRestraint& r, double gamma);

void validate(const RebarRestraint& r, const std::string& where);

// Table 4 rows "concrete_1", "concrete_2"; Table 3 rows "crushed_stone", "lca" (gamma_f taken from
// the concrete of the same series, 0.76 and 0.38: Table 3 gives none).
RebarRestraint rebar_restraint_table(const std::string& row);

}  // namespace scc::rheology
