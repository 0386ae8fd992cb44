// Stage: free surface and the implicit PPE. Reads r_star, u_star, the predictor's gradient and
// the old pressure (initial guess); writes number_density and surface (derived) and pressure
// (state).
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

// Number density at the predicted positions and the free-surface flags: n* < beta n0 and fewer
// than surface_count * N0 neighbours (the second test keeps interior particles with a momentary
// low density from losing their pressure). Wall particles with no fluid in front of them within
// re_laplacian (occluded pairs do not count) are dry: out of the PPE, and met there as no-flux
// neighbours, not as p = 0 ones (surface = 2). Bars met
// through their geometry add their hole's share to n* and the count (stages/bars.cpp) in place
// of their particles'. With surface_open_count, open_cavities then takes the flags off closed
// cavities.
int Scene::Impl::free_surface() {
  const double re = def.re_density * def.spacing;
  const double re_l = def.re_laplacian * def.spacing;
  const double n0 = lc.n0_density;
  const double beta = def.surface_beta;
  const double cmin = def.surface_count * lc.count0;
  const double beta_stay = std::min(beta + def.surface_hysteresis, 1.0);
  const double cmin_stay = (def.surface_count + def.surface_hysteresis) * lc.count0;
  const long n = static_cast<long>(p.size());
  const bool cavities = def.surface_open_count > 0;
  if (cavities) surface_neighbours.resize(n);
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] == ParticleKind::dummy || !p.active[i] || bar_particle(i)) {
      p.surface[i] = 0;
      p.number_density[i] = 0;
      continue;
    }
    double nd = 0, cnt = 0;
    bool fluid_near = p.kind[i] == ParticleKind::fluid;
    // The number density needs only the pairs within re_density; a wall particle also looks for
    // fluid within re_laplacian, in the full list if not among them (up to the first it finds).
    for (auto j : nbr.near(i)) {
      if (bar_particle(j)) continue;  // the bar's share comes from its geometry (below)
      const Vec3 rij = domain.delta(p.r_star[i], p.r_star[j]);
      const double d = rij.norm();
      const double w = weight(d, re);
      if (w > 0) { nd += w; ++cnt; }
      if (!fluid_near && p.kind[j] == ParticleKind::fluid && d < re_l && !occluded(i, j, rij))
        fluid_near = true;  // fluid in front of this wall particle
    }
    if (!fluid_near)
      for (auto j : nbr.of(i)) {
        if (p.kind[j] != ParticleKind::fluid) continue;
        const Vec3 rij = domain.delta(p.r_star[i], p.r_star[j]);
        if (rij.norm() < re_l && !occluded(i, j, rij)) {
          fluid_near = true;
          break;
        }
      }
    if (!bar_refs.empty() && p.kind[i] == ParticleKind::fluid) add_bar_density(p.r_star[i], nd, cnt);
    p.number_density[i] = nd;
    if (cavities) surface_neighbours[i] = static_cast<float>(cnt);
    // 1: free surface (p = 0); 2: a dry wall particle, out of the PPE and a no-flux neighbour.
    // surface_hysteresis: a particle that was on the free surface leaves it only past a margin;
    // without it a particle whose count hovers at cmin flipped between p = 0 and p of its depth
    // every few steps, and its neighbours rattled (docs/rheology.md, "A rest rule ...").
    const bool was = p.surface[i] == 1 && p.kind[i] == ParticleKind::fluid;
    const bool on = was ? nd < beta_stay * n0 && cnt < cmin_stay : nd < beta * n0 && cnt < cmin;
    p.surface[i] = !fluid_near ? 2 : on ? 1 : 0;
  }
  return cavities ? open_cavities() : 0;
}

