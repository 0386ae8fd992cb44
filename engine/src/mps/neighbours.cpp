#include "scc/mps/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "scc/core/error.hpp"

namespace scc::mps {

namespace {
// Sorts v by merging its ascending runs pairwise (natural merge sort), or by insertion when it is
// nearly sorted. A particle's candidates come
// cell by cell, each cell's in index order, so a list is a series of ascending runs: this costs
// n log(runs), where std::sort's final insertion pass moved entries one slot at a time (a quarter
// of the build in perf; the 10 mm L-box's build 1.24 times faster on 1 thread with this).
void sort_runs(std::vector<std::uint64_t>& v, std::vector<std::uint64_t>& scratch, std::vector<std::size_t>& runs) {
  const std::size_t n = v.size();
  runs.clear();
  runs.push_back(0);
  for (std::size_t k = 1; k < n; ++k)
    if (v[k] < v[k - 1]) runs.push_back(k);
  runs.push_back(n);
  // Particles renumbered in cell order (NeighbourList::cell_order) give lists with a few entries
  // out of place, each by a few slots: an insertion pass costs those slots, a merge n log(runs).
  const std::size_t descents = runs.size() - 2;
  if (descents == 0) return;
  if (8 * descents <= n) {
    for (std::size_t k = 1; k < n; ++k) {
      const std::uint64_t x = v[k];
      std::size_t m = k;
      for (; m > 0 && v[m - 1] > x; --m) v[m] = v[m - 1];
      v[m] = x;
    }
    return;
  }
  scratch.resize(n);
  while (runs.size() > 2) {
    std::size_t out = 0;
    for (std::size_t r = 0; r + 1 < runs.size(); r += 2) {
      const std::size_t a = runs[r], b = runs[r + 1], c = r + 2 < runs.size() ? runs[r + 2] : b;
      std::merge(v.begin() + a, v.begin() + b, v.begin() + b, v.begin() + c, scratch.begin() + a);
      runs[out++] = a;
      if (r + 2 >= runs.size()) break;
    }
    runs[out++] = n;
    runs.resize(out);
    v.swap(scratch);
  }
}
}  // namespace

// The cell grid of a build: cells of half the radius (a 5 x 5 x 5 stencil tests about 40% fewer
// candidates than cells of the radius and 3 x 3 x 3). Along a periodic axis it spans the period;
// elsewhere the bounding box of the particles, its lower corner moved down to a multiple of the
// cell size, so that a cell's bounds do not move from one build to the next as the box changes:
// particles renumbered in cell order (cell_order) keep finding their candidates in ascending runs
// until they cross into other cells.
NeighbourList::Grid::Grid(std::span<const Vec3> pos, std::span<const std::uint8_t> query,
                          std::span<const std::uint8_t> target, double radius, const Domain& domain) {
  const std::size_t n = pos.size();
  Vec3 a = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 b = Vec3::Constant(-std::numeric_limits<double>::max());
  bool any = false;
  for (std::size_t i = 0; i < n; ++i)
    if (target[i] || (!query.empty() && query[i])) {
      a = a.cwiseMin(pos[i]);
      b = b.cwiseMax(pos[i]);
      any = true;
    }
  if (!any) a = b = Vec3::Zero();
  const double cell_size = radius / reach;
  for (int k = 0; k < 3; ++k) {
    if (domain.periodic[k]) {
      lo[k] = domain.lo[k];
      const double len = domain.hi[k] - domain.lo[k];
      dims[k] = std::max(1, static_cast<int>(std::floor(len / cell_size)));
      cell[k] = len / dims[k];
    } else {
      const double c = std::floor(a[k] / cell_size);
      // A box farther out than 2^50 cells (a particle thrown far away) keeps its own corner.
      lo[k] = std::abs(c) < 0x1p50 ? c * cell_size : a[k];
      const double span = (b[k] - lo[k]) / cell_size;
      dims[k] = span < 1e9 ? std::max(1, static_cast<int>(std::floor(span)) + 1) : 1'000'000'000;
      cell[k] = cell_size;
    }
  }
}

long NeighbourList::Grid::cells() const {
  const double total = double(dims[0]) * double(dims[1]) * double(dims[2]);
  if (total > 4e8)
    throw NumericalError("neighbour search: particles spread over " + std::to_string(static_cast<long long>(total)) +
                         " cells; a particle has probably left the formwork");
  return long(dims[0]) * dims[1] * dims[2];
}

// The renumbering key of each particle: group * cells + cell, the unplaced after every group's cells.
std::vector<long> NeighbourList::order_keys(std::span<const Vec3> pos, std::span<const std::uint8_t> group, double radius,
                                            const Domain& domain, long& last) {
  const std::size_t n = pos.size();
  std::vector<std::uint8_t> placed(n);
  int groups = 0;
  for (std::size_t i = 0; i < n; ++i) {
    placed[i] = group[i] != kUnplaced;
    if (placed[i]) groups = std::max(groups, group[i] + 1);
  }
  const Grid grid(pos, {}, placed, radius, domain);
  const long ncell = grid.cells();
  last = long(groups) * ncell;
  std::vector<long> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = placed[i] ? long(group[i]) * ncell + grid.id(pos[i]) : last;
  return key;
}

std::vector<std::int32_t> NeighbourList::cell_order(std::span<const Vec3> pos, std::span<const std::uint8_t> group,
                                                    double radius, const Domain& domain) {
  const std::size_t n = pos.size();
  long last = 0;
  const std::vector<long> key = order_keys(pos, group, radius, domain, last);
  std::vector<std::int32_t> start(last + 2, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) ++start[key[i] + 1];
  for (long c = 0; c <= last; ++c) start[c + 1] += start[c];
  for (std::size_t i = 0; i < n; ++i) order[start[key[i]]++] = static_cast<std::int32_t>(i);
  return order;
}

double NeighbourList::disorder(std::span<const Vec3> pos, std::span<const std::uint8_t> group, double radius,
                               const Domain& domain) {
  const std::size_t n = pos.size();
  if (n < 2) return 0.0;
  long last = 0;
  const std::vector<long> key = order_keys(pos, group, radius, domain, last);
  std::size_t descents = 0;
  for (std::size_t i = 1; i < n; ++i) descents += key[i] < key[i - 1];
  return double(descents) / double(n - 1);
}

void NeighbourList::build(std::span<const Vec3> pos, std::span<const std::uint8_t> query,
                          std::span<const std::uint8_t> target, double radius, const Domain& domain,
                          std::span<const std::uint8_t> second, double near_radius) {
  const std::size_t n = pos.size();
  ++generation_;
  count_.assign(n, 0);
  start_.assign(n, 0);
  owner_.assign(n, 0);
  pairs_ = 0;
  if (n == 0) return;

  const Grid grid(pos, query, target, radius, domain);
  const int* dims = grid.dims;
  const double* cell = grid.cell;
  const Vec3& lo = grid.lo;
  const long ncell = grid.cells();
  cell_of_.assign(n, -1);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (target[i]) {
      const long c = grid.id(pos[i]);
      cell_of_[i] = static_cast<std::int32_t>(c);
      ++cell_start_[c + 1];
    }
  for (long c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.assign(cell_start_[ncell], 0);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (cell_of_[i] >= 0) sorted_[fill[cell_of_[i]]++] = static_cast<std::int32_t>(i);
  }

  constexpr int reach = Grid::reach;
  const double r2 = radius * radius;
  // Visit the 125 (or fewer) cells around particle i; f(j, |r_ij|^2) for each target j within radius.
  auto visit = [&](std::size_t i, auto&& f) {
    const Vec3& p = pos[i];
    int c0[3];
    for (int k = 0; k < 3; ++k) c0[k] = static_cast<int>(std::floor((p[k] - lo[k]) / cell[k]));
    int range[3][2];
    for (int k = 0; k < 3; ++k) {
      range[k][0] = c0[k] - reach;
      range[k][1] = c0[k] + reach;
      if (domain.periodic[k] && dims[k] < 2 * reach + 1) { range[k][0] = 0; range[k][1] = dims[k] - 1; }
    }
    // Squared distance from p to cell cc along axis k, its box widened by a billionth of a cell
    // (more than any rounding of the cell assignment); 0 along periodic axes. A cell farther than
    // the radius holds no pair: at the stencil's corners and edges a third of the 125 cells.
    auto gap2 = [&](int k, int cc) {
      if (domain.periodic[k]) return 0.0;
      const double a = lo[k] + cc * cell[k] - 1e-9 * cell[k], b = lo[k] + (cc + 1) * cell[k] + 1e-9 * cell[k];
      const double g = std::max({0.0, a - p[k], p[k] - b});
      return g * g;
    };
    for (int cz = range[2][0]; cz <= range[2][1]; ++cz) {
      int z = cz;
      if (domain.periodic[2] && dims[2] >= 2 * reach + 1) z = (z % dims[2] + dims[2]) % dims[2];
      else if (z < 0 || z >= dims[2]) continue;
      const double gz = gap2(2, cz);
      if (gz >= r2) continue;
      for (int cy = range[1][0]; cy <= range[1][1]; ++cy) {
        int y = cy;
        if (domain.periodic[1] && dims[1] >= 2 * reach + 1) y = (y % dims[1] + dims[1]) % dims[1];
        else if (y < 0 || y >= dims[1]) continue;
        const double gzy = gz + gap2(1, cy);
        if (gzy >= r2) continue;
        const long row = (long(z) * dims[1] + y) * dims[0];
        if (!domain.periodic[0]) {
          // The cells of this row within reach are a run cx = xa .. xb (the gap grows away from
          // the particle's own cell), whose particles lie contiguous in sorted_: one loop over
          // them instead of one per cell (the same pairs in the same order, less loop overhead;
          // no gain was measurable on its own, docs/benchmarks.md session 13).
          int xa = std::max(range[0][0], 0), xb = std::min(range[0][1], dims[0] - 1);
          while (xa <= xb && gzy + gap2(0, xa) >= r2) ++xa;
          while (xb >= xa && gzy + gap2(0, xb) >= r2) --xb;
          if (xa > xb) continue;
          for (std::int32_t s = cell_start_[row + xa]; s < cell_start_[row + xb + 1]; ++s) {
            const std::int32_t j = sorted_[s];
            if (std::size_t(j) == i) continue;
            const double d2 = domain.delta(p, pos[j]).squaredNorm();
            if (d2 < r2) f(j, d2);
          }
          continue;
        }
        for (int cx = range[0][0]; cx <= range[0][1]; ++cx) {
          int x = cx;
          if (domain.periodic[0] && dims[0] >= 2 * reach + 1) x = (x % dims[0] + dims[0]) % dims[0];
          else if (x < 0 || x >= dims[0]) continue;
          if (gzy + gap2(0, cx) >= r2) continue;
          const long c = row + x;
          for (std::int32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
            const std::int32_t j = sorted_[s];
            if (std::size_t(j) == i) continue;
            const double d2 = domain.delta(p, pos[j]).squaredNorm();
            if (d2 < r2) f(j, d2);
          }
        }
      }
    }
  };

  // Each thread takes a contiguous block of particles and appends their lists to its own buffer,
  // which then holds them (start and count per particle, and the buffer's number in owner_; no
  // copy into one array: that copy doubled the lists' memory, about 600 bytes per particle in 3D).
  // The blocks are cut so that each holds the same number of lists to build, not of particles:
  // a scene's particles come in runs of one kind (the L-box: 35k wall particles, then 24k fluid),
  // and halves by index gave one thread every fluid list (the 10 mm L-box's build ran on one
  // core). A second pass, if asked, gives lists to the `second` particles that turned up in a
  // first-pass list, cut the same way.
  int nthreads = 1;
#ifdef _OPENMP
  nthreads = omp_get_max_threads();
#endif
  nthreads = std::clamp(nthreads, 1, 255);
  // Scratch kept between builds (a fresh allocation of this size is a page fault per 4 kB).
  auto& buf = buf_;
  buf.resize(nthreads);
  auto& count = count_;
  auto& start = start_;
  const bool with_near = near_radius > 0 && near_radius < radius;
  const double near2 = near_radius * near_radius;
  if (with_near) {
    near_buf_.resize(nthreads);
    for (auto& b : near_buf_) b.clear();
    near_count_.assign(n, 0);
    near_start_.assign(n, 0);
  } else {
    near_buf_.clear();
  }
  std::vector<std::size_t> cut(nthreads + 1, n);
  auto pass = [&](const std::uint8_t* mask) {
    // cut[t] .. cut[t + 1]: thread t's block, each with about the same number of masked particles.
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) total += mask[i] != 0;
    cut[0] = 0;
    std::size_t seen = 0;
    int t_next = 1;
    for (std::size_t i = 0; i < n && t_next < nthreads; ++i) {
      seen += mask[i] != 0;
      while (t_next < nthreads && seen * nthreads >= total * t_next) cut[t_next++] = i + 1;
    }
    for (; t_next <= nthreads; ++t_next) cut[t_next] = n;
#pragma omp parallel num_threads(nthreads)
    {
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      auto& b = buf[t];
      // With sub-lists a pair is found as the key 2 j + (within near_radius): sorted by j as the
      // indices are, and the distance is tested once (the sub-list had tested every pair again).
      std::vector<std::uint64_t> keys, scratch;
      std::vector<std::size_t> runs;
      for (std::size_t i = cut[t]; i < cut[t + 1]; ++i)
        if (mask[i]) {
          const std::size_t first = b.size();
          owner_[i] = static_cast<std::uint8_t>(t);
          if (with_near) {
            keys.clear();
            visit(i, [&](std::int32_t j, double d2) {
              keys.push_back(2 * static_cast<std::uint64_t>(j) + (d2 < near2 ? 1 : 0));
            });
            // Sorted lists: CSR matrices need sorted columns; sums do not depend on the cell layout.
            sort_runs(keys, scratch, runs);
            auto& nb = near_buf_[t];
            near_start_[i] = static_cast<std::int64_t>(nb.size());
            for (const std::uint64_t k : keys) {
              const auto j = static_cast<std::int32_t>(k >> 1);
              b.push_back(j);
              if (k & 1) nb.push_back(j);
            }
            near_count_[i] = static_cast<std::int64_t>(nb.size()) - near_start_[i];
          } else {
            visit(i, [&](std::int32_t j, double) { b.push_back(j); });
            std::sort(b.begin() + first, b.end());
          }
          start[i] = static_cast<std::int64_t>(first);
          count[i] = static_cast<std::int64_t>(b.size() - first);
        }
    }
  };
  for (auto& b : buf) b.clear();
  pass(query.data());
  if (!second.empty()) {
    std::vector<std::uint8_t> more(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (query[i])
        for (const std::int32_t j : of(i))
          if (second[j] && !query[j]) more[j] = 1;
    pass(more.data());
  }
  pairs_ = 0;
  for (std::size_t i = 0; i < n; ++i) pairs_ += static_cast<std::size_t>(count[i]);
}

void NeighbourList::drop_targets(std::span<const std::uint8_t> drop) {
  const std::size_t n = count_.size();
  ++generation_;
  pairs_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t* list = buf_[owner_[i]].data() + start_[i];
    std::int64_t out = 0;
    for (std::int64_t k = 0; k < count_[i]; ++k)
      if (!drop[list[k]]) list[out++] = list[k];
    count_[i] = out;
    pairs_ += static_cast<std::size_t>(out);
    if (!near_buf_.empty()) {
      std::int32_t* nl = near_buf_[owner_[i]].data() + near_start_[i];
      std::int64_t nout = 0;
      for (std::int64_t k = 0; k < near_count_[i]; ++k)
        if (!drop[nl[k]]) nl[nout++] = nl[k];
      near_count_[i] = nout;
    }
  }
}

}  // namespace scc::mps
