#pragma once
// Matrix mortar of the two-phase models (DPMP, SI/DPMP): Xu, Li et al., SI/DPMP paper, section
// 2.4.2, Eqs. (8)-(9), i.e. the simplified VGM with theta_f = 0:
//   Eq. 8  tau_m  = tau_ym + eta_m gamma_dot
//   Eq. 9  tau_ym = sigma_n tan(phi_m)            (+ cohesion, 0 as in the paper)
// The paper ignores C_wl for mortar; `cohesion` keeps the option open and defaults to 0.
// Below the critical rate the bi-viscosity regularisation of bingham.hpp applies.
#include <string>

#include "scc/rheology/bingham.hpp"
#include "scc/rheology/state.hpp"

namespace scc::rheology {

// Defaults: Table 4, matrix mortar (phi = 0.12 rad, eta_0 = 172 Pa s).
struct Mortar {
  double friction_angle = 0.12;    // phi_m, inter-particle friction angle of mortar, rad, [0, pi/2)
  double plastic_viscosity = 172;  // eta_m (= basic viscosity eta_0m), Pa s, > 0
  double cohesion = 0;             // added to Eq. 9 (the paper's C_wl, ignored there), Pa, >= 0
  double preyield_viscosity = 0;   // Pa s, 0 (= default_preyield_ratio * eta_m) or > eta_m
};

// Eq. 9: sigma_n tan(phi_m) + cohesion, negative sigma_n treated as 0.
double yield_stress(const Mortar& law, double normal_stress);

Response evaluate(const Mortar& law, const PointState& s);

void validate(const Mortar& law, const std::string& where);

// The Table 4 mortar row reduced as in the paper: phi_m = 0.12, eta_m = 172, C_wl ignored.
Mortar mortar_table4();

}  // namespace scc::rheology
