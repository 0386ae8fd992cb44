#pragma once
// Shared by the stages that assemble a linear system (implicit viscosity, PPE): the unknowns' CSR
// arrays, filled in one pass over the neighbour lists, and their hand-over to the solver.
#include <cstdint>
#include <vector>

#include "scc/solver/linear_solver.hpp"
#include "scc/core/types.hpp"

namespace scc {

// One linear system of the step and its buffers, kept from step to step.
//
// One-pass assembly (Scene::Impl::begin_rows / end_rows, stages/assembly.cpp): the rows are cut
// into `chunks` contiguous runs, one per thread; run c writes its rows one after the other from
// chunk_base[c], the sum of the room its earlier rows may need (an upper bound per row from the
// neighbour lists, RowCaps), and end_rows moves the runs together. So a row's entries are counted
// while they are written, not in a pass of their own (that pass computed every pair's distance
// once more; it was a tenth of a 25 mm step). The matrix is the same, entry for entry.
struct LinearSystem {
  std::vector<std::int32_t> rows;  // unknown r -> particle
  solver::SparseMatrix A;          // row-major CSR, sorted columns, diagonal present
  Eigen::MatrixXd B, X;            // right-hand sides and solutions (initial guess on entry)
  int chunks = 1;                  // runs of rows assembled by one thread each
  std::vector<long> chunk_row;     // first row of each run (chunks + 1 entries)
  std::vector<int> chunk_base;     // where each run's entries start in A's arrays
  std::vector<int> chunk_end;      // and where they ended (set by the assembling thread)
};

// The most entries besides the diagonal a row may get in each system, per particle: the
// particles in its neighbour list that can be an unknown of the viscous step (fluid) or of the
// PPE (not dummies, not the particles of bars met through their geometry). Derived from the lists
// (recomputed when their generation changes).
struct RowCaps {
  std::uint64_t generation = ~std::uint64_t(0);
  std::size_t size = 0;
  std::vector<std::int32_t> fluid, ppe;
};

}  // namespace scc

namespace scc::stages {

inline bool is_boundary(ParticleKind k) { return k != ParticleKind::fluid; }

}  // namespace scc::stages
