#pragma once
// Linear solvers behind one interface, for the symmetric positive definite systems of the implicit
// viscosity (one matrix, 3 right-hand sides) and the pressure Poisson equation (1 right-hand side).
//   "cg"       our preconditioned conjugate gradients (engine/src/solver/pcg.cpp), warm-started from
//              X; Jacobi or incomplete-Cholesky preconditioner. All right-hand sides advance in one
//              pass over the matrix. OpenMP-parallel, bit-identical between runs with the same
//              thread count. The default.
//   "amg"      the same CG preconditioned by one V-cycle of algebraic multigrid (hypre BoomerAMG,
//              built with SCC_HYPRE); iterations nearly independent of the size. The hierarchy is
//              reused for up to `amg_reuse` solves (an old hierarchy is still an SPD preconditioner).
//   "eigen_cg" Eigen's ConjugateGradient (the engine's solver until 2026-12), kept as a reference.
//   "cholmod"  sparse Cholesky (SuiteSparse CHOLMOD); for 2D, small or stiff systems.
#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

namespace scc::solver {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// A matrix the caller owns, seen in place: compressed sparse rows, `rows` x `rows`, column indices
// sorted within each row, the diagonal present, symmetric positive definite (so the same arrays
// are also its column-major form). outer has rows + 1 entries; inner and values outer[rows].
struct CsrView {
  int rows = 0;
  const int* outer = nullptr;
  const int* inner = nullptr;
  const double* values = nullptr;
};

// A view of a compressed Eigen matrix (no copy; A must outlive the view).
CsrView csr_view(const SparseMatrix& A);

// One per system: the scene holds one for the pressure and one for the viscosity.
struct Settings {
  std::string kind = "cg";                // "cg" | "amg" | "eigen_cg" | "cholmod"
  std::string preconditioner = "jacobi";  // "jacobi" | "ichol" ("cg" and "eigen_cg" only)
  double tolerance = 1e-8;                // relative residual |Ax-b|/|b|, in (0, 1e-2]
  int max_iterations = 5000;              // per right-hand side, > 0
  int amg_reuse = 10;                     // "amg": solves that may share one hierarchy, >= 1
  double amg_regrowth = 1.5;              // "amg": set up anew once a solve needs more than this
                                          // times the iterations per rhs right after the setup, >= 1
  double amg_strong_threshold = 0.5;      // "amg": BoomerAMG strength of connection, in (0, 1);
                                          // hypre suggests 0.25 in 2D, 0.5 in 3D
};

struct Result {
  int iterations = 0;     // summed over right-hand sides (cholmod: 0)
  double residual = 0;    // largest relative residual
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // B and X with one column per right-hand side; X holds the initial guess (a zero guess when its
  // shape differs from B's). Throws SolverError (with iterations and residual) when it does not
  // converge; `what` names the system in the message ("pressure", "viscosity").
  virtual Result solve(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X,
                       const std::string& what) = 0;
  // Rows that belong together (the particles of one rigid cluster, whose mutual couplings are
  // orders of magnitude stiffer than the rest): group[i] >= 0 names row i's group, < 0 none.
  // "cg" with "jacobi" then preconditions each group by the inverse of its diagonal block (block
  // Jacobi); the other kinds ignore it. Holds for the following solves until set again (an empty
  // vector: no groups). Each solve checks the size against its matrix.
  virtual void set_row_groups(std::vector<int> group) { (void)group; }
  // Coarse cells for "cg" with "jacobi": cell[i] in 0 .. m-1 names row i's cell (every cell
  // holding a row); the solves then take the two-level preconditioner of two_level.cpp (the
  // one-level one plus a coarse correction over the cells). The other kinds ignore it. Holds until
  // set again (an empty vector: one level).
  virtual void set_coarse_cells(std::vector<int> cell) { (void)cell; }
  // The same on an Eigen matrix, seen through csr_view (compressed first if it is not).
  Result solve(const SparseMatrix& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, const std::string& what);
};

// Throws ConfigError on an unknown kind or preconditioner, or a setting out of range.
std::unique_ptr<LinearSolver> make_solver(const Settings& s);

// Whether this build has the "amg" kind (CMake option SCC_HYPRE).
bool amg_available();

}  // namespace scc::solver
