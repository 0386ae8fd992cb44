// Stage: neighbour lists (Verlet lists with a skin). Reads position, velocity, kind and active;
// writes the neighbour list and x_list (scratch).
//
// The lists hold every pair within re_max + skin (re_max = the larger of the two radii) at the
// positions x_list of their build. While no particle has moved more than skin/2 since, every pair
// within re_max at the present positions is still in them (two particles close in by at most
// skin). The step also uses the predicted positions r* = x + dt u*, so the test adds the motion
// expected within the step, dt |u_i| (old velocities): with a_i = |x_i - x_list,i| + dt |u_i|, two
// particles have come at most a_i + a_j closer, so the lists are rebuilt when the two largest a_i
// add up to more than the skin (a fast particle alone, a splash or a falling drop, no longer sets
// the pace for all: 2 (max |x - x_list| + dt |u|max) before, which it never exceeds), when a wall
// particle was shown, or when the particles were added, removed or reordered; a wall particle
// hidden in its slot (the lifting L-box gate) is only dropped from the lists. Every operator tests
// the distance of each pair itself, so a longer list changes no result, only the cost; with
// skin = 0 (rebuilt every step at the step's start) pairs that come within re during the step are
// missed at r*.
#include <omp.h>

#include <algorithm>

#include "sim/scene_impl.hpp"

namespace scc {

bool Scene::Impl::lists_stale(double dt) const {
  const long n = static_cast<long>(p.size());
  if (!lists_valid || static_cast<long>(p.x_list.size()) != n) return true;
  // The two largest a_i, per thread and then merged: the same two values on any thread count.
  double first = 0, second = 0;
  auto keep = [](double a, double& t1, double& t2) {
    if (a > t1) {
      t2 = t1;
      t1 = a;
    } else if (a > t2) {
      t2 = a;
    }
  };
#pragma omp parallel
  {
    double t1 = 0, t2 = 0;
#pragma omp for schedule(static) nowait
    for (long i = 0; i < n; ++i)
      if (p.active[i]) keep(domain.delta(p.x_list[i], p.position[i]).norm() + dt * p.velocity[i].norm(), t1, t2);
#pragma omp critical(scc_lists_stale)
    {
      keep(t1, first, second);
      keep(t2, first, second);
    }
  }
  return first + second > def.neighbour_skin * def.spacing;
}

bool Scene::Impl::update_neighbours(double dt) {
  if (!lists_stale(dt)) {
    if (lists_hidden) {
      const std::size_t n = p.size();
      std::vector<std::uint8_t> hidden(n);
      for (std::size_t i = 0; i < n; ++i) hidden[i] = !p.active[i];
      nbr.drop_targets(hidden);
      lists_hidden = false;
    }
    return false;
  }
  build_lists(p.position);
  p.x_list = p.position;
  return true;
}

double Scene::Impl::list_radius() const {
  return (std::max(def.re_laplacian, def.re_density) + def.neighbour_skin) * def.spacing;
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
  const double radius = list_radius();
  // The near sub-lists serve the operators of radius re_density and the wall tests (1.5 l0): the
  // gradient, the strain rate, the number density and the guards scan a third of the pairs.
  const double near = std::max(def.re_density, 1.5) * def.spacing + skin;
  nbr.build(at, query, target, radius, domain, walls_near, near);
  lists_valid = true;
  lists_hidden = false;
}

// Between steps (outside the step's transaction, so a rejected step never sees two orders), at a
// step whose lists are to be rebuilt anyway, once more than reorder_threshold of the particles
// are out of order (Scene::step): the particles are renumbered in the cell order of the neighbour
// grid (mps::NeighbourList::cell_order): the active boundary particles cell by cell (z-major),
// then the fluid cell by cell, then the hidden ones in their order. Neighbours then sit near each
// other in memory, a particle's candidates come in a few ascending runs, which the build's sort
// has little to do with until the particles cross into other cells, and a list still reads its
// walls before its fluid, as the scenes build them (walls first). Every per-particle field moves
// with its particle (the registry's permute); the walls' and the bodies' members follow; a
// particle keeps its id. The order depends on positions and indices alone (not on the threads),
// and a checkpoint holds it, so a restart gives the bits of the uninterrupted run.
std::vector<std::uint8_t> Scene::Impl::order_groups() const {
  const std::size_t n = p.size();
  std::vector<std::uint8_t> group(n);
  for (std::size_t i = 0; i < n; ++i)
    group[i] = !p.active[i] ? mps::NeighbourList::kUnplaced : p.kind[i] == ParticleKind::fluid ? 1 : 0;
  return group;
}

double Scene::Impl::disorder() const {
  return mps::NeighbourList::disorder(p.position, order_groups(), list_radius(), domain);
}

void Scene::Impl::reorder_particles() {
  const std::size_t n = p.size();
  const auto order = mps::NeighbourList::cell_order(p.position, order_groups(), list_radius(), domain);
  std::vector<std::int32_t> map(n);
  bool same = true;
  for (std::size_t k = 0; k < n; ++k) {
    map[order[k]] = static_cast<std::int32_t>(k);
    same = same && order[k] == static_cast<std::int32_t>(k);
  }
  if (same) return;
  p.permute(order);
  renumber_members(map);
  // The step's build (the lists are invalid now), in the new order.
}

}  // namespace scc
