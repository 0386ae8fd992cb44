// Linear solvers: every backend (our CG with Jacobi or incomplete Cholesky, CG with BoomerAMG,
// Eigen's CG, CHOLMOD) agrees on MPS-like SPD systems; multi-rhs, warm start, errors, determinism.
#include <doctest/doctest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// 3D 7-point Laplacian plus a diagonal shift, n^3 unknowns, Dirichlet outside.
SparseMatrix laplacian_3d(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(7L * n * n * n);
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (auto& q : nb)
          if (q[0] >= 0 && q[0] < n && q[1] >= 0 && q[1] < n && q[2] >= 0 && q[2] < n)
            t.emplace_back(id(i, j, k), id(q[0], q[1], q[2]), -1.0);
        t.emplace_back(id(i, j, k), id(i, j, k), 6.0 + shift);
      }
  SparseMatrix A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// Three right-hand sides: smooth, constant, rough.
Eigen::MatrixXd three_rhs(Eigen::Index rows) {
  Eigen::MatrixXd B(rows, 3);
  for (Eigen::Index r = 0; r < rows; ++r) B.row(r) << std::sin(0.1 * r), 1.0, (r % 7) - 3.0;
  return B;
}

// The iterative kinds this build has, with their preconditioner.
std::vector<Settings> iterative_kinds(double tolerance) {
  std::vector<Settings> v{{"cg", "jacobi", tolerance, 5000}, {"cg", "ichol", tolerance, 5000},
                          {"eigen_cg", "jacobi", tolerance, 5000}};
  if (amg_available()) v.push_back({"amg", "jacobi", tolerance, 5000});
  return v;
}

// Restores the OpenMP thread count when a test ends, passed or not.
struct ThreadCount {
  explicit ThreadCount(int n) : old(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(old); }
  int old;
};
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

TEST_CASE("every backend agrees with cholmod on 2D and 3D systems") {
  const ThreadCount one(1);  // fast on a loaded machine; threads are tested below
  for (const auto& A : {laplacian_2d(30, 0.01), laplacian_3d(22, 0.01)}) {
    const Eigen::MatrixXd B = three_rhs(A.rows());
    Eigen::MatrixXd Xc = Eigen::MatrixXd::Zero(A.rows(), 3);
    make_solver({"cholmod", "jacobi", 1e-10, 5000})->solve(A, B, Xc, "test");
    CHECK((A * Xc - B).norm() / B.norm() < 1e-10);
    for (const auto& s : iterative_kinds(1e-10)) {
      CAPTURE(s.kind);
      CAPTURE(s.preconditioner);
      CAPTURE(A.rows());
      Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), 3);
      const auto r = make_solver(s)->solve(csr_view(A), B, X, "test");
      CHECK(r.iterations > 0);
      CHECK(r.residual <= 1e-10);
      CHECK((X - Xc).norm() / Xc.norm() < 1e-8);
    }
  }
}

TEST_CASE("amg needs far fewer iterations than jacobi on a 3D Laplacian") {
  const ThreadCount one(1);  // fast on a loaded machine; threads are tested below
  if (!amg_available()) return;
  const auto A = laplacian_3d(22, 0.0);
  const Eigen::MatrixXd B = three_rhs(A.rows());
  Eigen::MatrixXd Xj = Eigen::MatrixXd::Zero(A.rows(), 3), Xa = Xj;
  const auto rj = make_solver({"cg", "jacobi", 1e-8, 5000})->solve(A, B, Xj, "test");
  const auto ra = make_solver({"amg", "jacobi", 1e-8, 5000})->solve(A, B, Xa, "test");
  CHECK(ra.iterations * 3 < rj.iterations);
}

