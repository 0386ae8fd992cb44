// Linear-solver benchmark (not a ctest): iterations, seconds and seconds per unknown of each
// backend on 3D 7-point Laplacians, the MPS systems' stand-ins:
//   pressure   the Laplacian with Dirichlet walls, 1 right-hand side;
//   viscosity  the Laplacian plus a diagonal shift (rho/dt against eta/l0^2), 3 right-hand sides.
// Usage: build/tests/bench_solver [--sizes 10000,100000,1000000] [--threads 1,2]
//                                 [--kinds eigen_cg,cg,amg] [--shift 0.5] [--repeat 2]
// Each run makes a new solver and solves twice from a zero guess: "s" is the first solve, with
// the AMG setup in it; "s reused" the second, which reuses the AMG hierarchy (as amg_reuse lets
// the steps of a simulation do). Best of `repeat` runs; a Markdown table on stdout.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "scc/solver/linear_solver.hpp"

using namespace scc::solver;

namespace {

SparseMatrix laplacian_3d(int n, double shift) {
  // Row by row in order: already compressed and sorted, no triplet pass (1M rows).
  const long N = static_cast<long>(n) * n * n;
  SparseMatrix A(N, N);
  A.reserve(Eigen::VectorXi::Constant(N, 7));
  auto id = [n](int i, int j, int k) { return (static_cast<long>(i) * n + j) * n + k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const long r = id(i, j, k);
        if (i > 0) A.insert(r, id(i - 1, j, k)) = -1;
        if (j > 0) A.insert(r, id(i, j - 1, k)) = -1;
        if (k > 0) A.insert(r, id(i, j, k - 1)) = -1;
        A.insert(r, r) = 6 + shift;
        if (k < n - 1) A.insert(r, id(i, j, k + 1)) = -1;
        if (j < n - 1) A.insert(r, id(i, j + 1, k)) = -1;
        if (i < n - 1) A.insert(r, id(i + 1, j, k)) = -1;
      }
  A.makeCompressed();
  return A;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sizes{"10000", "100000", "1000000"}, threads{"1", "2"}, kinds{"eigen_cg", "cg", "amg"};
  double shift = 0.5;
  int repeat = 2;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--sizes") sizes = split(value);
    else if (key == "--threads") threads = split(value);
    else if (key == "--kinds") kinds = split(value);
    else if (key == "--shift") shift = std::stod(value);
    else if (key == "--repeat") repeat = std::stoi(value);
    else {
      std::fprintf(stderr, "bench_solver: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::printf("| system | unknowns | rhs | solver | threads | iterations | s | s/unknown | s reused | s/unknown reused |\n");
  std::printf("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& size : sizes) {
    const int n = static_cast<int>(std::lround(std::cbrt(std::stod(size))));
    for (const bool viscosity : {false, true}) {
      const SparseMatrix A = laplacian_3d(n, viscosity ? shift : 0.0);
      const int k = viscosity ? 3 : 1;
      Eigen::MatrixXd B(A.rows(), k);
      for (Eigen::Index r = 0; r < A.rows(); ++r)
        for (int c = 0; c < k; ++c) B(r, c) = std::sin(0.001 * (c + 1) * r) + 0.5;
      for (const auto& kind : kinds) {
        if (kind == "amg" && !amg_available()) continue;
        for (const auto& t : threads) {
          omp_set_num_threads(std::stoi(t));
          double best[2] = {1e300, 1e300};
          int iterations = 0;
          for (int run = 0; run < repeat; ++run) {
            auto solver = make_solver({kind, "jacobi", 1e-8, 20000});
            for (double& b : best) {
              Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), k);
              const auto t0 = std::chrono::steady_clock::now();
              iterations = solver->solve(A, B, X, viscosity ? "viscosity" : "pressure").iterations;
              b = std::min(b, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
          }
          const double rows = static_cast<double>(A.rows());
          const char* name = kind == "amg" ? "amg-cg" : (kind == "cg" ? "jacobi-cg (own)" : "jacobi-cg (Eigen)");
          std::printf("| %s | %ld | %d | %s | %s | %d | %.3g | %.3g | %.3g | %.3g |\n", viscosity ? "viscosity" : "pressure",
                      static_cast<long>(A.rows()), k, name, t.c_str(), iterations, best[0], best[0] / rows, best[1],
                      best[1] / rows);
          std::fflush(stdout);
        }
      }
    }
  }
}
