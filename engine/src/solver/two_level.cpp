// Two-level preconditioner: the balancing (BNN) form of deflation with a piecewise-constant
// coarse space (Mandel 1993, "Balancing domain decomposition", Commun. Numer. Meth. Eng. 9;
// Nicolaides 1987, SIAM J. Numer. Anal. 24, for the coarse space of subdomain indicators; the
// form and its name as in Tang, Nabben, Vuik and Erlangga 2009, "Comparison of two-level
// preconditioners derived from deflation, domain decomposition and multigrid methods",
// J. Sci. Comput. 39, Table 2):
//
//   (TL1)  E = Z^T A Z                 the coarse matrix (m x m, Z: n x m, Z_ia = 1 if row i is in cell a)
//   (TL2)  Q = Z E^-1 Z^T,  P = I - A Q
//   (TL3)  M_BNN^-1 = P^T M^-1 P + Q   (M: the one-level preconditioner, Jacobi or block Jacobi)
//
// M_BNN^-1 is symmetric positive definite for an SPD A and a Z of full rank, so the plain PCG
// iteration takes it as any other preconditioner. Why: Jacobi-CG's iterations grow with the
// number of rows across the domain (the slowest modes are smooth over the whole concrete body);
// the coarse space takes the smooth part of the error out, cell by cell, and a viscosity that
// jumps by 1e3 between cells (pre-yield against yielded concrete) is what subdomain deflation was
// made for (Vuik, Segal and Meijerink 1999, J. Comput. Phys. 152).
//
// One application to r (k columns): t = Z^T r, c = E^-1 t, u = r - (A Z) c, v = M^-1 u,
// s = (A Z)^T v, z = v + Z (c - E^-1 s): two coarse solves, one product with A Z and one with its
// transpose (both from A Z's rows, about 10 entries a row for cells of 4 l0), no product with A.
// Determinism: sums into the cells go by row blocks, added in block order, whatever the thread
// count; E is assembled and factorised serially (Eigen's simplicial Cholesky, AMD ordering).
#include <algorithm>
#include <string>

#include "pcg.hpp"
#include "scc/core/error.hpp"