// Closed cavities (surface_open_count = s > 0). The test above flags a particle by its own
// neighbourhood only, so a fluid particle beside a packing defect deep in a resting deposit
// (one missing neighbour or two) can be flagged like one on the open surface, take p = 0 and
// draw its neighbours into it: the numerical creep of the inclined-plane deposit at n = 20
// (docs/validation.md (i)). On the open surface the empty half-space leaves about 0.7 N0
// neighbours (0.69 in 3D, 0.67 in 2D on a flat lattice surface), beside a defect more. So the
// flagged fluid particles are joined into sets (pairs within re_density), and a set in which no
// particle has fewer than s N0 neighbours is a closed cavity: its particles lose the flag and
// take part in the PPE like interior ones (the density source then closes the defect). A set
// that reaches the open surface anywhere keeps all its flags, so the flags of a surface's deeper
// rim, of drops and of jets stay as they were. Wall particles keep theirs.
int Scene::Impl::open_cavities() {
  const long n = static_cast<long>(p.size());
  const double open_count = def.surface_open_count * lc.count0;
  const double re = def.re_density * def.spacing;
  auto flagged = [&](std::int32_t i) { return p.kind[i] == ParticleKind::fluid && p.surface[i] == 1; };
  std::vector<char>& seen = cavity_seen;
  std::vector<std::int32_t>& set = cavity_set;
  seen.assign(n, 0);
  int closed = 0;
  for (long seed = 0; seed < n; ++seed) {
    if (seen[seed] || !flagged(static_cast<std::int32_t>(seed))) continue;
    // The set of `seed`, breadth first (as the plugs in stages/plugs.cpp); open once any member is.
    set.assign(1, static_cast<std::int32_t>(seed));
    seen[seed] = 1;
    bool open = false;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const auto i = set[k];
      open = open || surface_neighbours[i] < open_count;
      for (auto j : nbr.near(i)) {
        if (seen[j] || !flagged(j) || domain.delta(p.r_star[i], p.r_star[j]).norm() >= re) continue;
        seen[j] = 1;
        set.push_back(j);
      }
    }
    if (open) continue;
    for (auto i : set) p.surface[i] = 0;
    closed += static_cast<int>(set.size());
  }
  return closed;
}

// PPE with the mixed source of Tanaka and Masunaga (2010):
//   (1/rho) lap p - alpha p / dt^2 = (1 - gamma) div u* / dt - gamma (n* - n0) / (n0 dt^2)
// arithmetic-mean pair density, p = 0 on the free surface, wall particles as unknowns; for a
// particle with a free-surface neighbour within re_density, n* - n0 is replaced by
// max(n* - n0, 0). No pressure through walls: occluded pairs are not coupled, and a dry wall
// particle (surface = 2) is a no-flux neighbour, not a p = 0 one.
void Scene::Impl::solve_pressure(double dt, StepReport& rep) {
  const double l0 = def.spacing;
  const double re_l = def.re_laplacian * l0;
  const double re_d = def.re_density * l0;
  const double c = 2.0 * def.dim / (lc.lambda * lc.n0_laplacian);
  const double gd = def.dim / lc.n0_density;
  const double gamma = def.density_weight * guard_fraction(dt);
  const double n0 = lc.n0_density;
  const std::size_t n = p.size();
  unknown.assign(n, -1);
  std::vector<std::int32_t>& rows = system.rows;
  rows.clear();
  int surface = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i] || p.kind[i] == ParticleKind::dummy || bar_particle(i)) continue;
    if (p.surface[i]) { surface += p.kind[i] == ParticleKind::fluid; continue; }
    unknown[i] = static_cast<std::int32_t>(rows.size());
    rows.push_back(static_cast<std::int32_t>(i));
  }
  rep.surface_particles = surface;
  const long m = static_cast<long>(rows.size());
  if (m == 0) {
    for (std::size_t i = 0; i < n; ++i) p.pressure[i] = 0;
    return;
  }
  // With the pressure predictor the divergence is taken of u* + (dt/rho) grad p^n, the velocity
  // without any pressure: the PPE stays memoryless (solves for the whole p^{n+1}).
  const bool predictor = !grad_old.empty();
  // Once per particle, not once per pair and side. Unyielded fluid (yield_projection,
  // stages/plugs.cpp) will move rigidly: no viscous stress acts within it, so its velocity without
  // pressure is u^n + dt (g + f). (The viscous predictor holds a very viscous region nearly still,
  // so u^ = u* + (dt/rho) grad p^n would carry only the last pressure gradient, and the PPE would
  // return p^n again with the error of its operators added: a pinned plug's pressure grew by
  // 100 Pa per step on a jittered layer.)
  const Vec3 accel = def.gravity + def.body_force;
  std::vector<Vec3>& vel = ppe_velocity;
  vel.resize(n);
#pragma omp parallel for schedule(static)
  for (long j = 0; j < static_cast<long>(n); ++j) {
    if (p.kind[j] != ParticleKind::fluid) vel[j] = p.velocity[j];
    else if (any_plugs && p.plug[j] == plug_unyielded) vel[j] = p.velocity[j] + dt * accel;
    else if (predictor) vel[j] = p.u_star[j] + (dt / p.density[j]) * grad_old[j];
    else vel[j] = p.u_star[j];
  }
  LinearSystem& sys = system;
  begin_rows(sys, row_caps().ppe, 1);
  int* outer = sys.A.outerIndexPtr();
  int* inner = sys.A.innerIndexPtr();
  double* val = sys.A.valuePtr();
  Eigen::MatrixXd& B = sys.B;
  Eigen::MatrixXd& X = sys.X;
  bool dirichlet = false;
  const double alpha = def.compressibility / (dt * dt);
