// One I-MPS time step as a pipeline of stages (docs/method.md, "One step"), run as a
// transaction:
//   walls -> neighbours -> rheology -> implicit viscosity (or the ALG2 yield step) -> prediction -> collision guard ->
//   [yield test] -> number density and free surface -> implicit PPE -> correction -> guards ->
//   [plugs] -> rigid bodies ->
//   shear strain -> checks.
// Each stage is one file in engine/src/stages/ whose head says what it reads and writes.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

void Scene::Impl::save_state(StepUndo& u) const {
  u.p.copy_fields(p, FieldRole::state);
  u.walls.resize(walls.size());
  for (std::size_t k = 0; k < walls.size(); ++k) u.walls[k] = {walls[k].displacement, walls[k].velocity};
  u.bodies.resize(bodies.size());
  for (std::size_t k = 0; k < bodies.size(); ++k)
    u.bodies[k] = {bodies[k].centre, bodies[k].orientation, bodies[k].velocity, bodies[k].omega};
  u.clock = clock;
}

void Scene::Impl::restore_state(const StepUndo& u) {
  p.copy_fields(u.p, FieldRole::state);
  for (std::size_t k = 0; k < walls.size(); ++k) {
    walls[k].displacement = u.walls[k].displacement;
    walls[k].velocity = u.walls[k].velocity;
  }
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    bodies[k].centre = u.bodies[k].centre;
    bodies[k].orientation = u.bodies[k].orientation;
    bodies[k].velocity = u.bodies[k].velocity;
    bodies[k].omega = u.bodies[k].omega;
  }
  clock = u.clock;
}

// A step is a transaction: the state is saved first (the registry's state fields, wall and body
// poses, the clock), and a step that fails -- a linear solve that does not converge, a particle
// that runs away or leaves the formwork -- is rejected: the state is restored and the step is
// retried with half the time step, up to max_retries times (docs/method.md, "rejected steps").
// After a rejection the step may grow again by dt_growth per accepted step.
StepReport Scene::step() {
  initialize();
  Impl& s = *impl_;
  double dt = s.choose_dt();  // reads the state only
  // Renumbering (stages/neighbours.cpp) only where the lists are to be rebuilt anyway: a pure
  // function of the state, so a restarted run renumbers where the uninterrupted one did.
  if (s.def.reorder_threshold > 0 && s.fluid_count > 0 && s.lists_stale(dt) &&
      s.disorder() > s.def.reorder_threshold)
    s.reorder_particles();
  s.save_state(s.undo);
  int rejected = 0;
  while (true) {
    try {
      StepReport rep = s.advance(dt);
      s.remove_escaped(rep);
      // Casting: after the step has been accepted, so a rejected attempt has nothing to undo.
      s.drain_outlets(rep);
      s.pour_inlets(s.clock.time, dt, rep);
      rep.rejected = rejected;
      double limit = std::min(s.def.dt_max, s.clock.dt_limit * s.def.dt_growth);
      // The adaptive step: the error per unit step grows with dt (first order), so the dt that
      // would have met the tolerance is dt tol / (e/dt); 0.9 of it, at most dt_growth times and at
      // least 0.2 times this step's.
      if (s.def.dt_error_tolerance > 0 && rep.dt_error > 0)
        limit = std::min(limit, std::max(s.def.dt_error_min,
                                         dt * std::clamp(0.9 * s.def.dt_error_tolerance / rep.dt_error, 0.2, s.def.dt_growth)));
      s.clock.dt_limit = limit;
      return rep;
    } catch (const SolverError& e) {
      s.reject(e, dt, rejected);
    } catch (const NumericalError& e) {
      s.reject(e, dt, rejected);
    }
  }
}

// Restores the state after a failed attempt and halves dt, or rethrows when no retry is left.
void Scene::Impl::reject(const Error& e, double& dt, int& rejected) {
  restore_state(undo);
  const double next = 0.5 * dt;
  const int max_retries = retries_override >= 0 ? retries_override : def.max_retries;
  if (rejected >= max_retries || next < def.dt_min) {
    if (rejected == 0) throw;
    const std::string note = " (the step was rejected " + std::to_string(rejected + 1) + " times, dt down to " +
                             format_number(dt) + " s)";
    if (const auto* se = dynamic_cast<const SolverError*>(&e)) throw SolverError(se->what() + note, se->iterations, se->residual);
    throw NumericalError(e.what() + note);
  }
  ++rejected;
  if (progress_warnings) {
    if (progress_line_open) std::fputc('\n', stderr);
    progress_line_open = false;
    std::fprintf(stderr, "step %ld rejected at t = %.6g s with dt = %.3g s (%s); retrying with dt = %.3g s\n",
                 clock.steps + 1, clock.time, dt, e.what(), next);
  }
  dt = next;
  clock.dt_limit = next;
}

