// Stage: guards and checks. The collision guard (reads and writes the given positions and
// velocities), the wall-surface guard (position, velocity) and the end-of-step check (reads the
// state; throws NumericalError, which rejects the step).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

// Pairs closer than collision_distance * l0 that still approach each other exchange momentum
// (restitution e), min(1, dt / guard_time) of it per step; boundary particles act as infinitely
// heavy. Each particle computes its own
// change from the old velocities, so the result does not depend on the loop order.
int Scene::Impl::collision_guard(double dt, std::vector<Vec3>& pos, std::vector<Vec3>& vel) {
  const double dc = def.collision_distance * def.spacing;
  if (dc <= 0) return 0;
  const double e = def.collision_restitution;
  const double share_of_step = guard_fraction(dt);
  const long n = static_cast<long>(p.size());
  std::vector<Vec3>& du = guard_du;
  du.assign(p.size(), Vec3::Zero());
  // The guard reaches dc, or collision_distance times a wall's contact distance: within the near
  // sub-lists' reach (max(re_density, 1.5) l0) their pairs are all the pairs that can act, a third
  // of the full lists in 3D.
  double reach = dc;
  for (const auto& w : walls)
    if (w.def.contact > 0) reach = std::max(reach, def.collision_distance * w.def.contact);
  const bool near = reach <= std::max(def.re_density, 1.5) * def.spacing;
  int count = 0;
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : count)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    for (auto j : near ? nbr.near(i) : nbr.of(i)) {
      const Vec3 r = domain.delta(pos[i], pos[j]);
      const double d = r.norm();
      double dcj = dc;
      if (p.kind[j] != ParticleKind::fluid && walls[p.wall[j]].def.contact > 0)
        dcj = def.collision_distance * walls[p.wall[j]].def.contact;
      if (d >= dcj || d == 0) continue;
      const Vec3 en = r / d;
      const Vec3 uj = p.kind[j] == ParticleKind::fluid ? vel[j] : p.velocity[j];
      const double vn = (vel[i] - uj).dot(en);
      if (vn <= 0) continue;
      double share = 1.0;
      if (p.kind[j] == ParticleKind::fluid) {
        share = p.density[j] / (p.density[i] + p.density[j]);
        if (j > i) ++count;
      } else {
        ++count;
      }
      // Per unit time (guard_time), except for a pair that would close to half the guard distance
      // within one step at its approach speed: that one gets the full impulse at any dt (the
      // per-unit-time share cannot stop it in time; the stability table's courant_1.0_eta_1000
      // blew up in its retries without this). Both particles of a pair see the same d and vn.
      const double f = d - vn * dt < 0.5 * dcj ? 1.0 : share_of_step;
      du[i] -= f * (1.0 + e) * share * vn * en;
    }
  }
  if (count == 0) return 0;
  for (long i = 0; i < n; ++i)
    if (p.kind[i] == ParticleKind::fluid && du[i].squaredNorm() > 0) {
      vel[i] += du[i];
      pos[i] += dt * du[i];
    }
  return count;
}

// Fluid that came closer than 0.3 l0 to a fixed wall surface (through a gap between wall particles) is
// put back there and loses the velocity component into the wall. The wall surface lies l0/2 in
// front of the first-layer particles, along their normals. The wall particle that decides is the
// nearest one whose patch of surface (the l0 x l0 square it stands for) the particle lies over or
// under: its offset across the normal is at most l0/2 per axis, at most 0.5 sqrt(dim - 1) l0 in
// all. At an edge or corner the nearest particle of the other face would otherwise "see" a particle
// that is only beside its face as far behind it, and throw it through the corner (seen at the
// L-box passage: fluid just under the wall above the gate put back into the vertical room by up to
// 1.2 l0).
// The surface guard's test for one fluid particle: the nearest particle jw of a fixed wall with
// the guard on, within 1.5 l0, whose patch the particle is over; and how far the particle must move
// along that wall particle's normal to be h_min = 0.3 l0 off the wall surface. Returns 0 (and
// jw = -1) when no push is due.
double Scene::Impl::wall_push(std::size_t i, std::int32_t& jw) const {
  const double l0 = def.spacing;
  const double h_min = 0.3 * l0;
  const double patch2 = 0.25 * (def.dim - 1) * l0 * l0 * (1 + 1e-9);
  jw = -1;
  double best = 1.5 * l0;
  for (auto j : nbr.near(i)) {
    if (p.kind[j] != ParticleKind::wall) continue;
    const WallState& w = walls[p.wall[j]];
    // Moving walls are left out: the edge of a lifting gate pushed fluid into the floor.
    if (!w.def.surface_guard || w.motion) continue;
    const Vec3 d = domain.delta(p.position[j], p.position[i]);
    const double dist = d.norm();
    if (dist >= best) continue;
    const Vec3 across = d - d.dot(p.normal[j]) * p.normal[j];
    if (across.squaredNorm() > patch2) continue;  // beside this particle's patch, not over it
    best = dist;
    jw = j;
  }
  if (jw < 0) return 0;
  const double h = domain.delta(p.position[jw], p.position[i]).dot(p.normal[jw]) - 0.5 * l0;
  // Behind the plane of the wall particles themselves (h < -l0/2) the particle is not at the
  // surface but in or over the wall: on the rim of an open tank it sits over the top row, whose
  // patch covers it, and the push along the side face's normal threw it 1.2 l0 back into the tank
  // at any dt (the 3D dam break at 0.55 s, docs/stability.md). Such a particle is left to the
  // pressure and the collision guard; one that leaks through a wall is caught by check_state.
  if (h >= h_min || h < -0.5 * l0) {
    jw = -1;
    return 0;
  }
  return h_min - h;
}

