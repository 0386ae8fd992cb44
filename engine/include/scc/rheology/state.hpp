#pragma once
// Input and output of a material law at one particle.
#include <cstdint>

namespace scc::rheology {

struct PointState {
  double shear_rate = 0;    // gamma_dot = sqrt(2 D:D), 1/s, >= 0
  double normal_stress = 0; // sigma_n, Pa, >= 0 (clamped particle pressure plus rebar restraint)
  double shear_strain = 0;  // gamma_i, shear strain accumulated in the viscoplastic state, -
};

enum class Branch : std::int8_t { newtonian = 0, preyield = 1, yielded = 2 };

struct Response {
  double viscosity = 0;           // effective viscosity eta = tau / gamma_dot, Pa s
  double stress = 0;              // shear stress tau at the given shear rate, Pa
  double preyield_viscosity = 0;  // viscosity of the pre-yield branch at this state, Pa s (0 if none)
  Branch branch = Branch::newtonian;
};

}  // namespace scc::rheology
