// Round bars met through their geometry (docs/method.md, "Bars"). Reads the walls' bar axes (their
// definition and pose), the fluid's position, velocity and viscosity; the viscous step takes the
// bar term of scc/mps/bar.hpp from add_bar_terms, the strain rate the bar's depths from bar_beta,
// and bar_guard (after the correction) writes position and velocity of fluid that came closer
// than R + 0.3 l0 to an axis.
#include <algorithm>
#include <cmath>

#include "scc/core/error.hpp"
#include "sim/scene_impl.hpp"

namespace scc {

// Builds bar_refs and the bar kernels from the walls' definitions (at initialize, also after a
// restart: the definitions are the script's).
void Scene::Impl::init_bars() {
  bar_refs.clear();
  bar_kernels.clear();
  wall_bar_term.assign(walls.size(), 0);
  const double l0 = def.spacing;
  const double re = def.re_laplacian * l0;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const WallDef& wd = walls[k].def;
    if (wd.bars.empty()) continue;
    // In 2D a bar has the bar term only if it crosses the plane (a disc): its ends differ in z only.
    bool term = true;
    if (def.dim == 2)
      for (const auto& b : wd.bars) {
        const Vec3 e = b.b - b.a;
        if (std::abs(e.x()) > 1e-12 * e.norm() || std::abs(e.y()) > 1e-12 * e.norm()) term = false;
      }
    if (!term) continue;
    wall_bar_term[k] = 1;
    for (const auto& b : wd.bars) {
      BarRef r;
      r.wall = static_cast<int>(k);
      r.a = b.a;
      r.e = b.b - b.a;
      r.length = r.e.norm();
      r.e /= r.length;
      r.radius = b.radius;
      r.viscous = wd.slip == WallSlip::no_slip;
      int found = -1;  // one kernel per distinct radius (the scene has one dim)
      for (std::size_t q = 0; q < bar_kernels.size(); ++q)
        if (bar_kernels[q].radius() == b.radius) found = static_cast<int>(q);
      if (found < 0) {
        bar_kernels.emplace_back(def.dim, b.radius, l0, re, def.re_density * l0);
        found = static_cast<int>(bar_kernels.size()) - 1;
      }
      r.kernel = found;
      bar_refs.push_back(r);
    }
  }
  if (bar_refs.empty()) wall_bar_term.clear();  // no bars: bar_particle() is false without a lookup
}

Scene::Impl::AxisPoint Scene::Impl::axis_point(const BarRef& b, const Vec3& x) const {
  AxisPoint q;
  const Vec3 v = domain.delta(b.a + walls[b.wall].displacement, x);
  q.t = v.dot(b.e);
  q.radial = v - q.t * b.e;
  q.rho = q.radial.norm();
  q.inside = def.dim == 2 || (q.t >= 0 && q.t <= b.length);
  return q;
}

double Scene::Impl::axial_share(const BarRef& b, const AxisPoint& q) const {
  if (def.dim == 2) return 1.0;  // a disc: the bar crosses the plane
  // Share of the kernel's extent along the axis, at distance rho, that lies over the segment:
  // phi(tau) = int_{-Z}^{min(tau, Z)} w dz / int_{-Z}^{Z} w dz, w = re / sqrt(rho^2 + z^2) - 1,
  // Z = sqrt(re^2 - rho^2), with tau the distance inside past each end; share = phi(t) + phi(len - t) - 1.
  const double re = def.re_laplacian * def.spacing;
  const double rc = std::max(q.rho, b.radius + 0.25 * def.spacing);
  auto phi = [&](double tau) {
    if (rc >= re) return tau >= 0 ? 1.0 : 0.0;
    const double Z = std::sqrt(re * re - rc * rc);
    auto F = [&](double z) { return re * std::asinh(z / rc) - z; };
    return (F(std::clamp(tau, -Z, Z)) - F(-Z)) / (F(Z) - F(-Z));
  };
  return std::max(0.0, phi(q.t) + phi(b.length - q.t) - 1.0);
}

void Scene::Impl::add_bar_terms(std::size_t i, double& diag, Vec3& rhs) const {
  for (const auto& b : bar_refs) {
    if (!b.viscous || walls[b.wall].removed) continue;
    const mps::BarKernel& k = bar_kernels[b.kernel];
    const AxisPoint q = axis_point(b, p.position[i]);
    if (q.rho >= k.reach()) continue;
    const double along = axial_share(b, q);
    if (along <= 0) continue;
    const double a = wall_viscosity[i] * k.kappa(q.rho) * along;  // viscous step: EPs take their mortar's
    diag += a;
    rhs += a * walls[b.wall].velocity;
  }
}

void Scene::Impl::add_bar_density(const Vec3& x, double& nd, double& count) const {
  for (const auto& b : bar_refs) {
    if (walls[b.wall].removed) continue;
    const mps::BarKernel& k = bar_kernels[b.kernel];
    const AxisPoint q = axis_point(b, x);
    if (q.rho >= k.hole_reach()) continue;
    const double along = axial_share(b, q);
    if (along <= 0) continue;
    nd += along * k.hole_density(q.rho);
    count += along * k.hole_count(q.rho);
  }
}

double Scene::Impl::bar_beta(std::size_t i, std::size_t j) const {
  const int w = p.wall[j];
  const BarRef* best = nullptr;
  double rho_j = 0;
  for (const auto& b : bar_refs) {
    if (b.wall != w) continue;
    const double r = axis_point(b, p.position[j]).rho;
    if (!best || r < rho_j) best = &b, rho_j = r;
  }
  if (!best) return 1.0;
  const double rho_i = axis_point(*best, p.position[i]).rho;
  return 1.0 + std::max(best->radius - rho_j, 0.0) / std::max(rho_i - best->radius, 0.25 * def.spacing);
}

// Fluid within R + 0.3 l0 of a bar's axis (projecting onto the segment) is put back to R + 0.3 l0,
// radially, and loses its velocity into the bar: the bar blocks the space of its cylinder
// whatever the spacing (its particles, on the axis or on rings of radius R - l0/2, leave gaps
// the collision guard does not close). 0.3 l0 as for the surface of a lattice wall (step 10).
int Scene::Impl::bar_guard() {
  if (bar_refs.empty()) return 0;
  const double h_min = 0.3 * def.spacing;
  const long n = static_cast<long>(p.size());
  int count = 0;
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : count)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    for (const auto& b : bar_refs) {
      if (walls[b.wall].removed) continue;
      const AxisPoint q = axis_point(b, p.position[i]);
      const double r_min = b.radius + h_min;
      if (!q.inside || q.rho >= r_min) continue;
      // The outward direction: from the axis to the particle (a particle on the axis: any normal).
      Vec3 out = q.radial;
      if (q.rho > 1e-12 * def.spacing) {
        out /= q.rho;
      } else {
        out = b.e.unitOrthogonal();
        if (def.dim == 2) out = Vec3(1, 0, 0);
      }
      p.position[i] += (r_min - q.rho) * out;
      const double vn = (p.velocity[i] - walls[b.wall].velocity).dot(out);
      if (vn < 0) p.velocity[i] -= vn * out;
      ++count;
    }
  }
  return count;
}

}  // namespace scc
