// Stage: the time step. Reads the fluid and wall velocities and the controller (clock.dt_limit,
// lowered by a rejected step); writes nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

double Scene::Impl::choose_dt() {
  double umax = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) umax = std::max(umax, p.velocity[i].norm());
  for (const auto& w : walls) umax = std::max(umax, w.velocity.norm());
  double dt = std::min(def.dt_max, clock.dt_limit);
  if (umax > 0) dt = std::min(dt, def.courant * def.spacing / umax);
  // At rest (the first step) the velocity limit says nothing and dt_max alone would rule: bound dt
  // also by the acceleration, dt <= courant sqrt(l0 / |a|): a particle starting from rest moves at
  // most courant^2 l0 in one step (docs/stability.md). No effect while dt_max is below it (defaults).
  // Its number is courant_acceleration when set: a small courant then bounds the step of a fast
  // flow alone, and a slow one (a deposit creeping at mm/s) may take up to dt_max.
  const double acc = (def.gravity + def.body_force).norm();
  const double c_acc = def.courant_acceleration > 0 ? def.courant_acceleration : def.courant;
  if (acc > 0) dt = std::min(dt, c_acc * std::sqrt(def.spacing / acc));
  if (dt < def.dt_min) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "time step %.3g s fell below dt_min = %.3g s at t = %.6g s (max speed %.3g m/s)",
                  dt, def.dt_min, clock.time, umax);
    throw NumericalError(buf);
  }
  return dt;
}

}  // namespace scc
