// Probes over the fluid particles: free-surface height, box statistics, energy, flow front.
#include <cmath>
#include <limits>

#include "scc/core/error.hpp"
#include "scene_impl.hpp"

namespace scc {

double Scene::surface_height(const Vec3& where, double radius) const {
  const Impl& s = *impl_;
  if (!(radius > 0)) throw ConfigError(expected("surface_height: radius", "> 0", radius));
  const int up = s.def.dim - 1;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (s.p.kind[i] != ParticleKind::fluid) continue;
    Vec3 d = s.domain.delta(where, s.p.position[i]);
    d[up] = 0;
    if (s.def.dim == 2) d.z() = 0;
    if (d.norm() <= radius) best = std::max(best, s.p.position[i][up]);
  }
  return std::isfinite(best) ? best + 0.5 * s.def.spacing : NAN;
}

Scene::BoxStats Scene::box_stats(const Aabb& box, const std::string& field, int material) const {
  const Impl& s = *impl_;
  const Particles& p = s.p;
  const FieldReader value(p, field, "box_stats: field");
  BoxStats st;
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    if (material >= 0 && p.material[i] != material) continue;
    const Vec3& x = p.position[i];
    if ((x.array() < box.lo.array()).any() || (x.array() > box.hi.array()).any()) continue;
    ++st.count;
    sum += value(i);
  }
  st.mean = st.count ? sum / double(st.count) : NAN;
  return st;
}

double Scene::kinetic_energy() const {
  const Impl& s = *impl_;
  double ke = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (s.p.kind[i] == ParticleKind::fluid) ke += 0.5 * s.p.density[i] * s.p.velocity[i].squaredNorm();
  return ke * std::pow(s.def.spacing, s.def.dim);
}

double Scene::flow_front(int axis, int sign) const {
  const Impl& s = *impl_;
  if (axis < 0 || axis >= s.def.dim) throw ConfigError(expected("flow_front: axis", "0..dim-1", axis));
  if (sign != 1 && sign != -1) throw ConfigError(expected("flow_front: sign", "+1 or -1", sign));
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (s.p.kind[i] == ParticleKind::fluid) best = std::max(best, sign * s.p.position[i][axis]);
  return std::isfinite(best) ? sign * (best + 0.5 * s.def.spacing) : NAN;
}

}  // namespace scc
