#include "scc/solver/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <cmath>
#include <cstdio>

#include "scc/core/error.hpp"

namespace scc::solver {
namespace {

double relative_residual(const SparseMatrix& A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  const double nb = b.norm();
  const double nr = (A * x - b).norm();
  return nb > 0 ? nr / nb : nr;
}

template <class Preconditioner>
class Cg final : public LinearSolver {
 public:
  explicit Cg(const Settings& s) : s_(s) {}
  Result solve(const SparseMatrix& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X,
               const std::string& what) override {
    Result r;
    cg_.setTolerance(s_.tolerance);
    cg_.setMaxIterations(s_.max_iterations);
    cg_.compute(A);
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      const Eigen::VectorXd b = B.col(c);
      if (b.norm() == 0) {
        X.col(c).setZero();
        continue;
      }
      Eigen::VectorXd x = cg_.solveWithGuess(b, X.col(c));
      r.iterations += static_cast<int>(cg_.iterations());
      const double res = cg_.error();
      r.residual = std::max(r.residual, res);
      if (cg_.info() != Eigen::Success || !std::isfinite(res) || !x.allFinite())
        throw SolverError(what + " solve (cg): no convergence after " +
                              std::to_string(cg_.iterations()) + " iterations, relative residual " +
                              format_number(res) + " (tolerance " + format_number(s_.tolerance) + ", " +
                              std::to_string(A.rows()) + " unknowns)",
                          static_cast<int>(cg_.iterations()), res);
      X.col(c) = x;
    }
    return r;
  }

 private:
  Settings s_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

class Cholmod final : public LinearSolver {
 public:
  explicit Cholmod(const Settings& s) : s_(s) {}
  Result solve(const SparseMatrix& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X,
               const std::string& what) override {
    // A symmetric: its row-major storage is also the column-major storage of A^T = A.
    const Eigen::SparseMatrix<double, Eigen::ColMajor, int> Ac = A;
    llt_.compute(Ac);
    if (llt_.info() != Eigen::Success)
      throw SolverError(what + " solve (cholmod): factorisation failed (matrix not positive definite?)", 0,
                        NAN);
    Result r;
    X = llt_.solve(B);
    for (Eigen::Index c = 0; c < B.cols(); ++c)
      r.residual = std::max(r.residual, relative_residual(A, X.col(c), B.col(c)));
    if (!X.allFinite() || !(r.residual < std::max(1e-6, 100 * s_.tolerance)))
      throw SolverError(what + " solve (cholmod): relative residual " + format_number(r.residual), 0, r.residual);
    return r;
  }

 private:
  Settings s_;
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Lower> llt_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_solver(const Settings& s) {
  if (!(s.tolerance > 0 && s.tolerance <= 1e-2)) throw ConfigError(expected("solver tolerance", "in (0, 1e-2]", s.tolerance));
  if (s.max_iterations <= 0) throw ConfigError(expected("solver max_iterations", "> 0", s.max_iterations));
  if (s.kind == "cg") {
    if (s.preconditioner == "jacobi") return std::make_unique<Cg<Eigen::DiagonalPreconditioner<double>>>(s);
    if (s.preconditioner == "ichol")
      return std::make_unique<Cg<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>>(s);
    throw ConfigError("preconditioner: expected \"jacobi\" or \"ichol\", got \"" + s.preconditioner + "\"");
  }
  if (s.kind == "cholmod") return std::make_unique<Cholmod>(s);
  throw ConfigError("solver: expected \"cg\" or \"cholmod\", got \"" + s.kind + "\"");
}

}  // namespace scc::solver