int Scene::Impl::surface_guard() {
  const long n = static_cast<long>(p.size());
  int count = 0;
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : count)
  for (long i = 0; i < n; ++i) {
    // Members of rigid bodies: their positions come from the pose (body_wall_guard, after it).
    if (p.kind[i] != ParticleKind::fluid || p.body[i] >= 0) continue;
    std::int32_t jw;
    const double push = wall_push(i, jw);
    if (jw < 0) continue;
    const Vec3& nrm = p.normal[jw];
    p.position[i] += push * nrm;
    const double vn = (p.velocity[i] - p.velocity[jw]).dot(nrm);
    if (vn < 0) p.velocity[i] -= vn * nrm;
    ++count;
  }
  return count;
}

// The surface guard for a rigid body, after its pose update: the members' positions come from the
// pose, so a push on one member alone would be undone (and the collision guard's velocity change
// on one member is shared by the whole body, so it cannot stop a body against a wall). Two tests
// per member: the surface guard's (fixed walls, 0.3 l0 off the surface), and the distance to every
// particle of any wall, moving ones too (at least 0.8 l0 = l0/2 + 0.3 l0, the surface guard's
// distance straight across; the lifting gate is a moving wall). The member that needs the largest
// push moves the whole body by it, and the body loses its velocity into that wall particle; up to
// three passes, for a body in a corner. Returns the number of pushes.
int Scene::Impl::body_wall_guard(RigidBody& b) {
  const double l0 = def.spacing;
  const double d_min = 0.8 * l0;
  int count = 0;
  for (int pass = 0; pass < 3; ++pass) {
    double best = 0;
    std::int32_t jbest = -1;
    Vec3 dir = Vec3::Zero();
    for (auto i : b.members) {
      std::int32_t jw;
      const double push = wall_push(i, jw);
      if (jw >= 0 && push > best) {
        best = push;
        jbest = jw;
        dir = p.normal[jw];
      }
      for (auto j : nbr.near(i)) {
        if (p.kind[j] != ParticleKind::wall || !p.active[j] || bar_particle(j)) continue;
        const Vec3 r = domain.delta(p.position[j], p.position[i]);
        const double d = r.norm();
        if (d >= d_min || d == 0 || d_min - d <= best) continue;
        best = d_min - d;
        jbest = j;
        dir = r / d;
      }
    }
    if (jbest < 0) break;
    b.centre += best * dir;
    const double vn = (b.velocity - p.velocity[jbest]).dot(dir);
    if (vn < 0) b.velocity -= vn * dir;
    if (def.dim == 2) b.velocity.z() = 0;
    const Mat3 R = b.orientation.toRotationMatrix();
    for (std::size_t m = 0; m < b.members.size(); ++m) {
      const auto i = b.members[m];
      p.position[i] += best * dir;
      p.velocity[i] = b.velocity + b.omega.cross(R * b.local[m]);
      if (def.dim == 2) {
        p.position[i].z() = 0;
        p.velocity[i].z() = 0;
      }
      domain.wrap(p.position[i]);
    }
    ++count;
  }
  return count;
}

