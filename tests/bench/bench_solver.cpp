// Linear-solver benchmark (not a ctest): iterations, seconds and seconds per unknown of each
// backend on 3D lattice Laplacians, the MPS systems' stand-ins:
//   pressure   the Laplacian with Dirichlet walls, 1 right-hand side;
//   viscosity  the Laplacian plus a diagonal shift (rho/dt against eta/l0^2), 3 right-hand sides.
// The stencil is the 7-point one, or with `--stencil mps` the MPS Laplacian's: every lattice
// neighbour within re = `--re` spacings (3.1 by default, about 122 per row as in the engine's 3D
// PPE), weighted re/r - 1, the weights of the missing neighbours at the walls kept on the
// diagonal (Dirichlet).
// Usage: build/tests/bench_solver [--sizes 10000,100000,1000000] [--threads 1,2]
//                                 [--kinds eigen_cg,cg,amg] [--shift 0.5] [--repeat 2]
//                                 [--stencil 7|mps] [--re 3.1]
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

// The MPS Laplacian on an n^3 lattice (spacing 1), rows scaled by 1 / (sum of the weights) so
// that the diagonal is 1 + shift as for the 7-point stencil divided by 6.
SparseMatrix mps_laplacian_3d(int n, double shift, double re) {
  const long N = static_cast<long>(n) * n * n;
  struct Off { int di, dj, dk; double w; };
  std::vector<Off> offs;
  double wsum = 0;
  const int reach = static_cast<int>(std::floor(re));
  for (int di = -reach; di <= reach; ++di)
    for (int dj = -reach; dj <= reach; ++dj)
      for (int dk = -reach; dk <= reach; ++dk) {
        const double r = std::sqrt(double(di * di + dj * dj + dk * dk));
        if (r == 0 || r >= re) continue;
        offs.push_back({di, dj, dk, re / r - 1});
        wsum += re / r - 1;
      }
  SparseMatrix A(N, N);
  A.reserve(Eigen::VectorXi::Constant(N, static_cast<int>(offs.size()) + 1));
  auto id = [n](int i, int j, int k) { return (static_cast<long>(i) * n + j) * n + k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const long r = id(i, j, k);
        A.insert(r, r) = 1 + shift;
        for (const Off& o : offs) {
          const int a = i + o.di, b = j + o.dj, c = k + o.dk;
          if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n) continue;
          A.insert(r, id(a, b, c)) = -o.w / wsum;
        }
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
  double shift = 0.5, re = 3.1;
  int repeat = 2;
  std::string stencil = "7";
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--sizes") sizes = split(value);
    else if (key == "--threads") threads = split(value);
    else if (key == "--kinds") kinds = split(value);
    else if (key == "--shift") shift = std::stod(value);
    else if (key == "--repeat") repeat = std::stoi(value);
    else if (key == "--stencil" && (value == "7" || value == "mps")) stencil = value;
    else if (key == "--re") re = std::stod(value);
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
      const SparseMatrix A = stencil == "mps" ? mps_laplacian_3d(n, viscosity ? shift / 6 : 0.0, re)
                                              : laplacian_3d(n, viscosity ? shift : 0.0);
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
