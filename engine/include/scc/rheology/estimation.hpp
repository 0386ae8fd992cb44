#pragma once
// Estimating the Bingham constants of concrete and of the CA assembly from those of the mortar:
// Xu, Li et al., SI/DPMP paper, section 2.4.3, Eqs. (12)-(15) (Krieger-Dougherty type viscosity
// after Struble and Sun 1992; yield stress after Chateau et al. 2008):
//   Eq. 12  eta_b   = eta_bm (1 - phi/phi_m)^(-mu_* phi_m)
//   Eq. 13  tau_by  = tau_bym sqrt((1 - phi) (1 - phi/phi_m)^(-tau_* phi_m))
//   Eq. 14  tau_yCA0 = Eq. 13 with tau_ym0, phi_CA
//   Eq. 15  eta_CA   = Eq. 12 with eta_m, phi_CA
// The paper prints Eq. 12's exponent as "-mu_* - phi_m"; Eq. 15 and Krieger-Dougherty have the
// product -mu_* phi_m, used here. Every function checks its inputs (ConfigError "<where>.<arg>").
#include <string>

namespace scc::rheology {

// Eq. 12: plastic viscosity of a suspension of volume fraction phi (0 <= phi < phi_m <= 1).
double suspension_viscosity(double matrix_viscosity, double phi, double phi_m, double mu_star,
                            const std::string& where = "estimation");
// Eq. 13: Bingham yield stress of the suspension.
double suspension_yield_stress(double matrix_yield_stress, double phi, double phi_m,
                               double tau_star, const std::string& where = "estimation");

// Eq. 12 solved for mu_*: -ln(eta_b / eta_bm) / (phi_m ln(1 - phi/phi_m)); 0 < phi < phi_m <= 1,
// eta_b >= eta_bm > 0.
double intrinsic_viscosity(double suspension_viscosity, double matrix_viscosity, double phi,
                           double phi_m, const std::string& where = "estimation");
// Eq. 13 solved for tau_*: -ln((tau_by / tau_bym)^2 / (1 - phi)) / (phi_m ln(1 - phi/phi_m));
// needs tau_by >= tau_bym sqrt(1 - phi) (tau_* >= 0).
double intrinsic_yield_stress(double suspension_yield_stress, double matrix_yield_stress,
                              double phi, double phi_m, const std::string& where = "estimation");

// Eq. 14: tau_yCA0 from the mortar yield stress tau_ym0 measured under sigma_nm0.
double ca_reference_yield_stress(double mortar_yield_stress, double phi_ca, double phi_m,
                                 double tau_star, const std::string& where = "estimation");
// Eq. 15: eta_CA from the mortar plastic viscosity eta_m.
double ca_plastic_viscosity(double mortar_viscosity, double phi_ca, double phi_m, double mu_star,
                            const std::string& where = "estimation");

}  // namespace scc::rheology
