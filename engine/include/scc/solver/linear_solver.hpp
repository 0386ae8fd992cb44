#pragma once
// Linear solvers behind one interface, for the symmetric positive definite systems of the implicit
// viscosity and the pressure Poisson equation.
//   "cg"      preconditioned conjugate gradients (Eigen), warm-started from x; Jacobi or
//             incomplete-Cholesky preconditioner. The default: fast on MPS Laplacians here.
//   "cholmod" sparse Cholesky (SuiteSparse CHOLMOD through Eigen's CholmodSupport); for 2D, small or
//             stiff systems. The factorisation is reused for several right-hand sides.
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace scc::solver {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct Settings {
  std::string kind = "cg";                // "cg" | "cholmod"
  std::string preconditioner = "jacobi";  // "jacobi" | "ichol" (cg only)
  double tolerance = 1e-8;                // relative residual |Ax-b|/|b|
  int max_iterations = 5000;
};

struct Result {
  int iterations = 0;     // summed over right-hand sides (cholmod: 0)
  double residual = 0;    // largest relative residual
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // A symmetric positive definite; B and X with one column per right-hand side, X holds the guess.
  // Throws SolverError (with iterations and residual) when it does not converge; `what` names the
  // system in the message ("pressure", "viscosity").
  virtual Result solve(const SparseMatrix& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X,
                       const std::string& what) = 0;
};

// Throws ConfigError on an unknown kind or preconditioner.
std::unique_ptr<LinearSolver> make_solver(const Settings& s);

}  // namespace scc::solver
