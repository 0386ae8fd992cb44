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


// Sizes sys.A for the unknowns sys.rows and fills its row offsets: the diagonal plus one entry per
// unknown neighbour within re (weight > 0) at positions pos. The matrix's arrays keep their
// capacity from step to step (a fresh 50 MB allocation per step cost a page fault per 4 kB).
void Scene::Impl::begin_system(LinearSystem& sys, const std::vector<Vec3>& pos, double re, int rhs) const {
  const long m = static_cast<long>(sys.rows.size());
  sys.A.resize(static_cast<int>(m), static_cast<int>(m));
  int* outer = sys.A.outerIndexPtr();
  outer[0] = 0;
#pragma omp parallel for schedule(static)
  for (long r = 0; r < m; ++r) {
    const auto i = sys.rows[r];
    int cnt = 1;
    for (auto j : nbr.of(i))
      if (unknown[j] >= 0 && weight(domain.delta(pos[i], pos[j]).norm(), re) > 0) ++cnt;
    outer[r + 1] = cnt;
  }
  for (long r = 0; r < m; ++r) outer[r + 1] += outer[r];
  sys.A.data().resize(outer[m], 0.25);  // a quarter more room: no reallocation as the pattern grows
  if (sys.B.rows() != m || sys.B.cols() != rhs) {
    sys.B.resize(m, rhs);
    sys.X.resize(m, rhs);
  }
}

}  // namespace scc