TEST_CASE("several right-hand sides give the bits of one column at a time") {
  const ThreadCount one(1);  // fast on a loaded machine; threads are tested below
  const auto A = laplacian_3d(21, 0.1);
  const Eigen::MatrixXd B = three_rhs(A.rows());
  for (const auto& s : iterative_kinds(1e-9)) {
    if (s.kind == "eigen_cg") continue;  // column by column anyway
    CAPTURE(s.kind);
    CAPTURE(s.preconditioner);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), 3);
    const auto all = make_solver(s)->solve(A, B, X, "test");
    int summed = 0;
    for (int c = 0; c < 3; ++c) {
      Eigen::MatrixXd x = Eigen::MatrixXd::Zero(A.rows(), 1);
      summed += make_solver(s)->solve(A, B.col(c), x, "test").iterations;
      CHECK(x.col(0) == X.col(c));
    }
    CHECK(summed == all.iterations);
  }
}

TEST_CASE("a zero right-hand side gives a zero solution, whatever the guess") {
  const auto A = laplacian_3d(10, 0.0);
  Eigen::MatrixXd B = three_rhs(A.rows());
  B.col(1).setZero();
  for (const auto& s : iterative_kinds(1e-8)) {
    CAPTURE(s.kind);
    Eigen::MatrixXd X = Eigen::MatrixXd::Ones(A.rows(), 3);
    make_solver(s)->solve(A, B, X, "test");
    CHECK(X.col(1).isZero(0));
    CHECK((A * X.col(0) - B.col(0)).norm() / B.col(0).norm() < 1e-7);
  }
}

TEST_CASE("a warm start near the solution needs fewer iterations") {
  const ThreadCount one(1);  // fast on a loaded machine; threads are tested below
  const auto A = laplacian_3d(20, 0.01);
  const Eigen::MatrixXd B = three_rhs(A.rows());
  for (const auto& s : iterative_kinds(1e-9)) {
    CAPTURE(s.kind);
    CAPTURE(s.preconditioner);
    auto solver = make_solver(s);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), 3);
    const auto cold = solver->solve(A, B, X, "test");
    X += 1e-4 * Eigen::MatrixXd::Ones(A.rows(), 3);  // as from the previous time step
    const auto warm = solver->solve(A, B, X, "test");
    CHECK(warm.iterations < cold.iterations);
    CHECK(warm.iterations > 0);
  }
}

TEST_CASE("non-convergence names the system and the backend") {
  const auto A = laplacian_3d(16, 0.0);
  const Eigen::MatrixXd B = three_rhs(A.rows());
  for (const auto& s : iterative_kinds(1e-12)) {
    if (s.kind == "eigen_cg") continue;
    CAPTURE(s.kind);
    Settings t = s;
    t.max_iterations = 2;
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), 3);
    try {
      make_solver(t)->solve(A, B, X, "viscosity");
      FAIL("expected SolverError");
    } catch (const SolverError& e) {
      CHECK(e.iterations == 2);
      CHECK(e.residual > 1e-12);
      const std::string m = e.what(), head = "viscosity solve (" + (s.kind == "cg" ? std::string("cg") : s.kind) +
                                                 "): no convergence after 2 iterations, relative residual ";
      CHECK(m.rfind(head, 0) == 0);
      CHECK(m.find("(tolerance 1e-12, 4096 unknowns; residual at iteration 0: 1, 1: ") != std::string::npos);
      CHECK(m.find(", 2: ") != std::string::npos);  // the history of the residual, ending at the last iteration
    }
  }
}

TEST_CASE("1 and 2 threads give the same bits (row blocks do not depend on the thread count)") {
  const auto A = laplacian_3d(21, 0.05);  // 9,261 rows: 9 blocks of rows, whatever the threads
  const Eigen::MatrixXd B = three_rhs(A.rows());
  for (const auto& s : iterative_kinds(1e-9)) {
    if (s.kind != "cg") continue;
    CAPTURE(s.preconditioner);
    Eigen::MatrixXd X1 = Eigen::MatrixXd::Zero(A.rows(), 3), X2 = X1;
    decltype(make_solver(s)->solve(A, B, X1, "test")) r1, r2;
    {
      const ThreadCount one(1);
      r1 = make_solver(s)->solve(A, B, X1, "test");
    }
    {
      const ThreadCount two(2);
      r2 = make_solver(s)->solve(A, B, X2, "test");
    }
    CHECK(r1.iterations == r2.iterations);
    CHECK(r1.residual == r2.residual);
    CHECK(X1 == X2);
  }
}