namespace scc::solver::detail {

void TwoLevel::setup(const CsrView& A, const Blocks& blocks, const std::vector<int>& cell, Preconditioner& inner) {
  const long n = A.rows;
  if (static_cast<long>(cell.size()) != n)
    throw SolverError("two-level preconditioner: " + std::to_string(cell.size()) + " coarse cells given for " +
                          std::to_string(n) + " rows",
                      0, NAN);
  inner_ = &inner;
  cell_ = cell;
  m_ = 0;
  for (long i = 0; i < n; ++i) {
    if (cell[i] < 0) throw SolverError("two-level preconditioner: row " + std::to_string(i) + " has no coarse cell", 0, NAN);
    m_ = std::max(m_, cell[i] + 1);
  }
  // Rows of each cell, in row order (counting sort; only E's assembly below reads them):
  // cell_rows[cell_start[a] .. cell_start[a + 1]).
  std::vector<int> cell_start(m_ + 1, 0);
  for (long i = 0; i < n; ++i) ++cell_start[cell[i] + 1];
  for (int a = 0; a < m_; ++a) {
    if (cell_start[a + 1] == 0)
      throw SolverError("two-level preconditioner: coarse cell " + std::to_string(a) + " holds no row", 0, NAN);
    cell_start[a + 1] += cell_start[a];
  }
  std::vector<int> cell_rows(n, 0);
  {
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (long i = 0; i < n; ++i) cell_rows[fill[cell[i]]++] = static_cast<int>(i);
  }
  // A Z by rows: (A Z)_ib = sum of a_ij over the columns j in cell b, the cells of a row in the
  // order its columns first reach them. One pass into a buffer per row block (a marker per cell
  // finds a row's entry of cell b), then copied into place.
  az_start_.assign(n + 1, 0);
  std::vector<std::vector<std::pair<int, double>>> part(blocks.count());
  blocks.run([&](long r0, long r1, int blk) {
    auto& out = part[blk];
    out.clear();
    std::vector<int> at(m_, -1);
    for (long i = r0; i < r1; ++i) {
      const std::size_t first = out.size();
      // A run of columns in one cell (the cell of the entry before) skips the marker and adds in
      // a register: adding into out[] through memory made each entry wait for the one before
      // (the set-up took longer than the pressure's matrix products). Same additions, same order.
      int last = -1;
      std::size_t last_at = 0;
      double acc = 0;
      for (int e = A.outer[i]; e < A.outer[i + 1]; ++e) {
        const int b = cell[A.inner[e]];
        if (b != last) {
          if (last >= 0) out[last_at].second = acc;
          if (at[b] < 0) {
            at[b] = static_cast<int>(out.size());
            out.emplace_back(b, 0.0);
          }
          last = b;
          last_at = static_cast<std::size_t>(at[b]);
          acc = out[last_at].second;
        }
        acc += A.values[e];
      }
      if (last >= 0) out[last_at].second = acc;
      for (std::size_t q = first; q < out.size(); ++q) at[out[q].first] = -1;
      az_start_[i + 1] = static_cast<int>(out.size() - first);
    }
  });
  for (long i = 0; i < n; ++i) az_start_[i + 1] += az_start_[i];
  az_cell_.resize(az_start_[n]);
  az_val_.resize(az_start_[n]);
  blocks.run([&](long r0, long, int blk) {
    const auto& in = part[blk];
    for (std::size_t q = 0; q < in.size(); ++q) {
      az_cell_[az_start_[r0] + q] = in[q].first;
      az_val_[az_start_[r0] + q] = in[q].second;
    }
  });
  // (TL1) E_ab = sum over the rows i of cell a of (A Z)_ib, a column of E per cell a (E is
  // symmetric), accumulated in a dense row with a marker and stored with its entries sorted.
  Eigen::SparseMatrix<double> E(m_, m_);
  E.reserve(Eigen::VectorXi::Constant(m_, 32));
  {
    std::vector<double> acc(m_, 0.0);
    std::vector<int> touched;
    std::vector<char> seen(m_, 0);
    for (int a = 0; a < m_; ++a) {
      touched.clear();
      for (int q = cell_start[a]; q < cell_start[a + 1]; ++q) {
        const int i = cell_rows[q];
        for (int e = az_start_[i]; e < az_start_[i + 1]; ++e) {
          const int b2 = az_cell_[e];
          if (!seen[b2]) {
            seen[b2] = 1;
            touched.push_back(b2);
          }
          acc[b2] += az_val_[e];
        }
      }
      std::sort(touched.begin(), touched.end());
      for (const int b2 : touched) {
        E.insert(b2, a) = acc[b2];
        acc[b2] = 0;
        seen[b2] = 0;
      }
    }
  }
  E.makeCompressed();
  coarse_.compute(E);
  if (coarse_.info() != Eigen::Success)
    throw SolverError("two-level preconditioner: the coarse matrix (" + std::to_string(m_) +
                          " cells) is not positive definite",
                      0, NAN);
}

void TwoLevel::apply(const Blocks& blocks, const double* r, double* z, int k) {
  const long n = static_cast<long>(cell_.size());
  // Z^T x and (A Z)^T x, row by row: each row block sums into its own m x k partial, and the
  // partials are added in block order (the same sums on any thread count). By cells instead
  // (each cell gathering its rows) took 3 times as long: the rows of a cell lie apart in memory.
  const int nb = blocks.count();
  partial_.resize(static_cast<std::size_t>(nb) * m_ * k);
  auto to_cells = [&](const double* x, bool through_az, std::vector<double>& out) {
    blocks.run([&](long r0, long r1, int blk) {
      double* acc = &partial_[static_cast<std::size_t>(blk) * m_ * k];
      std::fill(acc, acc + static_cast<std::size_t>(m_) * k, 0.0);
      for (long i = r0; i < r1; ++i) {
        if (through_az) {
          for (int e = az_start_[i]; e < az_start_[i + 1]; ++e)
            for (int c = 0; c < k; ++c) acc[az_cell_[e] * k + c] += az_val_[e] * x[i * k + c];
        } else {
          for (int c = 0; c < k; ++c) acc[cell_[i] * k + c] += x[i * k + c];
        }
      }
    });
    out.assign(static_cast<std::size_t>(m_) * k, 0.0);
    for (int blk = 0; blk < nb; ++blk) {
      const double* acc = &partial_[static_cast<std::size_t>(blk) * m_ * k];
      for (std::size_t q = 0; q < out.size(); ++q) out[q] += acc[q];
    }
  };
  // E^-1 on the k columns at once, in place (x: m x k, row-major).
  auto coarse_solve = [&](std::vector<double>& x) {
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<RowMajor> X(x.data(), m_, k);
    const Eigen::MatrixXd Y = coarse_.solve(Eigen::MatrixXd(X));
    X = Y;
  };
  to_cells(r, false, t_);
  coarse_solve(t_);  // t_ = c = E^-1 Z^T r
  u_.resize(static_cast<std::size_t>(n) * k);
  blocks.run([&](long r0, long r1, int) {  // u = r - (A Z) c = P r
    for (long i = r0; i < r1; ++i)
      for (int c = 0; c < k; ++c) {
        double s = 0;
        for (int e = az_start_[i]; e < az_start_[i + 1]; ++e) s += az_val_[e] * t_[az_cell_[e] * k + c];
        u_[i * k + c] = r[i * k + c] - s;
      }
  });
  inner_->apply(blocks, u_.data(), z, k);  // z = v = M^-1 P r
  to_cells(z, true, s_);  // s = (A Z)^T v
  coarse_solve(s_);  // E^-1 (A Z)^T v
  blocks.run([&](long r0, long r1, int) {  // z = P^T v + Q r = v - Z E^-1 (A Z)^T v + Z c
    for (long i = r0; i < r1; ++i)
      for (int c = 0; c < k; ++c) z[i * k + c] += t_[cell_[i] * k + c] - s_[cell_[i] * k + c];
  });
}

}  // namespace scc::solver::detail
