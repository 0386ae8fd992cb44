#pragma once
// Coarse-aggregate (CA) particle assembly with adhered mortar: Xu, Li et al., SI/DPMP paper,
// section 2.4.3, Eqs. (10), (11) and (16):
//   Eq. 10  tau_CA  = tau_yCA + eta_CA gamma_dot
//   Eq. 11  tau_yCA = sigma_n tan(phi_CA)                                 (YieldMode::friction)
//   Eq. 16  tau_yCA = (sigma_n / sigma_nm0) (rho_CA / rho_m) tau_yCA0      (YieldMode::scaled_eq16)
// Both are linear in sigma_n; Table 3's tan(phi_CA) matches Eq. 16 with sigma_nm0 of about 400 Pa
// (docs/rheology.md). Below the critical rate the bi-viscosity regularisation of bingham.hpp applies.
#include <cstdint>
#include <string>

#include "scc/rheology/bingham.hpp"
#include "scc/rheology/state.hpp"

namespace scc::rheology {

enum class YieldMode : std::int8_t {
  friction,     // Eq. 11 with friction_coefficient = tan(phi_CA) (default: needs only Table 3)
  scaled_eq16,  // Eq. 16 from tau_yCA0, sigma_nm0 and the densities
};

// Defaults: Table 3, crushed-stone assembly; densities from Tables 1-2 (docs/rheology.md).
struct CaAssembly {
  YieldMode mode = YieldMode::friction;
  double friction_coefficient = 2.4;     // tan(phi_CA), -, >= 0 (friction)
  double plastic_viscosity = 1679;       // eta_CA, Pa s, > 0
  double reference_yield_stress = 772;   // tau_yCA0 (Table 3 "tau_CA0"), Pa, >= 0 (scaled_eq16)
  double reference_normal_stress = 400;  // sigma_nm0, normal stress on the mortar sample in the
                                         //   rheometer, Pa, > 0 (scaled_eq16; not in the paper)
  double ca_density = 2700;              // rho_CA, kg/m^3, > 0 (scaled_eq16)
  double mortar_density = 2150;          // rho_m, kg/m^3, > 0 (scaled_eq16)
  double preyield_viscosity = 0;         // Pa s, 0 (= default_preyield_ratio * eta_CA) or > eta_CA
};

// tau_yCA by the law's mode; negative sigma_n treated as 0.
double yield_stress(const CaAssembly& law, double normal_stress);
// Eq. 16 on its own.
double scaled_yield_stress(double normal_stress, double reference_normal_stress, double ca_density,
                           double mortar_density, double reference_yield_stress);
// The tan(phi_CA) that makes Eq. 11 equal to Eq. 16: (rho_CA / rho_m) tau_yCA0 / sigma_nm0.
double equivalent_friction_coefficient(const CaAssembly& law);

Response evaluate(const CaAssembly& law, const PointState& s);

void validate(const CaAssembly& law, const std::string& where);

// Table 3 rows: "crushed_stone", "lca" (mode friction).
CaAssembly ca_table3(const std::string& row);

// "friction" | "scaled_eq16"; parse throws ConfigError naming `field`.
const char* yield_mode_name(YieldMode mode);
YieldMode parse_yield_mode(const std::string& text, const std::string& field);

}  // namespace scc::rheology