TEST_CASE("reruns with 2 threads give the same bits") {
  const ThreadCount two(2);
  const auto A = laplacian_3d(21, 0.05);  // 9,261 rows: 2 blocks of rows
  const Eigen::MatrixXd B = three_rhs(A.rows());
  for (const auto& s : iterative_kinds(1e-9)) {
    if (s.kind == "eigen_cg") continue;
    CAPTURE(s.kind);
    CAPTURE(s.preconditioner);
    Eigen::MatrixXd X1 = Eigen::MatrixXd::Zero(A.rows(), 3), X2 = X1;
    const auto r1 = make_solver(s)->solve(A, B, X1, "test");
    const auto r2 = make_solver(s)->solve(A, B, X2, "test");
    CHECK(r1.iterations == r2.iterations);
    CHECK(r1.residual == r2.residual);
    CHECK(X1 == X2);
  }
}

TEST_CASE("amg iterations stay nearly flat from 8k to 216k unknowns") {
  const ThreadCount one(1);  // fast on a loaded machine; threads are tested below
  if (!amg_available()) return;
  std::vector<double> per_rhs;
  for (int n : {20, 40, 60}) {
    const auto A = laplacian_3d(n, 0.0);
    Eigen::MatrixXd B = three_rhs(A.rows()).col(0), X = Eigen::MatrixXd::Zero(A.rows(), 1);
    per_rhs.push_back(make_solver({"amg", "jacobi", 1e-8, 500})->solve(A, B, X, "test").iterations);
    MESSAGE((n * n * n) << " unknowns: " << per_rhs.back() << " amg-cg iterations");
  }
  CHECK(per_rhs[2] <= 1.5 * per_rhs[0]);
  CHECK(per_rhs[1] <= 1.5 * per_rhs[0]);
}

TEST_CASE("amg reuses its hierarchy on a changed matrix and sets up anew on a new size") {
  if (!amg_available()) return;
  auto s = make_solver({"amg", "jacobi", 1e-10, 500, 4});
  for (const auto& A : {laplacian_3d(14, 0.0), laplacian_3d(14, 0.3), laplacian_3d(14, 3.0), laplacian_3d(15, 0.0),
                        laplacian_3d(14, 0.0)}) {
    const Eigen::MatrixXd B = three_rhs(A.rows());
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), 3), Xc = X;
    make_solver({"cholmod"})->solve(A, B, Xc, "test");
    s->solve(A, B, X, "test");
    CHECK((X - Xc).norm() / Xc.norm() < 1e-8);
  }
}

TEST_CASE("amg settings are checked") {
  CHECK_THROWS_WITH_AS(make_solver({"amg", "jacobi", 1e-8, 10, 0}), "solver amg_reuse: expected >= 1, got 0", ConfigError);
  CHECK_THROWS_AS(make_solver({"amg", "jacobi", 1e-8, 10, 5, 0.5}), ConfigError);
  CHECK_THROWS_AS(make_solver({"amg", "jacobi", 1e-8, 10, 5, 1.5, 1.0}), ConfigError);
  CHECK_THROWS_WITH_AS(make_solver({"cg", "amg", 1e-8, 10}),
                       "preconditioner: expected \"jacobi\" or \"ichol\", got \"amg\"", ConfigError);
}

