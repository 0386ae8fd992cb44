// Stage: pressure correction. Reads r_star, u_star, pressure and the predictor's gradient; writes
// velocity and position (state).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

// u = u* - (dt / rho_i) grad p; r = r* + dt (u - u*). The gradient (docs/method.md, step 9):
// where particle i is not next to the free surface and its neighbourhood is well spread, the
// first-order consistent gradient G = M^-1 (d/n0) sum (p_j - p_i) r_ij w_ij / r_ij^2, with the
// moment matrix M = (d/n0) sum r_ij r_ij^T w_ij / r_ij^2 (exact for any linear field, so the
// hydrostatic pressure exerts no force on a disordered particle arrangement), plus, if `repulsive`,
// the anti-clustering term -q (d/n0) sum r_ij w_ij / r_ij^2 with q = min_j (p_j - p_i - G.r_ij) <= 0,
// the largest drop of the pressure below its linear fit (zero for a linear field). Elsewhere the
// MPS gradient with p_hat_i = min of the neighbourhood pressure (repulsive) or p_i.
Vec3 Scene::Impl::pressure_gradient(std::size_t i, const std::vector<Vec3>& pos, const std::vector<double>& pr,
                                     bool repulsive) const {
  const double re = def.re_density * def.spacing;
  const double c = def.dim / lc.n0_density;
  // Not the particles of bars met through their geometry: they are out of the PPE (one-sided
  // gradient at the bar, whose surface is impermeable).
  auto take = [&](std::int32_t j) { return p.kind[j] != ParticleKind::dummy && p.active[j] && !bar_particle(j); };
  bool near_surface = p.surface[i] != 0;
  mps::MomentMatrix m;
  Vec3 b = Vec3::Zero(), s = Vec3::Zero();
  double pmin = pr[i];
  // The pairs that count (r_ij and p_j), for the anti-clustering term's second look at them: it
  // had computed every distance and weight of the near list once more.
  static thread_local std::vector<std::pair<Vec3, double>> taken;
  taken.clear();
  for (auto j : nbr.near(i)) {
    if (!take(j)) continue;
    const Vec3 r = domain.delta(pos[i], pos[j]);
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w == 0) continue;
    if (repulsive) taken.emplace_back(r, pr[j]);
    near_surface = near_surface || (p.kind[j] == ParticleKind::fluid && p.surface[j]);
    m.add(r, w / d2);
    b += (w / d2) * (pr[j] - pr[i]) * r;
    s += (w / d2) * r;
    pmin = std::min(pmin, pr[j]);
  }
  const Mat3 M = m.normalised(lc.n0_density, def.dim);
  if (!near_surface && std::abs(M.determinant()) > mps::well_spread_pressure) {
    Vec3 G = M.inverse() * (c * b);
    if (def.dim == 2) G.z() = 0;
    if (!repulsive) return G;
    double q = 0;
    for (const auto& [r, pj] : taken) q = std::min(q, pj - pr[i] - G.dot(r));
    Vec3 g = G - q * c * s;
    if (def.dim == 2) g.z() = 0;
    return g;
  }
  const double phat = repulsive ? pmin : pr[i];
  return c * (b + (pr[i] - phat) * s);
}

void Scene::Impl::correct(double dt) {
  const long n = static_cast<long>(p.size());
  const bool incremental = !grad_old.empty();
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    // Members of a rigid body need no anti-clustering term: they cannot cluster.
    Vec3 g = pressure_gradient(i, p.r_star, p.pressure, p.body[i] < 0);
    // Pressure predictor: u* already holds -(dt/rho) grad p^n; replace it by the new gradient.
    if (incremental) g -= grad_old[i];
    Vec3 u = p.u_star[i] - (dt / p.density[i]) * g;
    if (def.dim == 2) u.z() = 0;
    p.velocity[i] = u;
    p.position[i] = p.r_star[i] + dt * (u - p.u_star[i]);
    domain.wrap(p.position[i]);
  }
}

}  // namespace scc
