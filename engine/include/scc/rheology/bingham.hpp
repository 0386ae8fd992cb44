#pragma once
// Bingham plastic, tau = tau_y + eta_p gamma_dot above yield, in bi-viscosity form: below the
// critical rate gamma_dot_c = tau_y / (eta_0 - eta_p) the material is a very viscous Newtonian
// fluid (eta_0), above it the Bingham line. The two branches meet at gamma_dot_c, so the effective
// viscosity is continuous and finite at gamma_dot = 0, as the implicit viscosity solve needs.
// Not an equation of the reference paper; the mortar (Eqs. 8-9) and CA-assembly (Eqs. 10-11, 16)
// laws reuse the same regularisation through evaluate_bi_viscosity().
#include <string>

#include "scc/rheology/state.hpp"

namespace scc::rheology {

// preyield_viscosity = 0 means this many times the plastic viscosity.
inline constexpr double default_preyield_ratio = 1000;

struct Bingham {
  double yield_stress = 0;        // tau_y, Pa, >= 0 (0: Newtonian with eta_p)
  double plastic_viscosity = 1;   // eta_p, Pa s, > 0
  double preyield_viscosity = 0;  // eta_0, Pa s, 0 (= default_preyield_ratio * eta_p) or > eta_p
};

// eta_0 actually used: preyield_viscosity, or default_preyield_ratio * plastic_viscosity if 0.
double effective_preyield_viscosity(double preyield_viscosity, double plastic_viscosity);

// gamma_dot_c = tau_y / (eta_0 - eta_p), 1/s.
double critical_shear_rate(const Bingham& law);

// The bi-viscosity law with explicit constants (eta_0 > eta_p > 0, tau_y >= 0):
//   gamma_dot <  gamma_dot_c: eta = eta_0,                     branch preyield
//   gamma_dot >= gamma_dot_c: eta = tau_y / gamma_dot + eta_p, branch yielded
// With tau_y = 0 every rate is yielded and eta = eta_p exactly (also at gamma_dot = 0).
Response evaluate_bi_viscosity(double yield_stress, double plastic_viscosity,
                               double preyield_viscosity, double shear_rate);

Response evaluate(const Bingham& law, const PointState& s);

// Throws ConfigError naming <where>.yield_stress, .plastic_viscosity or .preyield_viscosity.
void validate(const Bingham& law, const std::string& where);

// Shared check of a pre-yield viscosity field: 0 or > plastic viscosity.
void validate_preyield_viscosity(double preyield_viscosity, double plastic_viscosity,
                                 const std::string& field);

}  // namespace scc::rheology