// Steps 4 and 5 (docs/method.md, "Viscosity at the new velocity"). The rheology stage reads the
// shear rate of u^n (viscosity_rate = lagged) or of the extrapolated
// u_ex = u^n + (dt/dt_prev)(u^n - u^(n-1)) (extrapolated; u^n in the first step and when
// dt_prev = 0); velocity_old then takes u^n for the next step (a state field: a rejected step
// restores u^(n-1), a checkpoint carries it). Then the viscous solve, and with viscosity_passes
// K > 1 Picard passes: the law again at the shear rate of u* (the restraint strain from the step's
// start, so each pass advances it once), a solve warm-started from u*; all solves but the last at
// viscosity_pass_tolerance when it is set. With viscosity_pass_change c > 0 the passes stop once
// max |eta' - eta| / eta over the fluid < c (after one more solve at the full tolerance if the
// last one was loose).
void Scene::Impl::rheology_and_viscosity(double dt, StepReport& rep) {
  const double t0 = omp_get_wtime();
  const long n = static_cast<long>(p.size());
  if (need_rheology) {
    rheology_velocity = nullptr;
    if (def.viscosity_rate == "extrapolated" && clock.steps > 0 && clock.dt_last > 0) {
      const double ratio = std::min(dt / clock.dt_last, 2.0);
      extrapolated_velocity.resize(p.size());
      for (long i = 0; i < n; ++i)
        extrapolated_velocity[i] = p.velocity[i] + ratio * (p.velocity[i] - p.velocity_old[i]);
      rheology_velocity = &extrapolated_velocity;
    }
    compute_rheology(dt);
    rheology_velocity = nullptr;
  }
  p.velocity_old = p.velocity;
  rep.t_rheology = omp_get_wtime() - t0;
  if (any_alg2) {
    yield_alg2(dt, rep);
    return;
  }
  const int passes = need_rheology ? def.viscosity_passes : 1;
  const bool loose = passes > 1 && viscosity_solver_pass != nullptr;
  viscous_warm_start = false;
  viscous_pass_solver = loose;
  solve_viscosity(dt, rep);
  int iterations = rep.viscosity_iterations;
  for (int k = 1; k < passes; ++k) {
    if (def.viscosity_pass_change > 0) pass_viscosity = p.viscosity;
    for (long i = 0; i < n; ++i) p.restraint_strain[i] = undo.p.restraint_strain[i];
    rheology_velocity = &p.u_star;
    compute_rheology(dt);
    rheology_velocity = nullptr;
    bool converged = false;
    if (def.viscosity_pass_change > 0) {
      double change = 0;
      for (long i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::fluid)
          change = std::max(change, std::abs(p.viscosity[i] - pass_viscosity[i]) / pass_viscosity[i]);
      converged = change < def.viscosity_pass_change;
    }
    if (converged && !viscous_pass_solver) break;  // u* came from a full-tolerance solve
    viscous_warm_start = true;
    viscous_pass_solver = loose && !converged && k + 1 < passes;
    solve_viscosity(dt, rep);
    iterations += rep.viscosity_iterations;
    if (converged) break;
  }
  viscous_warm_start = false;
  viscous_pass_solver = false;
  rep.viscosity_iterations = iterations;
}

// The local error of the step (docs/method.md, "Adaptive step"). Backward Euler's local error in u
// is about (dt^2 / 2) u''; with u'' from the two last velocity increments, a(n+1/2) = (u(n+1) -
// u(n)) / dt and a(n-1/2) = (u(n) - u(n-1)) / dt_prev, over (dt + dt_prev) / 2, it is
// e_i = dt^2 |a(n+1/2) - a(n-1/2)| / (dt + dt_prev), and e_i / dt per unit step. Returned: the rms
// over the fluid of e / dt with a(n+1/2) - a(n-1/2) averaged over its cell (each particle counts
// with its cell's mean; m/s^2); 0 when there is no step before (a first step, a restart without
// dt_last). u(n-1) is the saved state's velocity_old, u(n) the step's velocity_old.
double Scene::Impl::step_error(double dt) const {
  const double dt_prev = undo.clock.dt_last;
  const long n = static_cast<long>(p.size());
  if (!(dt_prev > 0) || static_cast<long>(undo.p.size()) != n) return 0;
  // Coarse-grained: the change of acceleration averaged over cubic cells of dt_error_cell l0, so
  // that the particle-scale noise of the step (impulses of alternating sign between neighbours)
  // cancels and the flow's own change of acceleration remains.
  const double h = std::max(def.dt_error_cell, 1e-9) * def.spacing;
  std::unordered_map<std::int64_t, std::pair<Vec3, long>> cells;
  cells.reserve(static_cast<std::size_t>(n / 8 + 16));
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid || !p.active[i]) continue;
    const Vec3 a1 = (p.velocity[i] - p.velocity_old[i]) / dt;
    const Vec3 a0 = (p.velocity_old[i] - undo.p.velocity_old[i]) / dt_prev;
    const Vec3& x = p.position[i];
    const auto c = [&](int k) { return static_cast<std::int64_t>(std::floor(x[k] / h)) & 0x1fffff; };
    auto& cell = cells[(c(0) << 42) | (c(1) << 21) | c(2)];
    if (cell.second == 0) cell.first.setZero();
    cell.first += a1 - a0;
    cell.second += 1;
  }
  double sum = 0;
  long count = 0;
  for (const auto& [key, cell] : cells) {
    sum += cell.first.squaredNorm() / static_cast<double>(cell.second);  // count * |mean|^2
    count += cell.second;
  }
  if (count == 0) return 0;
  return dt / (dt + dt_prev) * std::sqrt(sum / static_cast<double>(count));
}

