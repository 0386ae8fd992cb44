#pragma once
// Shared by the stages that assemble a linear system (implicit viscosity, PPE): the unknowns' CSR
// pattern and its hand-over to the solver.
#include <vector>

#include "scc/solver/linear_solver.hpp"
#include "scc/core/types.hpp"

namespace scc::stages {

inline bool is_boundary(ParticleKind k) { return k != ParticleKind::fluid; }

// Copy a CSR assembled in plain arrays into an Eigen row-major matrix (inner indices sorted).
void to_eigen(std::size_t n, const std::vector<int>& outer, const std::vector<int>& inner,
              const std::vector<double>& val, solver::SparseMatrix& A);

}  // namespace scc::stages
