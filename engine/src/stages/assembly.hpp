#pragma once
// Shared by the stages that assemble a linear system (implicit viscosity, PPE): the unknowns' CSR
// pattern and its hand-over to the solver.
#include <vector>

#include "scc/solver/linear_solver.hpp"
#include "scc/core/types.hpp"

namespace scc {

// One linear system of the step and its buffers, kept from step to step.
struct LinearSystem {
  std::vector<std::int32_t> rows;  // unknown r -> particle
  solver::SparseMatrix A;          // row-major CSR, sorted columns, diagonal present
  Eigen::MatrixXd B, X;            // right-hand sides and solutions (initial guess on entry)
};

}  // namespace scc

namespace scc::stages {

inline bool is_boundary(ParticleKind k) { return k != ParticleKind::fluid; }

}  // namespace scc::stages
