// make_solver and the backends: our CG (Jacobi, incomplete Cholesky), CG with BoomerAMG, Eigen's
// CG (reference), CHOLMOD.
#include "scc/solver/linear_solver.hpp"

#include <cholmod.h>

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>

#include "pcg.hpp"
#include "scc/core/error.hpp"
#ifdef SCC_HAVE_HYPRE
#include "amg_hypre.hpp"
#endif

namespace scc::solver {
namespace {

using ConstMap = Eigen::Map<const SparseMatrix>;

ConstMap as_eigen(const CsrView& A) {
  return ConstMap(A.rows, A.rows, A.outer[A.rows], A.outer, A.inner, A.values);
}

Result to_result(const detail::PcgOutcome& o) { return {o.iterations, o.residual}; }

class Cg final : public LinearSolver {
 public:
  explicit Cg(const Settings& s) : s_(s) {}
  using LinearSolver::solve;
  Result solve(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, const std::string& what) override {
    const detail::Blocks blocks(A.rows);
    detail::Preconditioner* one_level = &jacobi_;
    if (!group_.empty()) {
      block_.setup(A, blocks, group_);
      one_level = &block_;
    } else {
      jacobi_.setup(A, blocks);
    }
    detail::Preconditioner* M = one_level;
    if (!cell_.empty()) {
      two_level_.setup(A, blocks, cell_, *one_level);
      M = &two_level_;
    }
    return to_result(detail::pcg(A, B, X, *M, blocks, s_.tolerance, s_.max_iterations, "cg", what));
  }
  void set_row_groups(std::vector<int> group) override { group_ = std::move(group); }
  void set_coarse_cells(std::vector<int> cell) override { cell_ = std::move(cell); }

 private:
  Settings s_;
  detail::Jacobi jacobi_;
  detail::BlockJacobi block_;
  detail::TwoLevel two_level_;
  std::vector<int> group_, cell_;
};

// Eigen's incomplete Cholesky (Lin and More 1999) with AMD ordering, applied column by column.
class Ichol final : public detail::Preconditioner {
 public:
  void setup(const CsrView& A) {
    ic_.compute(as_eigen(A));
    if (ic_.info() != Eigen::Success) throw SolverError("ichol: incomplete factorisation failed", 0, NAN);
  }
  void apply(const detail::Blocks&, const double* r, double* z, int k) override {
    const long n = ic_.rows();
    Eigen::VectorXd rc(n), zc(n);
    for (int c = 0; c < k; ++c) {
      for (long i = 0; i < n; ++i) rc[i] = r[i * k + c];
      zc = ic_.solve(rc);
      for (long i = 0; i < n; ++i) z[i * k + c] = zc[i];
    }
  }

 private:
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> ic_;
};

class IcholCg final : public LinearSolver {
 public:
  explicit IcholCg(const Settings& s) : s_(s) {}
  using LinearSolver::solve;
  Result solve(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, const std::string& what) override {
    const detail::Blocks blocks(A.rows);
    ic_.setup(A);
    return to_result(detail::pcg(A, B, X, ic_, blocks, s_.tolerance, s_.max_iterations, "cg", what));
  }

 private:
  Settings s_;
  Ichol ic_;
};

#ifdef SCC_HAVE_HYPRE
// CG with one BoomerAMG V-cycle as preconditioner. The hierarchy of an older matrix of the same
// size is still a symmetric positive definite preconditioner, only a weaker one as the matrix
// drifts: it is reused for up to amg_reuse solves, and set up anew earlier once a solve needs
// more than amg_regrowth times (and 2 more than) the iterations per rhs of the first solve after
// the setup, or when a solve with a reused hierarchy does not converge (then that solve is redone).
class AmgCg final : public LinearSolver {
 public:
  explicit AmgCg(const Settings& s) : s_(s), amg_(s.amg_strong_threshold) {}
  using LinearSolver::solve;
  Result solve(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, const std::string& what) override {
    const detail::Blocks blocks(A.rows);
    if (!amg_.ready() || amg_.rows() != A.rows || stale_ || uses_ >= s_.amg_reuse) setup(A);
    const bool fresh = uses_ == 0;
    detail::PcgOutcome o;
    try {
      o = detail::pcg(A, B, X, amg_, blocks, s_.tolerance, s_.max_iterations, "amg", what);
    } catch (const SolverError&) {
      if (fresh) throw;
      setup(A);
      return solve(A, B, X, what);
    }
    ++uses_;
    if (o.columns > 0) {
      const double per_rhs = static_cast<double>(o.iterations) / o.columns;
      if (uses_ == 1)
        baseline_ = per_rhs;
      else if (per_rhs > std::max(s_.amg_regrowth * baseline_, baseline_ + 2))
        stale_ = true;
    }
    return to_result(o);
  }

 private:
  void setup(const CsrView& A) {
    amg_.setup(A);
    uses_ = 0;
    stale_ = false;
  }
  Settings s_;
  detail::HypreAmg amg_;
  int uses_ = 0;
  bool stale_ = false;
  double baseline_ = 0;
};
#endif

// Eigen's ConjugateGradient, the engine's solver before our own; kept as a reference.
template <class Preconditioner>
class EigenCg final : public LinearSolver {
 public:
  explicit EigenCg(const Settings& s) : s_(s) {}
  using LinearSolver::solve;
  Result solve(const CsrView& view, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, const std::string& what) override {
    if (X.rows() != B.rows() || X.cols() != B.cols()) X = Eigen::MatrixXd::Zero(B.rows(), B.cols());
    const ConstMap A = as_eigen(view);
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
        throw SolverError(what + " solve (eigen_cg): no convergence after " + std::to_string(cg_.iterations()) +
                              " iterations, relative residual " + format_number(res) + " (tolerance " +
                              format_number(s_.tolerance) + ", " + std::to_string(A.rows()) + " unknowns)",
                          static_cast<int>(cg_.iterations()), res);
      X.col(c) = x;
    }
    return r;
  }