#pragma omp parallel reduction(|| : dirichlet)
  for (int chunk = omp_get_thread_num(); chunk < sys.chunks; chunk += omp_get_num_threads()) {
    int at = sys.chunk_base[chunk];
    for (long r = sys.chunk_row[chunk]; r < sys.chunk_row[chunk + 1]; ++r) {
      const auto i = rows[r];
      double diag = alpha;
      double div = 0;
      bool near_surface = false;
      outer[r] = at;
      int diag_at = -1;
      for (auto j : nbr.of(i)) {
        if (!p.active[j]) continue;
        const Vec3 rij = domain.delta(p.r_star[i], p.r_star[j]);
        const double d = rij.norm();
        const double wd = weight(d, re_d);
        if (wd > 0) {
          div += (vel[j] - vel[i]).dot(rij) * wd / (d * d);
          near_surface = near_surface || (p.surface[j] && p.kind[j] == ParticleKind::fluid);
        }
        // Dummies and the particles of bars met through their geometry are no PPE neighbours: the
        // bar's surface is impermeable (no pressure coupling through it), its share of the number
        // density came from free_surface.
        if (p.kind[j] == ParticleKind::dummy || bar_particle(j)) continue;
        const double w = weight(d, re_l);
        if (w == 0 || occluded(i, j, rij)) continue;  // no coupling through a wall
        const double a = c * w * 2.0 / (p.density[i] + p.density[j]);
        if (unknown[j] >= 0) {
          diag += a;
          if (diag_at < 0 && j > i) diag_at = at++;
          inner[at] = unknown[j];
          val[at] = -a;
          ++at;
        } else if (p.surface[j] == 1) {
          diag += a;
          dirichlet = true;  // neighbour on the free surface: p_j = 0
        }  // else a dry wall particle (surface 2): no flux
      }
      if (diag_at < 0) diag_at = at++;
      inner[diag_at] = static_cast<int>(r);
      val[diag_at] = diag;
      div *= gd;
      // Next to the free surface a low n* is the truncated neighbourhood, not an expansion: there
      // only compression is corrected (else the term pulls the surface rows outwards for ever,
      // docs/stability.md "no_flow").
      double dn = p.number_density[i] - n0;
      if (near_surface) dn = std::max(dn, 0.0);
      const double src = (1.0 - gamma) * div / dt - gamma * dn / (n0 * dt * dt);
      B(r, 0) = -src;
      X(r, 0) = p.pressure[i];
    }
    sys.chunk_end[chunk] = at;
  }
  end_rows(sys);
  solver::SparseMatrix& A = sys.A;
  if (!dirichlet && alpha == 0) {
    // A closed, completely filled container: the pressure is fixed up to a constant. A tiny
    // compressibility pins it without changing the solution noticeably.
    const double eps = 1e-10 * A.diagonal().maxCoeff();
    for (long r = 0; r < m; ++r) A.coeffRef(r, r) += eps;
  }
  // Two-level preconditioner (coarse_cell): not for a closed container, whose constant mode, the
  // regularisation's 1e-10 alone, lies in the coarse space (E would be singular to round-off).
  pressure_solver->set_coarse_cells(!dirichlet && alpha == 0 ? std::vector<int>{} : coarse_cells(rows));
  const auto res = pressure_solver->solve(A, B, X, "pressure");
  rep.pressure_iterations = res.iterations;
  rep.pressure_residual = res.residual;
  if (!dirichlet && alpha == 0) {
    // The level of a closed container's pressure is arbitrary (the regularisation above leaves it
    // at mean(B) / eps, of either sign, 1e5-1e9 Pa in a periodic box); the predictor takes
    // max(p, 0), so it is set to the lowest pressure's being 0 (a fully periodic Stokes cell
    // had lost half its pressure drag to the clamp, docs/validation.md, cylinder_drag).
    double lo = X(0, 0);
    for (long r = 1; r < m; ++r) lo = std::min(lo, X(r, 0));
    for (long r = 0; r < m; ++r) X(r, 0) -= lo;
  }
  for (std::size_t i = 0; i < n; ++i) p.pressure[i] = unknown[i] >= 0 ? X(unknown[i], 0) : 0.0;
}

}  // namespace scc
