// BoomerAMG preconditioner through hypre's IJ interface, and the process's MPI session.
#include "amg_hypre.hpp"

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>  // hypre_ParVectorLocalVector: the local data, without a copy
#include <mpi.h>

#include <cstdlib>
#include <mutex>
#include <numeric>
#include <vector>

#include "scc/core/error.hpp"

namespace scc::solver::detail {
namespace {

// MPI is started on the first AMG setup, not at load time: a program that never asks for "amg"
// pays nothing. Open MPI 4 started without mpirun is a "singleton"; by default it forks an orted
// daemon (left as a zombie under a shell without a reaper) and probes network transports, which
// takes about 0.5 s. We ask for an isolated singleton that only talks to itself, unless the user
// set these variables or the process was launched by mpirun (then the launcher's settings hold).
// Root needs nothing: Open MPI refuses root only in mpirun, not in a singleton.
void mpi_session() {
  static std::once_flag once;
  std::call_once(once, [] {
    int started = 0, finished = 0;
    MPI_Initialized(&started);
    MPI_Finalized(&finished);
    if (finished) throw SolverError("amg: MPI was finalised already; hypre cannot run", 0, 0);
    if (started) return;  // the host program owns MPI
    if (!std::getenv("OMPI_COMM_WORLD_SIZE")) {
      setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      setenv("OMPI_MCA_pml", "ob1", 0);
      setenv("OMPI_MCA_btl", "self", 0);
    }
    int provided = 0;
    // Serialized: hypre is called from whichever thread runs the solve, never from two at once.
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
      throw SolverError("amg: MPI_Init_thread failed", 0, 0);
    HYPRE_Init();
    std::atexit([] {
      int done = 0;
      MPI_Finalized(&done);
      if (done) return;
      HYPRE_Finalize();
      MPI_Finalize();
    });
  });
}

bool mpi_gone() {
  int done = 0;
  MPI_Finalized(&done);
  return done != 0;
}

}  // namespace

struct HypreAmg::Handles {
  HYPRE_IJMatrix ij = nullptr;
  HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
  HYPRE_ParCSRMatrix A = nullptr;
  HYPRE_ParVector b = nullptr, x = nullptr;
  HYPRE_Solver amg = nullptr;

  void release() {
    // After MPI_Finalize (a solver destroyed by a static destructor) hypre must not be called.
    if (!mpi_gone()) {
      if (amg) HYPRE_BoomerAMGDestroy(amg);
      if (ij) HYPRE_IJMatrixDestroy(ij);
      if (ij_b) HYPRE_IJVectorDestroy(ij_b);
      if (ij_x) HYPRE_IJVectorDestroy(ij_x);
    }
    *this = Handles{};
  }
};

HypreAmg::HypreAmg(double strong_threshold) : h_(std::make_unique<Handles>()), strong_threshold_(strong_threshold) {}

HypreAmg::~HypreAmg() { h_->release(); }

void HypreAmg::setup(const CsrView& A) {
  mpi_session();
  h_->release();
  rows_ = -1;
  const int n = A.rows, last = A.rows - 1;
  Handles& h = *h_;
  HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, last, 0, last, &h.ij);
  HYPRE_IJMatrixSetObjectType(h.ij, HYPRE_PARCSR);
  std::vector<int> sizes(n), rows(n), offd(n, 0);
  for (int i = 0; i < n; ++i) sizes[i] = A.outer[i + 1] - A.outer[i];
  std::iota(rows.begin(), rows.end(), 0);
  HYPRE_IJMatrixSetDiagOffdSizes(h.ij, sizes.data(), offd.data());
  HYPRE_IJMatrixInitialize(h.ij);
  HYPRE_IJMatrixSetValues2(h.ij, n, sizes.data(), rows.data(), A.outer, A.inner, A.values);
  HYPRE_IJMatrixAssemble(h.ij);
  HYPRE_IJMatrixGetObject(h.ij, reinterpret_cast<void**>(&h.A));
  for (auto [ij, v] : {std::pair{&h.ij_b, &h.b}, std::pair{&h.ij_x, &h.x}}) {
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, last, ij);
    HYPRE_IJVectorSetObjectType(*ij, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(*ij);
    HYPRE_IJVectorAssemble(*ij);
    HYPRE_IJVectorGetObject(*ij, reinterpret_cast<void**>(v));
  }
  // A symmetric V(1,1)-cycle, so that CG sees an SPD operator: Gauss-Seidel forward on the way
  // down, backward on the way up, in natural order (not C/F order, which is not symmetric here),
  // Gaussian elimination on the coarsest level; HMIS coarsening with extended+i interpolation
  // truncated to 4 entries per row, hypre's advice for 3D problems, and aggressive coarsening on
  // the finest level: on the 3D 7-point Laplacian of 100k unknowns it halves the setup and the
  // cost of a cycle for 13 iterations instead of 10 (tests/bench/bench_solver, 2026-12-16).
  HYPRE_BoomerAMGCreate(&h.amg);
  HYPRE_BoomerAMGSetPrintLevel(h.amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(h.amg, 10);
  HYPRE_BoomerAMGSetInterpType(h.amg, 6);
  HYPRE_BoomerAMGSetPMaxElmts(h.amg, 4);
  HYPRE_BoomerAMGSetStrongThreshold(h.amg, strong_threshold_);
  HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 3, 1);
  HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 4, 2);
  HYPRE_BoomerAMGSetCycleRelaxType(h.amg, 9, 3);
  HYPRE_BoomerAMGSetRelaxOrder(h.amg, 0);
  HYPRE_BoomerAMGSetAggNumLevels(h.amg, 1);
  HYPRE_BoomerAMGSetMaxIter(h.amg, 1);
  HYPRE_BoomerAMGSetTol(h.amg, 0.0);
  if (HYPRE_BoomerAMGSetup(h.amg, h.A, h.b, h.x) != 0) {
    HYPRE_ClearAllErrors();
    h.release();
    throw SolverError("amg: BoomerAMG setup failed (" + std::to_string(n) + " unknowns)", 0, 0);
  }
  rows_ = n;
}

void HypreAmg::apply(const Blocks&, const double* r, double* z, int k) {
  // Serial copies: the V-cycle is serial anyway, and two parallel regions per column would cost
  // more than they save on a loaded machine.
  double* b = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(h_->b)));
  double* x = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(h_->x)));
  for (int c = 0; c < k; ++c) {
    for (long i = 0; i < rows_; ++i) {
      b[i] = r[i * k + c];
      x[i] = 0;  // the V-cycle from a zero guess: a fixed linear operator
    }
    // One cycle with tolerance 0 reports "not converged" through hypre's error flag: expected.
    HYPRE_BoomerAMGSolve(h_->amg, h_->A, h_->b, h_->x);
    HYPRE_ClearAllErrors();
    for (long i = 0; i < rows_; ++i) z[i * k + c] = x[i];
  }
}

}  // namespace scc::solver::detail
