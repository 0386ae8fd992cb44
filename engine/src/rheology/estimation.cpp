#include "scc/rheology/estimation.hpp"

#include <cmath>
#include <cstdio>

#include "checks.hpp"

namespace scc::rheology {

namespace {


// 0 <= phi < phi_m <= 1 (phi > 0 too where the inverse divides by ln(1 - phi/phi_m)).
void check_fractions(double phi, double phi_m, bool phi_positive, const std::string& where,
                     const char* phi_name) {
  if (!(phi_m > 0 && phi_m <= 1))
    throw ConfigError(expected(where + ".phi_m", "in (0, 1]", phi_m));
  const std::string field = where + "." + phi_name;
  if (phi_positive ? !(phi > 0) : !(phi >= 0))
    throw ConfigError(expected(field, phi_positive ? "> 0" : ">= 0", phi));
  if (!(phi < phi_m)) throw ConfigError(expected(field, "< phi_m = " + format_number(phi_m), phi));
}

// (1 - phi/phi_m)^(-x phi_m): the common factor of Eqs. 12-15.
double crowding(double phi, double phi_m, double x) {
  return std::pow(1 - phi / phi_m, -x * phi_m);
}

double viscosity_eq12(double matrix_viscosity, double phi, double phi_m, double mu_star,
                      const std::string& where, const char* matrix_name, const char* phi_name) {
  detail::require_positive(matrix_viscosity, where + "." + matrix_name);
  check_fractions(phi, phi_m, false, where, phi_name);
  detail::require_non_negative(mu_star, where + ".mu_star");
  return matrix_viscosity * crowding(phi, phi_m, mu_star);
}

double yield_stress_eq13(double matrix_yield_stress, double phi, double phi_m, double tau_star,
                         const std::string& where, const char* matrix_name, const char* phi_name) {
  detail::require_non_negative(matrix_yield_stress, where + "." + matrix_name);
  check_fractions(phi, phi_m, false, where, phi_name);
  detail::require_non_negative(tau_star, where + ".tau_star");
  return matrix_yield_stress * std::sqrt((1 - phi) * crowding(phi, phi_m, tau_star));
}

}  // namespace

double suspension_viscosity(double matrix_viscosity, double phi, double phi_m, double mu_star,
                            const std::string& where) {
  return viscosity_eq12(matrix_viscosity, phi, phi_m, mu_star, where, "matrix_viscosity", "phi");
}

double suspension_yield_stress(double matrix_yield_stress, double phi, double phi_m,
                               double tau_star, const std::string& where) {
  return yield_stress_eq13(matrix_yield_stress, phi, phi_m, tau_star, where, "matrix_yield_stress",
                           "phi");
}

double intrinsic_viscosity(double suspension_viscosity, double matrix_viscosity, double phi,
                           double phi_m, const std::string& where) {
  detail::require_positive(matrix_viscosity, where + ".matrix_viscosity");
  if (!(suspension_viscosity >= matrix_viscosity) || !std::isfinite(suspension_viscosity))
    throw ConfigError(expected(where + ".suspension_viscosity",
                               ">= matrix_viscosity = " + format_number(matrix_viscosity),
                               suspension_viscosity));
  check_fractions(phi, phi_m, true, where, "phi");
  return -std::log(suspension_viscosity / matrix_viscosity) / (phi_m * std::log1p(-phi / phi_m));
}

double intrinsic_yield_stress(double suspension_yield_stress, double matrix_yield_stress,
                              double phi, double phi_m, const std::string& where) {
  detail::require_positive(matrix_yield_stress, where + ".matrix_yield_stress");
  check_fractions(phi, phi_m, true, where, "phi");
  const double lowest = matrix_yield_stress * std::sqrt(1 - phi);  // tau_* = 0
  if (!(suspension_yield_stress >= lowest) || !std::isfinite(suspension_yield_stress))
    throw ConfigError(expected(where + ".suspension_yield_stress",
                               ">= matrix_yield_stress sqrt(1 - phi) = " + format_number(lowest),
                               suspension_yield_stress));
  const double ratio = suspension_yield_stress / matrix_yield_stress;
  return -std::log(ratio * ratio / (1 - phi)) / (phi_m * std::log1p(-phi / phi_m));
}

double ca_reference_yield_stress(double mortar_yield_stress, double phi_ca, double phi_m,
                                 double tau_star, const std::string& where) {
  return yield_stress_eq13(mortar_yield_stress, phi_ca, phi_m, tau_star, where,
                           "mortar_yield_stress", "phi_ca");
}

double ca_plastic_viscosity(double mortar_viscosity, double phi_ca, double phi_m, double mu_star,
                            const std::string& where) {
  return viscosity_eq12(mortar_viscosity, phi_ca, phi_m, mu_star, where, "mortar_viscosity",
                        "phi_ca");
}

}  // namespace scc::rheology
