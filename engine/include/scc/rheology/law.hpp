#pragma once
// A material law seen by the implicit viscosity solve: from the local state (shear rate, normal
// stress, accumulated viscoplastic shear strain) to an effective viscosity eta = tau / gamma_dot.
// Each law lives in its own file pair that names the equations it implements; this header is the
// dispatch over them.
#include <cstdint>
#include <string>
#include <variant>

#include "scc/rheology/bingham.hpp"
#include "scc/rheology/ca_assembly.hpp"
#include "scc/rheology/mortar.hpp"
#include "scc/rheology/newtonian.hpp"
#include "scc/rheology/vgm_simplified.hpp"

namespace scc::rheology {

using Law = std::variant<Newtonian, Bingham, VgmSimplified, Mortar, CaAssembly>;

// Evaluate any law (dispatch to the law's own evaluate()).
Response evaluate(const Law& law, const PointState& s);

// What the engine must compute for a law; a scene runs only what its laws need.
bool needs_shear_rate(const Law& law);     // false only for Newtonian
bool needs_normal_stress(const Law& law);  // VGM, mortar, CA assembly
bool accumulates_strain(const Law& law);   // VGM (gamma_i of Eqs. 6-7)

// Throws ConfigError naming `where`.field, the value and the range.
void validate(const Law& law, const std::string& where);

// "newtonian", "bingham", "vgm", "mortar", "ca_assembly"
std::string name(const Law& law);

}  // namespace scc::rheology