 private:
  Settings s_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

// CHOLMOD on the caller's arrays: the rows of a symmetric matrix are its columns, so the CSR
// arrays are handed over as CSC without a copy (only the lower triangle is read).
class Cholmod final : public LinearSolver {
 public:
  explicit Cholmod(const Settings& s) : s_(s) { cholmod_start(&common_); }
  ~Cholmod() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
  using LinearSolver::solve;
  Result solve(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, const std::string& what) override {
    cholmod_sparse a{};
    a.nrow = a.ncol = static_cast<std::size_t>(A.rows);
    a.nzmax = static_cast<std::size_t>(A.outer[A.rows]);
    a.p = const_cast<int*>(A.outer);
    a.i = const_cast<int*>(A.inner);
    a.x = const_cast<double*>(A.values);
    a.stype = -1;
    a.itype = CHOLMOD_INT;
    a.xtype = CHOLMOD_REAL;
    a.dtype = CHOLMOD_DOUBLE;
    a.sorted = 1;
    a.packed = 1;
    if (factor_) cholmod_free_factor(&factor_, &common_);
    factor_ = cholmod_analyze(&a, &common_);
    if (!factor_ || !cholmod_factorize(&a, factor_, &common_) || common_.status != CHOLMOD_OK)
      throw SolverError(what + " solve (cholmod): factorisation failed (matrix not positive definite?)", 0, NAN);
    Eigen::MatrixXd Bc = B;  // cholmod_dense wants a mutable pointer
    cholmod_dense b{};
    b.nrow = static_cast<std::size_t>(Bc.rows());
    b.ncol = static_cast<std::size_t>(Bc.cols());
    b.nzmax = b.d = b.nrow;
    b.nzmax *= b.ncol;
    b.x = Bc.data();
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor_, &b, &common_);
    if (!x) throw SolverError(what + " solve (cholmod): solve failed", 0, NAN);
    X = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), Bc.rows(), Bc.cols());
    cholmod_free_dense(&x, &common_);
    Result r;
    const ConstMap Am = as_eigen(A);
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      const double nb = B.col(c).norm();
      const double nr = (Am * X.col(c) - B.col(c)).norm();
      r.residual = std::max(r.residual, nb > 0 ? nr / nb : nr);
    }
    if (!X.allFinite() || !(r.residual < std::max(1e-6, 100 * s_.tolerance)))
      throw SolverError(what + " solve (cholmod): relative residual " + format_number(r.residual), 0, r.residual);
    return r;
  }

 private:
  Settings s_;
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
};

}  // namespace

CsrView csr_view(const SparseMatrix& A) {
  return {static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr()};
}

Result LinearSolver::solve(const SparseMatrix& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X,
                           const std::string& what) {
  if (A.isCompressed()) return solve(csr_view(A), B, X, what);
  SparseMatrix compressed = A;
  compressed.makeCompressed();
  return solve(csr_view(compressed), B, X, what);
}

bool amg_available() {
#ifdef SCC_HAVE_HYPRE
  return true;
#else
  return false;
#endif
}

std::unique_ptr<LinearSolver> make_solver(const Settings& s) {
  if (!(s.tolerance > 0 && s.tolerance <= 1e-2)) throw ConfigError(expected("solver tolerance", "in (0, 1e-2]", s.tolerance));
  if (s.max_iterations <= 0) throw ConfigError(expected("solver max_iterations", "> 0", s.max_iterations));
  const bool jacobi = s.preconditioner == "jacobi", ichol = s.preconditioner == "ichol";
  if ((s.kind == "cg" || s.kind == "eigen_cg") && !jacobi && !ichol)
    throw ConfigError("preconditioner: expected \"jacobi\" or \"ichol\", got \"" + s.preconditioner + "\"");
  if (s.kind == "cg") {
    if (jacobi) return std::make_unique<Cg>(s);
    return std::make_unique<IcholCg>(s);
  }
  if (s.kind == "eigen_cg") {
    if (jacobi) return std::make_unique<EigenCg<Eigen::DiagonalPreconditioner<double>>>(s);
    return std::make_unique<EigenCg<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>>(s);
  }
  if (s.kind == "amg") {
    if (s.amg_reuse < 1) throw ConfigError(expected("solver amg_reuse", ">= 1", s.amg_reuse));
    if (!(s.amg_regrowth >= 1)) throw ConfigError(expected("solver amg_regrowth", ">= 1", s.amg_regrowth));
    if (!(s.amg_strong_threshold > 0 && s.amg_strong_threshold < 1))
      throw ConfigError(expected("solver amg_strong_threshold", "in (0, 1)", s.amg_strong_threshold));
#ifdef SCC_HAVE_HYPRE
    return std::make_unique<AmgCg>(s);
#else
    throw ConfigError("solver: \"amg\" needs hypre, and this build has none (CMake option SCC_HYPRE)");
#endif
  }
  if (s.kind == "cholmod") return std::make_unique<Cholmod>(s);
  throw ConfigError("solver: expected \"cg\", \"amg\", \"eigen_cg\" or \"cholmod\", got \"" + s.kind + "\"");
}

}  // namespace scc::solver
