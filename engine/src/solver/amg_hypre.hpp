#pragma once
// One V-cycle of hypre's BoomerAMG (Henson and Yang 2002, "BoomerAMG: a parallel algebraic
// multigrid solver and preconditioner") as the preconditioner of our CG (internal).
//
// hypre here is Debian's MPI build: the first setup initialises MPI once for the process, as a
// singleton on MPI_COMM_SELF (see mpi_session() in amg_hypre.cpp), and finalises it at exit.
// hypre is built without OpenMP: the V-cycle runs on one core, the CG around it on all.
#include <memory>

#include "pcg.hpp"

namespace scc::solver::detail {

class HypreAmg final : public Preconditioner {
 public:
  explicit HypreAmg(double strong_threshold);
  ~HypreAmg() override;
  HypreAmg(const HypreAmg&) = delete;
  HypreAmg& operator=(const HypreAmg&) = delete;

  // Copies A into hypre and builds the hierarchy (the old one, if any, is dropped).
  void setup(const CsrView& A);
  bool ready() const { return rows_ >= 0; }
  long rows() const { return rows_; }
  void apply(const Blocks& blocks, const double* r, double* z, int k) override;

 private:
  struct Handles;
  std::unique_ptr<Handles> h_;
  double strong_threshold_;
  long rows_ = -1;
};

}  // namespace scc::solver::detail
