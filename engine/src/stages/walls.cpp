// Stage: moving walls. Reads the clock and each wall's scripted motion; writes the walls' pose
// (displacement, velocity: state), their particles' position and velocity, and `active` (a wall
// particle inside its wall's hidden region takes no part in the step; a change of it invalidates
// the neighbour lists: a shown particle makes them be rebuilt, a hidden one is dropped from them).

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

void Scene::Impl::update_walls(double t_new, double dt) {
  for (auto& w : walls) {
    if (w.motion) {
      const Vec3 d = w.motion(t_new);
      if (!d.allFinite())
        throw ConfigError("moving_wall '" + w.def.name + "': motion gave a non-finite displacement at t = " +
                          std::to_string(t_new) + " s");
      w.velocity = dt > 0 ? Vec3((d - w.displacement) / dt) : Vec3::Zero();
      if (def.dim == 2) w.velocity.z() = 0;
      w.displacement = d;
      if (def.dim == 2) w.displacement.z() = 0;
    }
    const bool hide = (w.def.hidden_region.hi - w.def.hidden_region.lo).minCoeff() > 0;
    for (std::size_t k = 0; k < w.members.size(); ++k) {
      const auto i = w.members[k];
      p.velocity[i] = w.velocity;
      if (w.motion) p.position[i] = w.initial[k] + w.displacement;
      if (hide) {
        const Vec3& x = p.position[i];
        const Aabb& b = w.def.hidden_region;
        const std::uint8_t a = !((x.array() >= b.lo.array()).all() && (x.array() <= b.hi.array()).all());
        if (a && !p.active[i]) lists_valid = false;  // shown: the lists must be searched anew
        if (!a && p.active[i]) lists_hidden = true;  // hidden: dropped from the lists
        p.active[i] = a;
      }
    }
  }
}

}  // namespace scc
