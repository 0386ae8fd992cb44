#pragma once
// Newtonian fluid: constant viscosity. Not from the reference paper; used for verification cases
// (Poiseuille, dam break) and as the engine's default material.
#include <string>

#include "scc/rheology/state.hpp"

namespace scc::rheology {

struct Newtonian {
  double viscosity = 1e-3;  // eta, Pa s, > 0 (default: water at 20 C)
};

// eta = viscosity at every shear rate; branch newtonian.
Response evaluate(const Newtonian& law, const PointState& s);

// Throws ConfigError "<where>.viscosity: expected > 0, got ...".
void validate(const Newtonian& law, const std::string& where);

}  // namespace scc::rheology
