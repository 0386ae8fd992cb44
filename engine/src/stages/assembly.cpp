// CSR assembly shared by the implicit viscosity and the PPE.
#include <algorithm>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;
using stages::to_eigen;

namespace stages {
void to_eigen(std::size_t n, const std::vector<int>& outer, const std::vector<int>& inner,
              const std::vector<double>& val, solver::SparseMatrix& A) {
  A.resize(static_cast<int>(n), static_cast<int>(n));
  A.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A.innerIndexPtr());
  std::copy(val.begin(), val.end(), A.valuePtr());
}
}  // namespace stages

// Row offsets of a CSR matrix over the unknowns `rows`: the diagonal plus one entry per unknown
// neighbour within re (weights > 0) at positions pos.
std::vector<int> Scene::Impl::row_offsets(const std::vector<std::int32_t>& rows, const std::vector<Vec3>& pos,
                                          double re) const {
  const long m = static_cast<long>(rows.size());
  std::vector<int> outer(m + 1, 0);
#pragma omp parallel for schedule(static)
  for (long r = 0; r < m; ++r) {
    const auto i = rows[r];
    int cnt = 1;
    for (auto j : nbr.of(i))
      if (unknown[j] >= 0 && weight(domain.delta(pos[i], pos[j]).norm(), re) > 0) ++cnt;
    outer[r + 1] = cnt;
  }
  for (long r = 0; r < m; ++r) outer[r + 1] += outer[r];
  return outer;
}

}  // namespace scc
