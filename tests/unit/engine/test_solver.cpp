// Linear solvers: CG (Jacobi, incomplete Cholesky) and CHOLMOD agree on an MPS-like SPD system.
#include <doctest/doctest.h>

#include "scc/core/error.hpp"
#include "scc/solver/linear_solver.hpp"

using namespace scc;
using namespace scc::solver;

namespace {
// 2D 5-point Laplacian plus a diagonal shift (like rho/dt of the viscosity system), n x n grid.
SparseMatrix laplacian_2d(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double d = shift;
      const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (auto& q : nb) {
        d += 1;  // Dirichlet outside
        if (q[0] >= 0 && q[0] < n && q[1] >= 0 && q[1] < n) t.emplace_back(id(i, j), id(q[0], q[1]), -1.0);
      }
      t.emplace_back(id(i, j), id(i, j), d);
    }
  SparseMatrix A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}
}  // namespace

TEST_CASE("cg and cholmod agree") {
  const auto A = laplacian_2d(30, 0.01);
  Eigen::MatrixXd B(A.rows(), 3);
  for (int r = 0; r < A.rows(); ++r) B.row(r) << std::sin(0.1 * r), 1.0, (r % 7) - 3.0;
  Eigen::MatrixXd Xj = Eigen::MatrixXd::Zero(A.rows(), 3), Xi = Xj, Xc = Xj;
  const auto rj = make_solver({"cg", "jacobi", 1e-10, 5000})->solve(A, B, Xj, "test");
  const auto ri = make_solver({"cg", "ichol", 1e-10, 5000})->solve(A, B, Xi, "test");
  make_solver({"cholmod", "jacobi", 1e-10, 5000})->solve(A, B, Xc, "test");
  CHECK(rj.iterations > 0);
  CHECK(ri.iterations < rj.iterations);  // the stronger preconditioner needs fewer iterations
  CHECK((Xj - Xc).norm() / Xc.norm() < 1e-8);
  CHECK((Xi - Xc).norm() / Xc.norm() < 1e-8);
  CHECK((A * Xc - B).norm() / B.norm() < 1e-10);
}

TEST_CASE("warm start from the solution takes no iterations") {
  const auto A = laplacian_2d(20, 1.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Ones(A.rows(), 1), X = Eigen::MatrixXd::Zero(A.rows(), 1);
  auto s = make_solver({"cg", "jacobi", 1e-10, 5000});
  const auto cold = s->solve(A, B, X, "test");
  const auto warm = s->solve(A, B, X, "test");
  CHECK(cold.iterations > 5);
  CHECK(warm.iterations <= 1);
}

TEST_CASE("non-convergence raises SolverError with iterations and residual") {
  const auto A = laplacian_2d(40, 0.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Ones(A.rows(), 1), X = Eigen::MatrixXd::Zero(A.rows(), 1);
  auto s = make_solver({"cg", "jacobi", 1e-12, 3});
  try {
    s->solve(A, B, X, "pressure");
    FAIL("expected SolverError");
  } catch (const SolverError& e) {
    CHECK(e.iterations == 3);
    CHECK(e.residual > 1e-12);
    CHECK(std::string(e.what()).find("pressure solve (cg): no convergence after 3 iterations") != std::string::npos);
  }
}

TEST_CASE("unknown solver names are configuration errors") {
  CHECK_THROWS_WITH_AS(make_solver({"gmres", "jacobi", 1e-8, 10}), "solver: expected \"cg\", \"amg\", \"eigen_cg\" or \"cholmod\", got \"gmres\"",
                       ConfigError);
  CHECK_THROWS_AS(make_solver({"cg", "amg", 1e-8, 10}), ConfigError);
}
