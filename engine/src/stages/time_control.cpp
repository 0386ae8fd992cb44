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
  max_speed_start = umax;
  double dt = std::min(def.dt_max, clock.dt_limit);
  if (umax > 0) dt = std::min(dt, def.courant * def.spacing / umax);
  // The first step starts from rest, where the velocity bound says nothing: bound it also by the
  // acceleration, dt <= courant sqrt(l0 / |g + f|), so that a particle starting from rest moves at
  // most courant^2 l0 (docs/stability.md). Later steps are bounded by the velocity and by the growth
  // limit below. (A bound by the measured acceleration does not work: the particle-scale velocity
  // noise of a resting yield-stress fluid has accelerations of 10-20 m/s^2, docs/benchmarks.md.)
  const double acc = (def.gravity + def.body_force).norm();
  if (clock.dt_last == 0 && acc > 0) dt = std::min(dt, def.courant * std::sqrt(def.spacing / acc));
  // A step grows by at most dt_growth over the last one, so a flow that starts again (a gate that
  // lifts, an inlet that opens) is met by steps that shrink with its velocity and acceleration.
  if (clock.dt_last > 0) dt = std::min(dt, def.dt_growth * clock.dt_last);
  if (dt < def.dt_min) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "time step %.3g s fell below dt_min = %.3g s at t = %.6g s (max speed %.3g m/s)",
                  dt, def.dt_min, clock.time, umax);
    throw NumericalError(buf);
  }
  return dt;
}

}  // namespace scc