StepReport Scene::Impl::advance(double dt) {
  Impl& s = *this;
  StepReport rep;
  double t0 = omp_get_wtime();
  if (s.any_motion) s.update_walls(s.clock.time + dt, dt);  // fixed walls: no moving-wall stage
  if (s.fluid_count == 0) {  // an empty form waiting for its inlets: only the clock and the walls move
    s.clock.time += dt;
    s.clock.steps += 1;
    s.clock.dt_last = dt;
    rep.step = s.clock.steps;
    rep.time = s.clock.time;
    rep.dt = dt;
    rep.t_other = omp_get_wtime() - t0;
    return rep;
  }

  const long n = static_cast<long>(s.p.size());
  rep.neighbour_rebuild = s.update_neighbours(dt);
  double t1 = omp_get_wtime();
  rep.t_neighbours = t1 - t0;

  // Pressure predictor: the first step starts from the pressure of a fluid at rest in free fall
  // (PPE with u* = dt (g + f), no viscosity, at the present positions), close to hydrostatic, so
  // a resting viscous fluid need not creep to build it up (nor the laws start from sigma_n = 0).
  if (s.def.incremental_pressure && s.clock.steps == 0) {
    const Vec3 a = s.def.gravity + s.def.body_force;
    for (long i = 0; i < n; ++i) {
      s.p.r_star[i] = s.p.position[i];
      s.p.u_star[i] = s.p.kind[i] == ParticleKind::fluid ? Vec3(s.p.velocity[i] + dt * a) : s.p.velocity[i];
    }
    s.grad_old.clear();
    s.free_surface();
    StepReport r0;
    s.solve_pressure(dt, r0);
  }
  s.rheology_and_viscosity(dt, rep);
  double t2 = t1 + rep.t_rheology;
  if (s.any_plugs) s.mark_unyielded();  // yield test on u* (stages/plugs.cpp)
  double t3 = omp_get_wtime();
  rep.t_viscosity = t3 - t2;

  for (long i = 0; i < n; ++i) {
    if (s.p.kind[i] == ParticleKind::fluid) s.p.r_star[i] = s.p.position[i] + dt * s.p.u_star[i];
    else s.p.r_star[i] = s.p.position[i];
  }
  rep.collisions = s.collision_guard(dt, s.p.r_star, s.p.u_star);
  rep.cavity_particles = s.free_surface();
  double t4 = omp_get_wtime();
  s.solve_pressure(dt, rep);
  double t5 = omp_get_wtime();
  rep.t_pressure = t5 - t4;
  s.correct(dt);
  // Again after the pressure correction, which can push a particle through a wall in one step.
  rep.collisions += s.collision_guard(dt, s.p.position, s.p.velocity);
  rep.collisions += s.surface_guard();
  rep.collisions += s.bar_guard();  // fluid kept R + 0.3 l0 off bar axes (stages/bars.cpp)
  if (s.any_plugs) s.project_plugs(dt);  // unyielded plugs move rigidly (stages/plugs.cpp)
  if (!s.bodies.empty()) s.move_bodies(dt);  // PMS: rigid clusters (CA particles) move as one
  if (s.need_strain) {
    for (long i = 0; i < n; ++i)
      if (s.p.kind[i] == ParticleKind::fluid && s.p.branch[i] == static_cast<std::int8_t>(rheology::Branch::yielded))
        s.p.shear_strain[i] += s.p.shear_rate[i] * dt;
  }
  s.clock.time += dt;
  s.clock.steps += 1;
  s.clock.dt_last = dt;
  s.check_state();
  if (s.def.dt_error_tolerance > 0) rep.dt_error = s.step_error(dt);  // only where it is asked for

  rep.step = s.clock.steps;
  rep.time = s.clock.time;
  rep.dt = dt;
  double ke = 0, vmax = 0;
  for (long i = 0; i < n; ++i)
    if (s.p.kind[i] == ParticleKind::fluid) {
      const double v2 = s.p.velocity[i].squaredNorm();
      ke += 0.5 * s.p.density[i] * v2;
      vmax = std::max(vmax, v2);
    }
  rep.kinetic_energy = ke * std::pow(s.def.spacing, s.def.dim);
  rep.max_speed = std::sqrt(vmax);
  rep.t_other = omp_get_wtime() - t0 - rep.t_neighbours - rep.t_rheology - rep.t_viscosity - rep.t_pressure;
  return rep;
}

}  // namespace scc
