// Stage: neighbour lists (Verlet lists with a skin). Reads position, kind and active; writes the
// neighbour list and x_list (scratch).
//
// The lists hold every pair within re_max + skin (re_max = the larger of the two radii) at the
// positions x_list of their build. While no particle has moved more than skin/2 since, every pair
// within re_max at the present positions is still in them (two particles close in by at most
// skin). The step also uses the predicted positions r* = x + dt u*, so the test adds the motion
// expected within the step, dt |u|max (old velocities): the lists are rebuilt when
// 2 (max |x - x_list| + dt |u|max) > skin, when a wall particle was shown, or when the particles
// were added, removed or reordered; a wall particle hidden in its slot (the lifting L-box gate) is
// only dropped from the lists. Every operator tests the distance of each pair
// itself, so a longer list changes no result, only the cost; with skin = 0 (rebuilt every step
// at the step's start) pairs that come within re during the step are missed at r*.
#include <omp.h>

#include <algorithm>

#include "sim/scene_impl.hpp"

namespace scc {

bool Scene::Impl::update_neighbours(double step_motion) {
  const long n = static_cast<long>(p.size());
  const double skin = def.neighbour_skin * def.spacing;
  if (lists_valid && static_cast<long>(p.x_list.size()) == n) {
    double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (long i = 0; i < n; ++i)
      if (p.active[i]) worst = std::max(worst, domain.delta(p.x_list[i], p.position[i]).squaredNorm());
    if (2.0 * (std::sqrt(worst) + step_motion) <= skin) {
      if (lists_hidden) {
        std::vector<std::uint8_t> hidden(n);
        for (long i = 0; i < n; ++i) hidden[i] = !p.active[i];
        nbr.drop_targets(hidden);
        lists_hidden = false;
      }
      return false;
    }
  }
  build_lists(p.position);
  p.x_list = p.position;
  return true;
}

// Fluid particles get neighbour lists; wall particles only when fluid is within reach of them
// (walls far from the concrete take no part in the step). Hidden wall particles are left out.
void Scene::Impl::build_lists(const std::vector<Vec3>& at) {
  const std::size_t n = p.size();
  std::vector<std::uint8_t> query(n), target(n), walls_near(n);
  for (std::size_t i = 0; i < n; ++i) {
    target[i] = p.active[i];
    query[i] = p.active[i] && p.kind[i] == ParticleKind::fluid;
    walls_near[i] = p.active[i] && p.kind[i] == ParticleKind::wall;
  }
  const double skin = def.neighbour_skin * def.spacing;
  const double radius = std::max(def.re_laplacian, def.re_density) * def.spacing + skin;
  // The near sub-lists serve the operators of radius re_density and the wall tests (1.5 l0): the
  // gradient, the strain rate, the number density and the guards scan a third of the pairs.
  const double near = std::max(def.re_density, 1.5) * def.spacing + skin;
  nbr.build(at, query, target, radius, domain, walls_near, near);
  lists_valid = true;
  lists_hidden = false;
}

}  // namespace scc
