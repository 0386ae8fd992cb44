#include "scc/rheology/newtonian.hpp"

#include "checks.hpp"

namespace scc::rheology {

Response evaluate(const Newtonian& law, const PointState& s) {
  Response r;
  r.viscosity = law.viscosity;
  r.stress = law.viscosity * s.shear_rate;
  r.preyield_viscosity = 0;
  r.branch = Branch::newtonian;
  return r;
}

void validate(const Newtonian& law, const std::string& where) {
  detail::require_positive(law.viscosity, where + ".viscosity");
}

}  // namespace scc::rheology