namespace {
// The 3D Laplacian with 2 x 2 x 2 clusters whose internal couplings are `stiff` times the rest
// (the viscous system of rigid CA clusters: rigid_viscosity_factor); group[i] is row i's cluster,
// -1 for rows outside (every other cluster slot stays free, as the mortar does).
SparseMatrix clustered_3d(int n, double stiff, std::vector<int>& group) {
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  group.assign(static_cast<std::size_t>(n) * n * n, -1);
  const int c = n / 2;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const int g = ((i / 2) * c + j / 2) * c + k / 2;
        if (i / 2 < c && j / 2 < c && k / 2 < c && g % 2 == 0) group[id(i, j, k)] = g;
      }
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const int a = id(i, j, k);
        double d = 0.05;
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (auto& q : nb) {
          double w = 1.0;
          if (q[0] >= 0 && q[0] < n && q[1] >= 0 && q[1] < n && q[2] >= 0 && q[2] < n) {
            const int b = id(q[0], q[1], q[2]);
            if (group[a] >= 0 && group[a] == group[b]) w = stiff;
            t.emplace_back(a, b, -w);
          }
          d += w;
        }
        t.emplace_back(a, a, d);
      }
  SparseMatrix A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}
}  // namespace

TEST_CASE("block Jacobi on stiff clusters: the same solution in far fewer iterations") {
  std::vector<int> group;
  const auto A = clustered_3d(16, 1e3, group);  // 4,096 rows, 256 clusters of 8
  const Eigen::MatrixXd B = three_rhs(A.rows());
  Eigen::MatrixXd Xj = Eigen::MatrixXd::Zero(A.rows(), 3), Xb = Xj, Xc = Xj;
  const auto rj = make_solver({"cg", "jacobi", 1e-10, 20000})->solve(A, B, Xj, "test");
  auto blocked = make_solver({"cg", "jacobi", 1e-10, 20000});
  blocked->set_row_groups(group);
  const auto rb = blocked->solve(A, B, Xb, "test");
  make_solver({"cholmod", "jacobi", 1e-10, 5000})->solve(A, B, Xc, "test");
  MESSAGE("jacobi " << rj.iterations << " iterations, block jacobi " << rb.iterations);
  CHECK(rb.iterations * 4 < rj.iterations);
  CHECK((Xb - Xc).norm() / Xc.norm() < 1e-7);
  CHECK((Xj - Xc).norm() / Xc.norm() < 1e-7);
  // Cleared groups: Jacobi again, to the bit.
  blocked->set_row_groups({});
  Eigen::MatrixXd X2 = Eigen::MatrixXd::Zero(A.rows(), 3);
  const auto r2 = blocked->solve(A, B, X2, "test");
  CHECK(r2.iterations == rj.iterations);
  CHECK(X2 == Xj);
  // A group vector of the wrong size is an error, not a silent mismatch.
  blocked->set_row_groups(std::vector<int>(10, 0));
  CHECK_THROWS_AS(blocked->solve(A, B, X2, "test"), SolverError);
}

TEST_CASE("block Jacobi: 1 and 2 threads give the same bits") {
  std::vector<int> group;
  const auto A = clustered_3d(22, 1e3, group);  // 10,648 rows: several row blocks
  const Eigen::MatrixXd B = three_rhs(A.rows());
  Eigen::MatrixXd X1 = Eigen::MatrixXd::Zero(A.rows(), 3), X2 = X1;
  Result r1, r2;
  {
    const ThreadCount one(1);
    auto s = make_solver({"cg", "jacobi", 1e-9, 20000});
    s->set_row_groups(group);
    r1 = s->solve(A, B, X1, "test");
  }
  {
    const ThreadCount two(2);
    auto s = make_solver({"cg", "jacobi", 1e-9, 20000});
    s->set_row_groups(group);
    r2 = s->solve(A, B, X2, "test");
  }
  CHECK(r1.iterations == r2.iterations);
  CHECK(X1 == X2);
}

