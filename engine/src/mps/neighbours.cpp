#include "scc/mps/neighbours.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "scc/core/error.hpp"

namespace scc::mps {

namespace {
// std::merge without a branch on the comparison (the two runs interleave at random, so that branch
// mispredicts about every second element: half of the build's time in perf before).
void merge_branchless(const std::int32_t* a, const std::int32_t* ae, const std::int32_t* b, const std::int32_t* be,
                      std::int32_t* out) {
  while (a < ae && b < be) {
    const std::int32_t x = *a, y = *b;
    const bool take_b = y < x;
    *out++ = take_b ? y : x;
    a += !take_b;
    b += take_b;
  }
  while (a < ae) *out++ = *a++;
  while (b < be) *out++ = *b++;
}

// Sorts v by merging its ascending runs pairwise (natural merge sort), or by insertion when it is
// nearly sorted. A tile's candidates come
// cell by cell, each cell's in index order, so they are a series of ascending runs: this costs
// n log(runs), where std::sort's final insertion pass moved entries one slot at a time (a quarter
// of the build in perf; the 10 mm L-box's build 1.24 times faster on 1 thread with this).
void sort_runs(std::vector<std::int32_t>& v, std::vector<std::int32_t>& scratch, std::vector<std::size_t>& runs) {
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
      const std::int32_t x = v[k];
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
      merge_branchless(v.data() + a, v.data() + b, v.data() + b, v.data() + c, scratch.data() + a);
      runs[out++] = a;
      if (r + 2 >= runs.size()) break;
    }
    runs[out++] = n;
    runs.resize(out);
    v.swap(scratch);
  }
}
}  // namespace