// A fluid particle that has passed the outermost boundary particles on a side axis went over the
// top of the wall it crossed (a splash, or a spill over a rim) if it is at most l0 below the
// highest boundary particle within 3 l0 of its vertical line: the wall occupies that band up to its
// top, so to be beyond it lower down the particle must have gone through it. A splash is taken out
// of the run after the step (`escaped`); a leak through a wall is a fault.
bool Scene::Impl::over_wall_top(std::size_t i) const {
  const int up = def.dim - 1;
  const double reach2 = 9 * def.spacing * def.spacing;
  const Vec3& x = p.position[i];
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] == ParticleKind::fluid) continue;
    Vec3 d = domain.delta(x, p.position[j]);
    d[up] = 0;
    if (d.squaredNorm() < reach2) top = std::max(top, p.position[j][up]);
  }
  // No boundary particle near: it jumped far in one step, which no splash does.
  return std::isfinite(top) && x[up] >= top - def.spacing;
}

void Scene::Impl::check_state() {
  const double tol = 2 * def.spacing;
  const int up = def.dim - 1;
  escaped.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const double s = p.velocity[i].norm();
    if (!std::isfinite(s) || !p.position[i].allFinite() || s > def.max_speed) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "step %ld (t = %.6g s): fluid particle %zu of material '%s' at ", clock.steps, clock.time,
                    i, materials[p.material[i]].name.c_str());
      throw NumericalError(std::string(buf) + format_vec(p.position[i]) + " has velocity " + format_vec(p.velocity[i]) +
                           (std::isfinite(s) ? " above max_speed" : " (not finite)") +
                           "; the step is unstable: lower dt_max or courant, or check the material constants");
    }
    // A jump of more than max_step_motion l0 in one step (from the position saved at its start).
    if (i < undo.p.position.size()) {
      const double moved = domain.delta(undo.p.position[i], p.position[i]).norm();
      if (moved > def.max_step_motion * def.spacing) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "step %ld (t = %.6g s): fluid particle %zu of material '%s' moved %.3g l0 in one step, to ",
                      clock.steps, clock.time, i, materials[p.material[i]].name.c_str(), moved / def.spacing);
        throw NumericalError(std::string(buf) + format_vec(p.position[i]) + " (more than max_step_motion = " +
                             format_number(def.max_step_motion) + " l0; velocity " + format_vec(p.velocity[i]) +
                             "): the step is unstable");
      }
    }
    bool below = false;
    // Just beyond the outermost boundary particles on a side: a splash over the top, or a leak.
    if (const int k = outside_bounds(p.position[i], 0.0, below); k >= 0 && k != up && p.body[i] < 0 &&
                                                                 over_wall_top(i)) {
      escaped.push_back(static_cast<std::int32_t>(i));
      continue;
    }
    if (const int k = outside_bounds(p.position[i], tol, below); k >= 0) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "step %ld (t = %.6g s): fluid particle %zu of material '%s' at ", clock.steps, clock.time, i,
                    materials[p.material[i]].name.c_str());
      throw NumericalError(std::string(buf) + format_vec(p.position[i]) +
                           " has left the formwork (beyond the boundary particles on " + "xyz"[k] +
                           (below ? " below " : " above ") + format_number(below ? bounds.lo[k] : bounds.hi[k]) +
                           " m): it leaked through a wall; refine the spacing, thicken the walls or lower courant");
    }
  }
}

// Takes the particles marked in `escaped` out of the run: every field follows (Particles::erase),
// walls and bodies keep their members by the new indices, the lists are rebuilt next step.
void Scene::Impl::remove_escaped(StepReport& rep) {
  if (escaped.empty()) return;
  std::vector<std::uint8_t> mask(p.size(), 0);
  const double vol = std::pow(def.spacing, def.dim);
  for (auto i : escaped) {
    mask[i] = 1;
    removed_volume += vol;
    if (removed_count == 0 && progress_warnings) {
      if (progress_line_open) std::fputc('\n', stderr);
      progress_line_open = false;
      std::fprintf(stderr, "note: step %ld (t = %.6g s): fluid particle %lld of material '%s' went over the top of the "
                   "formwork at %s and is taken out of the run (later ones are counted, not reported)\n",
                   clock.steps, clock.time, static_cast<long long>(p.id[i]), materials[p.material[i]].name.c_str(),
                   format_vec(p.position[i]).c_str());
    }
    ++removed_count;
  }
  erase_particles(mask);
  fluid_count -= static_cast<long>(escaped.size());
  rep.removed = static_cast<int>(escaped.size());
  escaped.clear();
}

}  // namespace scc