namespace {
// 3D 7-point operator whose coefficient jumps by `contrast` between slabs of 4 planes (a viscosity
// of pre-yield against yielded concrete), plus a diagonal shift; cells: cubes of c^3 nodes.
SparseMatrix jumping_3d(int n, double contrast, double shift, int c, std::vector<int>& cell) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  auto coef = [&](int i) { return (i / 4) % 2 ? contrast : 1.0; };
  cell.assign(static_cast<std::size_t>(n) * n * n, 0);
  const int nc = (n + c - 1) / c;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        double d = shift * coef(i);
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (auto& q : nb) {
          const double a = 0.5 * (coef(i) + coef(std::clamp(q[0], 0, n - 1)));
          d += a;  // Dirichlet outside
          if (q[0] >= 0 && q[0] < n && q[1] >= 0 && q[1] < n && q[2] >= 0 && q[2] < n)
            t.emplace_back(id(i, j, k), id(q[0], q[1], q[2]), -a);
        }
        t.emplace_back(id(i, j, k), id(i, j, k), d);
        cell[id(i, j, k)] = ((i / c) * nc + j / c) * nc + k / c;
      }
  SparseMatrix A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}
}  // namespace

TEST_CASE("two-level preconditioner: the same solution in far fewer iterations, and one level again when cleared") {
  std::vector<int> cell;
  const auto A = jumping_3d(32, 1e3, 1e-3, 4, cell);  // 32,768 rows, 512 cells, contrast 1e3
  const Eigen::MatrixXd B = three_rhs(A.rows());
  Eigen::MatrixXd Xj = Eigen::MatrixXd::Zero(A.rows(), 3), Xt = Xj, Xc = Xj;
  const auto rj = make_solver({"cg", "jacobi", 1e-10, 20000})->solve(A, B, Xj, "test");
  auto two = make_solver({"cg", "jacobi", 1e-10, 20000});
  two->set_coarse_cells(cell);
  const auto rt = two->solve(A, B, Xt, "test");
  make_solver({"cholmod", "jacobi", 1e-10, 5000})->solve(A, B, Xc, "test");
  MESSAGE("jacobi " << rj.iterations << " iterations, two-level " << rt.iterations);
  CHECK(rt.iterations * 2 < rj.iterations);  // 172 against 432 when written
  CHECK((Xt - Xc).norm() / Xc.norm() < 1e-7);
  CHECK((Xj - Xc).norm() / Xc.norm() < 1e-7);
  two->set_coarse_cells({});
  Eigen::MatrixXd X2 = Eigen::MatrixXd::Zero(A.rows(), 3);
  const auto r2 = two->solve(A, B, X2, "test");
  CHECK(r2.iterations == rj.iterations);
  CHECK(X2 == Xj);
  // Cells that do not fit the matrix are errors, not a silent mismatch.
  two->set_coarse_cells(std::vector<int>(10, 0));
  CHECK_THROWS_AS(two->solve(A, B, X2, "test"), SolverError);
  std::vector<int> gap = cell;
  for (auto& c : gap) c *= 2;  // every odd cell empty
  two->set_coarse_cells(gap);
  CHECK_THROWS_AS(two->solve(A, B, X2, "test"), SolverError);
}

TEST_CASE("two-level preconditioner with block Jacobi inside, and 1 and 2 threads give the same bits") {
  std::vector<int> cell, group;
  const auto A = jumping_3d(22, 1e2, 1e-2, 4, cell);  // 10,648 rows: several row blocks
  group.assign(A.rows(), -1);
  for (long r = 0; r + 1 < A.rows(); r += 50) group[r] = group[r + 1] = static_cast<int>(r);  // pairs
  const Eigen::MatrixXd B = three_rhs(A.rows());
  Eigen::MatrixXd X1 = Eigen::MatrixXd::Zero(A.rows(), 3), X2 = X1, Xc = X1;
  Result r1, r2;
  for (int threads : {1, 2}) {
    const ThreadCount tc(threads);
    auto s = make_solver({"cg", "jacobi", 1e-9, 20000});
    s->set_row_groups(group);
    s->set_coarse_cells(cell);
    (threads == 1 ? r1 : r2) = s->solve(A, B, threads == 1 ? X1 : X2, "test");
  }
  make_solver({"cholmod", "jacobi", 1e-10, 5000})->solve(A, B, Xc, "test");
  CHECK(r1.iterations == r2.iterations);
  CHECK(X1 == X2);
  CHECK((X1 - Xc).norm() / Xc.norm() < 1e-6);
}
