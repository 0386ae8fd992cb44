// Preconditioned conjugate gradients (Hestenes and Stiefel 1952; the preconditioned form as in
// Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., Algorithm 9.1), several right-hand
// sides per pass over the matrix. See pcg.hpp for the layout and the determinism rule.
#include "pcg.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "scc/core/error.hpp"

namespace scc::solver::detail {
namespace {

constexpr int kMaxWidth = 8;        // columns per pass; more right-hand sides are solved in groups
constexpr long kRowsPerBlock = 4096;  // below this a block costs more in start-up than it saves
// Above kRowsPerBlock rows: blocks of this many rows, at least kMinBlocks and at most kMaxBlocks,
// whatever the thread count (so 1 and N threads sum the same partials in the same order); with
// several blocks per thread the threads stay balanced (1 block more at most).
constexpr long kRowsPerFixedBlock = 1024;
constexpr long kMinBlocks = 4, kMaxBlocks = 256;

// Calls f with the column count as a compile-time constant for the usual widths (1 pressure,
// 3 viscosity, 2 once one viscosity component has converged), as a plain int otherwise.
template <class F>
void with_width(int k, F&& f) {
  switch (k) {
    case 1: f(std::integral_constant<int, 1>{}); break;
    case 2: f(std::integral_constant<int, 2>{}); break;
    case 3: f(std::integral_constant<int, 3>{}); break;
    default: f(k);
  }
}

// Partial sums of up to 2 * kMaxWidth values per block, added up in block order.
class Partials {
 public:
  explicit Partials(int blocks) : count_(blocks), v_(static_cast<std::size_t>(blocks) * kStride, 0.0) {}
  double* at(int block) { return &v_[static_cast<std::size_t>(block) * kStride]; }
  void sum(int m, double* out) const {
    for (int j = 0; j < m; ++j) out[j] = 0;
    for (int b = 0; b < count_; ++b)
      for (int j = 0; j < m; ++j) out[j] += v_[static_cast<std::size_t>(b) * kStride + j];
  }

