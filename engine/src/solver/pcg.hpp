#pragma once
// Preconditioned conjugate gradients over a CsrView for several right-hand sides at once
// (internal to the solver package).
//
// Layout: the k columns being solved are interleaved, entry (row i, column c) at [i * k + c], so
// one pass over the matrix serves every column (the matrix is 12 bytes per non-zero, a column of
// x 8 bytes per row: reading it once instead of k times is most of the gain for k = 3). Each
// column keeps its own CG scalars; a converged column is written to X and packed out, so the
// remaining ones do not pay for it. Rejected: one CG per column (k passes over the matrix) and a
// block CG with shared search spaces (different iterates from the single-rhs solve, and a small
// dense factorisation that can break down when columns become dependent).
//
// Determinism: rows are cut into a fixed number of static blocks set by the row count alone (not
// the thread count); every reduction sums per-block partials in block order, whichever thread ran
// a block. Any thread count, same bits (docs/reliability.md).
#include <algorithm>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <Eigen/SparseCholesky>

#include "scc/solver/linear_solver.hpp"

namespace scc::solver::detail {

// Static row blocks; run(f) calls f(begin, end, block) for every block, in parallel.
class Blocks {
 public:
  explicit Blocks(long rows);
  long rows() const { return rows_; }
  int count() const { return count_; }
  long begin(int b) const { return rows_ * b / count_; }
  template <class F>
  void run(F&& f) const;

 private:
  long rows_;
  int count_;
};

template <class F>
void Blocks::run(F&& f) const {
  // A block never depends on the thread that runs it: fewer threads than blocks just take turns.
#ifdef _OPENMP
#pragma omp parallel num_threads(std::min(count_, omp_get_max_threads()))
  {
    const int nth = omp_get_num_threads();
    for (int b = omp_get_thread_num(); b < count_; b += nth) f(begin(b), begin(b + 1), b);
  }
#else
  for (int b = 0; b < count_; ++b) f(begin(b), begin(b + 1), b);
#endif
}

// z = M^-1 r on k interleaved columns. A symmetric positive definite operator; its setup is the
// owner's business.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  // Non-null for a diagonal preconditioner: its inverse diagonal, which PCG fuses into its passes.
  virtual const double* inverse_diagonal() const { return nullptr; }
  virtual void apply(const Blocks& blocks, const double* r, double* z, int k) = 0;
};

class Jacobi final : public Preconditioner {
 public:
  void setup(const CsrView& A, const Blocks& blocks);
  const double* inverse_diagonal() const override { return inv_.data(); }
  void apply(const Blocks& blocks, const double* r, double* z, int k) override;

 private:
  std::vector<double> inv_;
};

// Jacobi with blocks: rows of one group (a rigid cluster's particles, whose couplings are far
// stiffer than the rest) are preconditioned by the exact inverse of their diagonal block, every
// other row by 1/a_ii. Symmetric positive definite (the blocks of an SPD matrix are SPD). With no
// group of two or more rows it is Jacobi.
class BlockJacobi final : public Preconditioner {
 public:
  // group[i]: the group of row i (any int >= 0), or < 0 for a row of its own.
  void setup(const CsrView& A, const Blocks& blocks, const std::vector<int>& group);
  void apply(const Blocks& blocks, const double* r, double* z, int k) override;
  int groups() const { return static_cast<int>(start_.size()) - 1; }

 private:
  Jacobi diagonal_;             // 1/a_ii for the rows outside groups
  std::vector<int> members_;    // rows of group g: members_[start_[g] .. start_[g + 1])
  std::vector<int> start_;
  std::vector<long> offset_;    // where group g's dense inverse (k x k, row-major) starts in dense_
  std::vector<double> dense_;
};

// The two-level (balancing) preconditioner of two_level.cpp: a coarse space of cells (cell[i]
// >= 0, ids 0 .. m-1, every cell holding a row) on top of a one-level preconditioner `inner`,
// which the caller sets up on the same matrix first and keeps alive.
class TwoLevel final : public Preconditioner {
 public:
  void setup(const CsrView& A, const Blocks& blocks, const std::vector<int>& cell, Preconditioner& inner);
  void apply(const Blocks& blocks, const double* r, double* z, int k) override;

 private:
  Preconditioner* inner_ = nullptr;
  int m_ = 0;
  std::vector<int> cell_;                    // row -> cell
  std::vector<int> az_start_, az_cell_;      // A Z by rows
  std::vector<double> az_val_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> coarse_;
  std::vector<double> t_, s_, u_, partial_;  // scratch of apply()
};

struct PcgOutcome {
  int iterations = 0;      // summed over the columns
  double residual = 0;     // largest relative residual
  int columns = 0;         // columns with a non-zero rhs
};

// label names the method in error messages ("cg", "amg").
PcgOutcome pcg(const CsrView& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& X, Preconditioner& M,
               const Blocks& blocks, double tolerance, int max_iterations, const std::string& label,
               const std::string& what);

}  // namespace scc::solver::detail