// The cell grid of a build: cells of half the radius, so that the candidate cells of a tile (the
// build's 2 x 2 x 2 cells, below) follow the sphere around it more closely than cells of the
// radius would. Along a periodic axis it spans the period;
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
  constexpr int T = kTile;
  const double r2 = radius * radius;
  const bool periodic_any = domain.any_periodic();
  // Tiles of T x T x T cells. The particles of one tile share one candidate set: every target in
  // the cells within the radius of the tile's box, gathered once and sorted by index once, so that
  // each particle's list comes out of one pass over it already in order, instead of each particle
  // sorting its own candidates, which come cell by cell (some 60 runs to merge per particle in 3D):
  // the 3D build 2-3.5 times faster on 1 thread (docs/benchmarks.md, session 24).
  int tdims[3];
  for (int k = 0; k < 3; ++k) tdims[k] = (dims[k] + T - 1) / T;
  const long ntile = long(tdims[0]) * tdims[1] * tdims[2];
  // The cells of axis k that a tile starting at cell a reaches, with the gap (squared distance) of
  // each to the tile's box; along a periodic axis gap 0, the whole axis if the range would wrap
  // onto itself.
  struct Span {
    int n = 0;
    int cell[2 * reach + T + 1];
    double gap2[2 * reach + T + 1];
  };
  auto span_of = [&](int k, int a) {
    Span s;
    if (domain.periodic[k]) {
      if (dims[k] < 2 * reach + T) {
        for (int c = 0; c < dims[k]; ++c) s.cell[s.n] = c, s.gap2[s.n++] = 0.0;
      } else {
        for (int c = a - reach; c <= a + T - 1 + reach; ++c)
          s.cell[s.n] = (c % dims[k] + dims[k]) % dims[k], s.gap2[s.n++] = 0.0;
      }
      return s;
    }
    for (int c = std::max(a - reach, 0); c <= std::min(a + T - 1 + reach, dims[k] - 1); ++c) {
      // Cells apart by m whole cells from the tile's box; the gap shortened by a billionth of a
      // cell (more than any rounding of the cell assignment).
      const int m = std::max({0, c - (a + T), a - (c + 1)});
      const double g = std::max(0.0, (m - 1e-9) * cell[k]);
      s.cell[s.n] = c;
      s.gap2[s.n++] = g * g;
    }
    return s;
  };
  // Each thread takes tiles a few at a time (below) and appends their particles' lists to its
  // own buffer, which then holds them (start and count per particle, and the buffer's number in
  // owner_; no copy into one array: that copy doubled the lists' memory, about 600 bytes per
  // particle in 3D). A second pass, if asked, gives lists to the `second` particles that turned
  // up in a first-pass list, the same way.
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
  std::vector<std::int32_t> tile_start(ntile + 1), members;
  std::vector<long> busy;
  auto pass = [&](const std::uint8_t* mask) {
    // The masked particles by tile, in index order within a tile.
    auto tile_of = [&](std::size_t i) {
      return (long(grid.coord(pos[i], 2) / T) * tdims[1] + grid.coord(pos[i], 1) / T) * tdims[0] +
             grid.coord(pos[i], 0) / T;
    };
    std::fill(tile_start.begin(), tile_start.end(), 0);
    std::vector<std::int32_t> tile_of_i(n, -1);
    for (std::size_t i = 0; i < n; ++i)
      if (mask[i]) {
        const long t = tile_of(i);
        tile_of_i[i] = static_cast<std::int32_t>(t);
        ++tile_start[t + 1];
      }
    for (long t = 0; t < ntile; ++t) tile_start[t + 1] += tile_start[t];
    const std::int32_t total = tile_start[ntile];
    members.assign(total, 0);
    {
      std::vector<std::int32_t> fill(tile_start.begin(), tile_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        if (tile_of_i[i] >= 0) members[fill[tile_of_i[i]]++] = static_cast<std::int32_t>(i);
    }
    // The tiles that hold a list to build, handed out a few at a time: tiles differ in cost
    // (candidates per member: a wall tile beside the dummy layers has more), and blocks of equal
    // member counts left one thread waiting. Which thread builds a list decides only where it is
    // stored, not what it holds.
    busy.clear();
    for (long t = 0; t < ntile; ++t)
      if (tile_start[t] != tile_start[t + 1]) busy.push_back(t);
    const long nbusy = static_cast<long>(busy.size());
#pragma omp parallel num_threads(nthreads)
    {
      int th = 0;
#ifdef _OPENMP
      th = omp_get_thread_num();
#endif
      auto& b = buf[th];
      std::vector<std::int32_t> cj, scratch, out, out_near;  // cj: the tile's candidates
      std::vector<std::size_t> runs;
      std::vector<double> cx, cy, cz;
      std::vector<double> dist2;
#pragma omp for schedule(dynamic, 8)
      for (long q = 0; q < nbusy; ++q) {
        const long t = busy[q];
        const int tc[3] = {int(t % tdims[0]) * T, int((t / tdims[0]) % tdims[1]) * T, int(t / (long(tdims[0]) * tdims[1])) * T};
        const Span sx = span_of(0, tc[0]), sy = span_of(1, tc[1]), sz = span_of(2, tc[2]);
        cj.clear();
        for (int a = 0; a < sz.n; ++a) {
          for (int c = 0; c < sy.n; ++c) {
            const double gzy = sz.gap2[a] + sy.gap2[c];
            if (gzy >= r2) continue;
            const long row = (long(sz.cell[a]) * dims[1] + sy.cell[c]) * dims[0];
            if (!domain.periodic[0]) {
              // The cells of this row within reach are a run (the gap grows away from the tile):
              // their particles lie contiguous in sorted_.
              int xa = 0, xb = sx.n - 1;
              while (xa <= xb && gzy + sx.gap2[xa] >= r2) ++xa;
              while (xb >= xa && gzy + sx.gap2[xb] >= r2) --xb;
              if (xa > xb) continue;
              for (std::int32_t s = cell_start_[row + sx.cell[xa]]; s < cell_start_[row + sx.cell[xb] + 1]; ++s)
                cj.push_back(sorted_[s]);
              continue;
            }
            for (int e = 0; e < sx.n; ++e)
              for (std::int32_t s = cell_start_[row + sx.cell[e]]; s < cell_start_[row + sx.cell[e] + 1]; ++s)
                cj.push_back(sorted_[s]);
          }
        }
        // Sorted lists: CSR matrices need sorted columns; sums do not depend on the cell layout.
        sort_runs(cj, scratch, runs);
        const std::size_t m = cj.size();
        cx.resize(m);
        cy.resize(m);
        cz.resize(m);
        out.resize(m);
        out_near.resize(m);
        dist2.resize(m);
        for (std::size_t k = 0; k < m; ++k) {
          const Vec3& q = pos[cj[k]];
          cx[k] = q[0];
          cy[k] = q[1];
          cz[k] = q[2];
        }
        for (std::int32_t s = tile_start[t]; s < tile_start[t + 1]; ++s) {
          const std::size_t i = static_cast<std::size_t>(members[s]);
          const Vec3& p = pos[i];
          owner_[i] = static_cast<std::uint8_t>(th);
          // The distances in one loop the compiler vectorises; then every candidate is written
          // and the write kept where it is within the radius (no branch: a fifth of the candidates
          // are taken, a branch on it mispredicts).
          if (!periodic_any) {
            const double px = p[0], py = p[1], pz = p[2];
            for (std::size_t k = 0; k < m; ++k) {
              const double dx = cx[k] - px, dy = cy[k] - py, dz = cz[k] - pz;
              dist2[k] = dx * dx + dy * dy + dz * dz;
            }
          } else {
            for (std::size_t k = 0; k < m; ++k) dist2[k] = domain.delta(p, Vec3(cx[k], cy[k], cz[k])).squaredNorm();
          }
          std::size_t c = 0, cn = 0;
          for (std::size_t k = 0; k < m; ++k) {
            const std::int32_t j = cj[k];
            out[c] = j;
            c += dist2[k] < r2;
          }
          if (with_near)
            for (std::size_t k = 0; k < m; ++k) {
              out_near[cn] = cj[k];
              cn += dist2[k] < near2;
            }
          // i itself (a target) is in both at distance 0.
          auto drop_self = [&](std::vector<std::int32_t>& v, std::size_t& len) {
            auto it = std::lower_bound(v.begin(), v.begin() + len, static_cast<std::int32_t>(i));
            if (it != v.begin() + len && *it == static_cast<std::int32_t>(i)) {
              std::copy(it + 1, v.begin() + len, it);
              --len;
            }
          };
          drop_self(out, c);
          start[i] = static_cast<std::int64_t>(b.size());
          count[i] = static_cast<std::int64_t>(c);
          b.insert(b.end(), out.begin(), out.begin() + c);
          if (with_near) {
            drop_self(out_near, cn);
            auto& nb = near_buf_[th];
            near_start_[i] = static_cast<std::int64_t>(nb.size());
            near_count_[i] = static_cast<std::int64_t>(cn);
            nb.insert(nb.end(), out_near.begin(), out_near.begin() + cn);
          }
        }
      }
    }
  };
  for (auto& b : buf) b.clear();
  pass(query.data());
  if (!second.empty()) {
    // On all threads (a pass over every first-pass pair); the flags are set by relaxed atomic
    // stores of the same value.
    std::vector<std::uint8_t> more(n, 0);
    const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 256) num_threads(nthreads)
    for (long i = 0; i < nl; ++i)
      if (query[i])
        for (const std::int32_t j : of(i))
          if (second[j] && !query[j]) std::atomic_ref<std::uint8_t>(more[j]).store(1, std::memory_order_relaxed);
    pass(more.data());
  }
  pairs_ = 0;
  for (std::size_t i = 0; i < n; ++i) pairs_ += static_cast<std::size_t>(count[i]);
}

void NeighbourList::drop_targets(std::span<const std::uint8_t> drop) {
  const long n = static_cast<long>(count_.size());
  ++generation_;
  std::size_t pairs = 0;
  // Each list on its own (a pass over every pair, run while the L-box gate lifts).
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
  for (long i = 0; i < n; ++i) {
    std::int32_t* list = buf_[owner_[i]].data() + start_[i];
    std::int64_t out = 0;
    for (std::int64_t k = 0; k < count_[i]; ++k)
      if (!drop[list[k]]) list[out++] = list[k];
    count_[i] = out;
    pairs += static_cast<std::size_t>(out);
    if (!near_buf_.empty()) {
      std::int32_t* nl = near_buf_[owner_[i]].data() + near_start_[i];
      std::int64_t nout = 0;
      for (std::int64_t k = 0; k < near_count_[i]; ++k)
        if (!drop[nl[k]]) nl[nout++] = nl[k];
      near_count_[i] = nout;
    }
  }
  pairs_ = pairs;
}

}  // namespace scc::mps
