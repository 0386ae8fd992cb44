// CSR assembly shared by the implicit viscosity and the PPE.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

const RowCaps& Scene::Impl::row_caps() {
  const std::size_t n = p.size();
  if (caps.generation == nbr.generation() && caps.size == n) return caps;
  caps.fluid.assign(n, 0);
  caps.ppe.assign(n, 0);
  const long nl = static_cast<long>(n);
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < nl; ++i) {
    std::int32_t f = 0, q = 0;
    for (auto j : nbr.of(i)) {
      f += p.kind[j] == ParticleKind::fluid;
      q += p.kind[j] != ParticleKind::dummy && !bar_particle(j);
    }
    caps.fluid[i] = f;
    caps.ppe[i] = q;
  }
  caps.generation = nbr.generation();
  caps.size = n;
  return caps;
}

// Sizes sys.A for the unknowns sys.rows with room for cap[i] + 1 entries in the row of particle
// i, and cuts the rows into one run per thread. The matrix's arrays keep their capacity from step
// to step (a fresh 50 MB allocation per step cost a page fault per 4 kB).
void Scene::Impl::begin_rows(LinearSystem& sys, const std::vector<std::int32_t>& cap, int rhs) const {
  const long m = static_cast<long>(sys.rows.size());
  sys.A.resize(static_cast<int>(m), static_cast<int>(m));
  const int chunks = std::max(1, static_cast<int>(std::min<long>(omp_get_max_threads(), m)));
  sys.chunks = chunks;
  sys.chunk_row.resize(chunks + 1);
  sys.chunk_base.resize(chunks + 1);
  sys.chunk_end.resize(chunks);
  long room = 0;
  for (int c = 0; c < chunks; ++c) {
    const long r0 = m * c / chunks, r1 = m * (c + 1) / chunks;
    sys.chunk_row[c] = r0;
    sys.chunk_base[c] = static_cast<int>(room);
    for (long r = r0; r < r1; ++r) room += cap[sys.rows[r]] + 1;
  }
  sys.chunk_row[chunks] = m;
  sys.chunk_base[chunks] = static_cast<int>(room);
  if (room > std::numeric_limits<int>::max())
    throw NumericalError("assembly: more than 2^31 matrix entries");
  sys.A.data().resize(room, 0.1);  // a tenth more room: no reallocation as the lists grow a little
  if (sys.B.rows() != m || sys.B.cols() != rhs) {
    sys.B.resize(m, rhs);
    sys.X.resize(m, rhs);
  }
}

// Moves the runs of rows together (in order: each run moves down, to the end of the one before)
// and sets the matrix's size to its entries.
void Scene::Impl::end_rows(LinearSystem& sys) const {
  const long m = static_cast<long>(sys.rows.size());
  int* outer = sys.A.outerIndexPtr();
  int* inner = sys.A.innerIndexPtr();
  double* val = sys.A.valuePtr();
  int end = sys.chunks > 0 ? sys.chunk_end[0] : 0;
  for (int c = 1; c < sys.chunks; ++c) {
    const int from = sys.chunk_base[c], count = sys.chunk_end[c] - from, shift = from - end;
    if (shift > 0) {
      std::memmove(inner + end, inner + from, sizeof(int) * static_cast<std::size_t>(count));
      std::memmove(val + end, val + from, sizeof(double) * static_cast<std::size_t>(count));
      for (long r = sys.chunk_row[c]; r < sys.chunk_row[c + 1]; ++r) outer[r] -= shift;
    }
    end += count;
  }
  outer[m] = end;
  sys.A.data().resize(end);  // no reallocation: smaller than the room
}

std::vector<int> Scene::Impl::coarse_cells(const std::vector<std::int32_t>& rows) const {
  std::vector<int> cell;
  if (def.coarse_cell <= 0 || static_cast<long>(rows.size()) < def.coarse_rows) return cell;
  // About rows / H^3 cells of edge H l0 (a particle per l0^3): H grows with the system so that
  // they stay about coarse_max (at 1M rows cells of 4 l0 gave 15,600 cells, whose sparse Cholesky
  // took 4 s a solve, more than the iterations saved).
  const double edge = std::max(def.coarse_cell, std::cbrt(static_cast<double>(rows.size()) / def.coarse_max));
  const double h = edge * def.spacing;
  cell.resize(rows.size());
  std::unordered_map<std::int64_t, int> id;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    // A rigid cluster's members in one cell, that of its centre: a cell boundary through a
    // cluster would split rows coupled rigid_viscosity_factor times more stiffly than the rest
    // (the viscous step), so that every coarse vector differing between the two cells shears it.
    const std::int32_t b = p.body[rows[r]];
    const Vec3& x = def.coarse_bodies && b >= 0 ? bodies[static_cast<std::size_t>(b)].centre : p.position[rows[r]];
    // 21 bits an axis: 2 million cells along each, far beyond any scene.
    std::int64_t key = 0;
    for (int k = 0; k < 3; ++k)
      key = (key << 21) | (static_cast<std::int64_t>(std::floor(x[k] / h)) & ((std::int64_t(1) << 21) - 1));
    cell[r] = id.emplace(key, static_cast<int>(id.size())).first->second;  // a new cell takes the next number
  }
  return cell;
}

}  // namespace scc