 private:
  static constexpr int kStride = 2 * kMaxWidth;  // 128 bytes: blocks never share a cache line
  int count_;
  std::vector<double> v_;
};

// y_c = (A x_c)_i for the k interleaved columns of x, each summed in four lanes: entries
// e = 0, 1, 2, 3 mod 4 of the row, added at the end as (l0 + l1) + (l2 + l3). With one chain of
// additions per column the PPE's product waited on each gathered load (a row of 123 entries took
// about 1.5 cycles an entry on 1 thread, and 2 threads ran only 1.2 times as fast as 1); four
// chains overlap them (the 30k PPE 1.2x faster on 2 threads, docs/benchmarks.md). Every width
// sums in the same order, so k columns at once still give the bits of one at a time.
// W: the width as a compile-time constant (the lanes then live in registers) or kMaxWidth for
// a width known only at run time.
template <int W>
[[gnu::always_inline]] inline void row_lanes(const CsrView& A, long i, const double* x, int k, double* y) {
  double l[4][W] = {};
  int e = A.outer[i];
  const int end = A.outer[i + 1];
  for (; e + 3 < end; e += 4)
    for (int m = 0; m < 4; ++m) {
      const double a = A.values[e + m];
      const double* xj = x + static_cast<long>(A.inner[e + m]) * k;
      for (int c = 0; c < k; ++c) l[m][c] += a * xj[c];
    }
  // The last 0-3 entries into lanes 0, 1, 2 (fixed indices: a lane picked at run time would
  // keep the lanes in memory instead of registers).
  auto tail = [&](double* lane) {
    const double a = A.values[e];
    const double* xj = x + static_cast<long>(A.inner[e]) * k;
    for (int c = 0; c < k; ++c) lane[c] += a * xj[c];
    ++e;
  };
  if (e < end) tail(l[0]);
  if (e < end) tail(l[1]);
  if (e < end) tail(l[2]);
  for (int c = 0; c < k; ++c) y[c] += (l[0][c] + l[1][c]) + (l[2][c] + l[3][c]);
}

template <class K>
[[gnu::always_inline]] inline void row_product(const CsrView& A, long i, const double* x, K kk, double* y) {
  if constexpr (std::is_same_v<K, int>) row_lanes<kMaxWidth>(A, i, x, kk, y);
  else row_lanes<K::value>(A, i, x, K::value, y);
}

// q = A p and pq_c = p_c . q_c.
template <class K>
void spmv_dot(const CsrView& A, const Blocks& bl, const double* p, double* q, K kk, Partials& part, double* pq) {
  const int k = kk;
  bl.run([&](long r0, long r1, int b) {
    double acc[kMaxWidth] = {};
    for (long i = r0; i < r1; ++i) {
      double y[kMaxWidth] = {};
      row_product(A, i, p, kk, y);
      for (int c = 0; c < k; ++c) {
        q[i * k + c] = y[c];
        acc[c] += p[i * k + c] * y[c];
      }
    }
    std::copy(acc, acc + k, part.at(b));
  });
  part.sum(k, pq);
}

// r = b - A x (b the columns `cols` of B) and rr_c = r_c . r_c.
template <class K>
void residual(const CsrView& A, const Blocks& bl, const Eigen::MatrixXd& B, const int* cols, const double* x,
              double* r, K kk, Partials& part, double* rr) {
  const int k = kk;
  bl.run([&](long r0, long r1, int b) {
    double acc[kMaxWidth] = {};
    for (long i = r0; i < r1; ++i) {
      double y[kMaxWidth] = {};
      row_product(A, i, x, kk, y);
      for (int c = 0; c < k; ++c) {
        const double v = B(i, cols[c]) - y[c];
        r[i * k + c] = v;
        acc[c] += v * v;
      }
    }
    std::copy(acc, acc + k, part.at(b));
  });
  part.sum(k, rr);
}

// x += alpha p, r -= alpha q, rr_c = r_c . r_c and, with a diagonal preconditioner d,
// rz_c = r_c . (d r_c).
template <class K>
void update(const Blocks& bl, const double* alpha, const double* p, const double* q, double* x, double* r,
            const double* d, K kk, Partials& part, double* rr, double* rz) {
  const int k = kk;
  bl.run([&](long r0, long r1, int b) {
    double acc[2 * kMaxWidth] = {};
    for (long i = r0; i < r1; ++i)
      for (int c = 0; c < k; ++c) {
        const long at = i * k + c;
        x[at] += alpha[c] * p[at];
        const double v = r[at] - alpha[c] * q[at];
        r[at] = v;
        acc[c] += v * v;
        if (d) acc[kMaxWidth + c] += v * d[i] * v;
      }
    double* out = part.at(b);
    std::copy(acc, acc + k, out);
    std::copy(acc + kMaxWidth, acc + kMaxWidth + k, out + kMaxWidth);
  });
  double sums[2 * kMaxWidth];
  part.sum(2 * kMaxWidth, sums);
  std::copy(sums, sums + k, rr);
  if (d) std::copy(sums + kMaxWidth, sums + kMaxWidth + k, rz);
}

// rz_c = r_c . z_c.
template <class K>
void dot(const Blocks& bl, const double* r, const double* z, K kk, Partials& part, double* rz) {
  const int k = kk;
  bl.run([&](long r0, long r1, int b) {
    double acc[kMaxWidth] = {};
    for (long i = r0; i < r1; ++i)
      for (int c = 0; c < k; ++c) acc[c] += r[i * k + c] * z[i * k + c];
    std::copy(acc, acc + k, part.at(b));
  });
  part.sum(k, rz);
}

// p = z + beta p, z = d r when the preconditioner is the diagonal d (then z is not stored).
template <class K>
void direction(const Blocks& bl, const double* beta, const double* z, const double* r, const double* d, double* p,
               K kk) {
  const int k = kk;
  bl.run([&](long r0, long r1, int) {
    for (long i = r0; i < r1; ++i)
      for (int c = 0; c < k; ++c) {
        const long at = i * k + c;
        p[at] = (d ? d[i] * r[at] : z[at]) + beta[c] * p[at];
      }
  });
}

// Keeps the columns keep[0..m) of an interleaved n x k array (in place through a scratch array).
void pack(const Blocks& bl, std::vector<double>& v, std::vector<double>& scratch, int k, const int* keep, int m) {
  bl.run([&](long r0, long r1, int) {
    for (long i = r0; i < r1; ++i)
      for (int j = 0; j < m; ++j) scratch[i * m + j] = v[i * k + keep[j]];
  });
  v.swap(scratch);
}

// Squared norms of the columns of B.
std::vector<double> column_norms2(const Blocks& bl, const Eigen::MatrixXd& B) {
  std::vector<double> out(B.cols(), 0.0);
  for (Eigen::Index c0 = 0; c0 < B.cols(); c0 += kMaxWidth) {
    const int m = static_cast<int>(std::min<Eigen::Index>(kMaxWidth, B.cols() - c0));
    Partials part(bl.count());
    bl.run([&](long r0, long r1, int b) {
      double acc[kMaxWidth] = {};
      for (int c = 0; c < m; ++c)
        for (long i = r0; i < r1; ++i) acc[c] += B(i, c0 + c) * B(i, c0 + c);
      std::copy(acc, acc + m, part.at(b));
    });
    part.sum(m, out.data() + c0);
  }
  return out;
}

// The largest relative residual of the unconverged columns at iterations 0, 1, 2, 4, 8, ...: a
// failed solve names them, so its message shows whether it stalled, diverged or was only slow.
using History = std::vector<std::pair<int, double>>;

[[noreturn]] void fail(const std::string& what, const std::string& label, const std::string& why, int iterations,
                       double residual, double tolerance, long n, const History& history = {}) {
  std::string h;
  for (const auto& [it, res] : history) h += (h.empty() ? "" : ", ") + std::to_string(it) + ": " + format_number(res);
  throw SolverError(what + " solve (" + label + "): " + why + " after " + std::to_string(iterations) +
                        " iterations, relative residual " + format_number(residual) + " (tolerance " +
                        format_number(tolerance) + ", " + std::to_string(n) + " unknowns" +
                        (h.empty() ? "" : "; residual at iteration " + h) + ")",
                    iterations, residual);
}

// One group of at most kMaxWidth columns, all with a non-zero rhs.
void solve_group(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, Preconditioner& M,
                 const Blocks& bl, std::vector<int> cols, std::vector<double> bb, double tolerance,
                 int max_iterations, const std::string& label, const std::string& what, PcgOutcome& out) {
  const long n = A.rows;
  int k = static_cast<int>(cols.size());
  const double* d = M.inverse_diagonal();
  std::vector<double> x(n * k), r(n * k), p(n * k), q(n * k), z(d ? 0 : n * k), scratch(n * k);
  for (long i = 0; i < n; ++i)
    for (int c = 0; c < k; ++c) x[i * k + c] = X(i, cols[c]);
  Partials part(bl.count());
  double rr[kMaxWidth] = {}, rz[kMaxWidth] = {}, rz_next[kMaxWidth] = {}, pq[kMaxWidth] = {}, alpha[kMaxWidth] = {},
         beta[kMaxWidth] = {};
  with_width(k, [&](auto kk) { residual(A, bl, B, cols.data(), x.data(), r.data(), kk, part, rr); });

  int iterations = 0;
  History history;
  // Writes converged columns to X and packs them out; returns whether any column is left.
  auto retire = [&]() {
    if ((iterations & (iterations - 1)) == 0) {  // 0 and the powers of 2
      double worst = 0;
      for (int c = 0; c < k; ++c) worst = std::max(worst, std::sqrt(rr[c] / bb[c]));
      history.emplace_back(iterations, worst);
    }
    int keep[kMaxWidth], m = 0;
    for (int c = 0; c < k; ++c) {
      if (!std::isfinite(rr[c]))
        fail(what, label, "no convergence", iterations, std::sqrt(rr[c] / bb[c]), tolerance, n, history);
      if (rr[c] < tolerance * tolerance * bb[c]) {
        for (long i = 0; i < n; ++i) X(i, cols[c]) = x[i * k + c];
        out.iterations += iterations;
        out.residual = std::max(out.residual, std::sqrt(rr[c] / bb[c]));
      } else {
        keep[m++] = c;
      }
    }
    if (m == k) return true;
    for (auto* v : {&x, &r, &p}) pack(bl, *v, scratch, k, keep, m);
    for (int j = 0; j < m; ++j) {
      cols[j] = cols[keep[j]];
      bb[j] = bb[keep[j]];
      rr[j] = rr[keep[j]];
      rz[j] = rz[keep[j]];
      rz_next[j] = rz_next[keep[j]];
    }
    k = m;
    return k > 0;
  };
  // z = M^-1 r and rz = r . z (with a diagonal preconditioner, z stays implicit).
  auto precondition = [&](double* rz_out) {
    if (d) {
      bl.run([&](long r0, long r1, int b) {
        double acc[kMaxWidth] = {};
        for (long i = r0; i < r1; ++i)
          for (int c = 0; c < k; ++c) acc[c] += r[i * k + c] * d[i] * r[i * k + c];
        std::copy(acc, acc + k, part.at(b));
      });
      part.sum(k, rz_out);
      return;
    }
    M.apply(bl, r.data(), z.data(), k);
    with_width(k, [&](auto kk) { dot(bl, r.data(), z.data(), kk, part, rz_out); });
  };

  if (!retire()) return;
  precondition(rz);
  std::fill(beta, beta + k, 0.0);
  with_width(k, [&](auto kk) { direction(bl, beta, z.data(), r.data(), d, p.data(), kk); });
  for (;;) {
    if (iterations == max_iterations) {
      double worst = 0;
      for (int c = 0; c < k; ++c) worst = std::max(worst, std::sqrt(rr[c] / bb[c]));
      if (history.empty() || history.back().first != iterations) history.emplace_back(iterations, worst);
      fail(what, label, "no convergence", iterations, worst, tolerance, n, history);
    }
    ++iterations;
    with_width(k, [&](auto kk) { spmv_dot(A, bl, p.data(), q.data(), kk, part, pq); });
    for (int c = 0; c < k; ++c) {
      if (!(pq[c] > 0) || !std::isfinite(pq[c]))
        fail(what, label, "breakdown (matrix not positive definite?)", iterations, std::sqrt(rr[c] / bb[c]),
             tolerance, n, history);
      alpha[c] = rz[c] / pq[c];
    }
    with_width(k, [&](auto kk) {
      update(bl, alpha, p.data(), q.data(), x.data(), r.data(), d, kk, part, rr, rz_next);
    });
    if (!retire()) return;
    if (!d) precondition(rz_next);
    for (int c = 0; c < k; ++c) {
      beta[c] = rz_next[c] / rz[c];
      rz[c] = rz_next[c];
    }
    with_width(k, [&](auto kk) { direction(bl, beta, z.data(), r.data(), d, p.data(), kk); });
  }
}

}  // namespace

Blocks::Blocks(long rows) : rows_(rows), count_(1) {
  if (rows >= kRowsPerBlock) count_ = static_cast<int>(std::clamp(rows / kRowsPerFixedBlock, kMinBlocks, kMaxBlocks));
}

void Jacobi::setup(const CsrView& A, const Blocks& blocks) {
  inv_.assign(A.rows, 1.0);
  blocks.run([&](long r0, long r1, int) {
    for (long i = r0; i < r1; ++i) {
      // The engine's rows come with sorted columns: a binary search finds the diagonal (a scan
      // of the whole row was 3 % of the dam break's step). An entry of column i found is the
      // diagonal in any case; not found (a row not sorted, or no diagonal), the row is scanned.
      const int* first = A.inner + A.outer[i];
      const int* last = A.inner + A.outer[i + 1];
      const int* at = std::lower_bound(first, last, static_cast<int>(i));
      if (at != last && *at == i) {
        const double d = A.values[at - A.inner];
        if (d != 0) inv_[i] = 1.0 / d;
        continue;
      }
      for (int e = A.outer[i]; e < A.outer[i + 1]; ++e)
        if (A.inner[e] == i && A.values[e] != 0) inv_[i] = 1.0 / A.values[e];
    }
  });
}

void Jacobi::apply(const Blocks& blocks, const double* r, double* z, int k) {
  blocks.run([&](long r0, long r1, int) {
    for (long i = r0; i < r1; ++i)
      for (int c = 0; c < k; ++c) z[i * k + c] = inv_[i] * r[i * k + c];
  });
}

void BlockJacobi::setup(const CsrView& A, const Blocks& blocks, const std::vector<int>& group) {
  const long n = A.rows;
  if (static_cast<long>(group.size()) != n)
    throw SolverError("block Jacobi: " + std::to_string(group.size()) + " group entries for " + std::to_string(n) +
                          " rows",
                      0, NAN);
  // Rows by group, groups in the order of their ids; groups of one row are plain Jacobi rows.
  std::vector<std::pair<int, int>> keyed;
  for (long i = 0; i < n; ++i)
    if (group[i] >= 0) keyed.emplace_back(group[i], static_cast<int>(i));
  std::sort(keyed.begin(), keyed.end());
  members_.clear();
  start_.assign(1, 0);
  std::vector<int> single;
  for (std::size_t a = 0; a < keyed.size();) {
    std::size_t b = a;
    while (b < keyed.size() && keyed[b].first == keyed[a].first) ++b;
    if (b - a >= 2) {
      for (std::size_t c = a; c < b; ++c) members_.push_back(keyed[c].second);
      start_.push_back(static_cast<int>(members_.size()));
    } else {
      single.push_back(keyed[a].second);
    }
    a = b;
  }
  const int ng = groups();
  std::vector<int> local(n, -1), owner(n, -1);
  offset_.assign(ng + 1, 0);
  for (int g = 0; g < ng; ++g) {
    const long k = start_[g + 1] - start_[g];
    offset_[g + 1] = offset_[g] + k * k;
    for (int m = start_[g]; m < start_[g + 1]; ++m) {
      local[members_[m]] = m - start_[g];
      owner[members_[m]] = g;
    }
  }
  dense_.assign(offset_[ng], 0.0);
  diagonal_.setup(A, blocks);  // every row; apply() overwrites the grouped rows
  bool failed = false;
#pragma omp parallel for schedule(dynamic, 64) reduction(|| : failed)
  for (int g = 0; g < ng; ++g) {
    const int k = start_[g + 1] - start_[g];
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(k, k);
    for (int a = 0; a < k; ++a) {
      const int i = members_[start_[g] + a];
      for (int e = A.outer[i]; e < A.outer[i + 1]; ++e)
        if (owner[A.inner[e]] == g) D(a, local[A.inner[e]]) = A.values[e];
    }
    Eigen::LLT<Eigen::MatrixXd> llt(D);
    if (llt.info() != Eigen::Success) {
      failed = true;
      continue;
    }
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(&dense_[offset_[g]], k, k) =
        llt.solve(Eigen::MatrixXd::Identity(k, k));
  }
  if (failed) throw SolverError("block Jacobi: a diagonal block is not positive definite", 0, NAN);
}

void BlockJacobi::apply(const Blocks& blocks, const double* r, double* z, int k) {
  diagonal_.apply(blocks, r, z, k);
  const int ng = groups();
#pragma omp parallel for schedule(dynamic, 64)
  for (int g = 0; g < ng; ++g) {
    const int m = start_[g + 1] - start_[g];
    const int* rows = &members_[start_[g]];
    const double* inv = &dense_[offset_[g]];
    for (int a = 0; a < m; ++a)
      for (int c = 0; c < k; ++c) {
        double v = 0;
        for (int b = 0; b < m; ++b) v += inv[a * m + b] * r[static_cast<long>(rows[b]) * k + c];
        z[static_cast<long>(rows[a]) * k + c] = v;
      }
  }
}

PcgOutcome pcg(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, Preconditioner& M,
               const Blocks& blocks, double tolerance, int max_iterations, const std::string& label,
               const std::string& what) {
  if (X.rows() != B.rows() || X.cols() != B.cols()) X = Eigen::MatrixXd::Zero(B.rows(), B.cols());
  PcgOutcome out;
  const std::vector<double> bb = column_norms2(blocks, B);
  std::vector<int> cols;
  std::vector<double> norms;
  auto flush = [&]() {
    if (cols.empty()) return;
    solve_group(A, B, X, M, blocks, cols, norms, tolerance, max_iterations, label, what, out);
    cols.clear();
    norms.clear();
  };
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    if (bb[c] == 0) {
      X.col(c).setZero();
      continue;
    }
    ++out.columns;
    cols.push_back(static_cast<int>(c));
    norms.push_back(bb[c]);
    if (static_cast<int>(cols.size()) == kMaxWidth) flush();
  }
  flush();
  return out;
}

}  // namespace scc::solver::detail
