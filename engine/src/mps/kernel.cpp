#include "scc/mps/kernel.hpp"

#include <algorithm>

namespace scc::mps {

LatticeConstants ideal_lattice(int dim, double l0, double re_density, double re_laplacian) {
  LatticeConstants c;
  const double re_max = std::max(re_density, re_laplacian);
  const int m = static_cast<int>(std::ceil(re_max / l0)) + 1;
  const int mz = dim == 3 ? m : 0;
  double sum_w_l = 0, sum_r2w_l = 0;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -mz; k <= mz; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double r = l0 * std::sqrt(double(i * i + j * j + k * k));
        const double wd = weight(r, re_density);
        c.n0_density += wd;
        if (wd > 0) ++c.count0;
        const double wl = weight(r, re_laplacian);
        sum_w_l += wl;
        sum_r2w_l += r * r * wl;
      }
  c.n0_laplacian = sum_w_l;
  c.lambda = sum_r2w_l / sum_w_l;
  return c;
}

}  // namespace scc::mps
