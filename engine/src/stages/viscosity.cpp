// Stage: implicit viscosity (I-MPS). Reads position, velocity, viscosity, density, body, the wall
// poses and last step's pressure (the predictor); writes u_star (scratch) and the predictor's
// gradient grad_old (scratch).
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "scc/rheology/pair_viscosity.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

// Pressure predictor grad p^n at r^n for every fluid particle (empty without incremental_pressure);
// the viscous step and the ALG2 yield step put -(dt/rho) of it into u*.
void Scene::Impl::compute_predictor() {
  const long n = static_cast<long>(p.size());
  const Vec3 accel = def.gravity + def.body_force;
  // Pressure predictor: u* carries -(dt/rho) grad p^n, so that a resting, very viscous fluid is
  // held by its pressure and not by viscous stresses at the walls (the splitting error of the plain
  // scheme grows with dt eta / (rho L^2), docs/method.md). The PPE stays memoryless (it sees the
  // velocity without this gradient), so p^n is fed back only through the viscous solve; to keep
  // that loop from amplifying local pressure noise (seen at the L-box gate corner) the predictor
  // takes the compressive part max(p, 0), the repulsive p_hat_min gradient, and at most
  // predictor_limit (2) rho |g + f| of it (hydrostatic support needs rho |g + f|).
  grad_old.clear();
  if (def.incremental_pressure) {
    grad_old.assign(n, Vec3::Zero());
    std::vector<double>& p_pos = predictor_pressure;
    p_pos.resize(n);
    for (long i = 0; i < n; ++i) p_pos[i] = std::max(p.pressure[i], 0.0);
    // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
    // left one thread idle (docs/benchmarks.md, sessions 13 and 24).
#pragma omp parallel for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      if (p.kind[i] != ParticleKind::fluid) continue;
      Vec3 g = pressure_gradient(i, p.position, p_pos, p.body[i] < 0);
      const double cap = def.predictor_limit * p.density[i] * accel.norm();
      if (g.norm() > cap) g *= cap > 0 ? cap / g.norm() : 0.0;  // no body force: no predictor
      grad_old[i] = g;
    }
  }
}

// max over the rows of sum_{j != i} |a_ij| / a_ii: 0 for an empty matrix, 1 (not dominant) for a
// row without a positive diagonal.
double Scene::Impl::diagonal_share(const solver::SparseMatrix& A) const {
  const long m = A.rows();
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (long r = 0; r < m; ++r) {
    double off = 0, diag = 0;
    for (int e = outer[r]; e < outer[r + 1]; ++e) {
      if (inner[e] == r) diag = val[e];
      else off += std::abs(val[e]);
    }
    worst = std::max(worst, diag > 0 ? off / diag : 1.0);
  }
  return worst;
}

// (rho_i/dt)(u*_i - u_i) - [div(eta grad u*)]_i = rho_i (g + f) + slip forces; one matrix, three
// right-hand sides. Pair viscosity by the two-phase rule (harmonic mean between free particles);
// boundary neighbours of no-slip walls carry the wall velocity into the right-hand side (not
// through a wall: occluded pairs, the far face of a thin wall, are left out);
// free-slip and Murata walls stay out of the Laplacian, a Murata wall acting through its slip
// stress (Eq. 18) on the first fluid row instead. No-slip bars act through the bar term of their
// geometry (scc/mps/bar.hpp), not through their particles.
int Scene::Impl::solve_viscosity(double dt, StepReport& rep) {
  const double l0 = def.spacing;
  const double re = def.re_laplacian * l0;
  const double c = 2.0 * def.dim / (lc.lambda * lc.n0_laplacian);
  const std::size_t n = p.size();
  unknown.assign(n, -1);
  std::vector<std::int32_t>& rows = system.rows;
  rows.clear();
  rows.reserve(fluid_count);
  for (std::size_t i = 0; i < n; ++i)
    if (p.kind[i] == ParticleKind::fluid) {
      unknown[i] = static_cast<std::int32_t>(rows.size());
      rows.push_back(static_cast<std::int32_t>(i));
    }
  const long m = static_cast<long>(rows.size());
  const Vec3 accel = def.gravity + def.body_force;

  // Nearest first-layer particle of a Murata wall, for the slip stress.
  if (any_murata) {
    slip_wall.assign(n, -1);
#pragma omp parallel for schedule(static)
    for (long r = 0; r < m; ++r) {
      const auto i = rows[r];
      slip_wall[i] = nearest_wall(i, [&](const WallState& w) { return w.def.slip == WallSlip::murata; });
    }
  }

  compute_predictor();

  // The viscosity of each row's no-slip wall and bar terms. A free particle: its own. An EP of a
  // rigid cluster: the kernel-weighted mean of its mortar neighbours' (free fluid particles), since
  // a CA meets a wall or a bar through the mortar film between them, as a mortar particle meets
  // an EP (the pair rule's 2 eta_m); its own law, the CA-assembly law, describes CA against CA.
  // Without mortar neighbours (CA packed against the wall) it keeps its own (docs/method.md,
  // "Two-phase pairs").
  wall_viscosity.assign(p.viscosity.begin(), p.viscosity.end());
  if (!bodies.empty()) {
#pragma omp parallel for schedule(static)
    for (long r = 0; r < m; ++r) {
      const auto i = rows[r];
      if (p.body[i] < 0) continue;
      double sw = 0, se = 0;
      for (auto j : nbr.of(i)) {
        if (p.kind[j] != ParticleKind::fluid || p.body[j] >= 0) continue;
        const double w = weight(domain.delta(p.position[i], p.position[j]).norm(), re);
        sw += w;
        se += w * p.viscosity[j];
      }
      if (sw > 0) wall_viscosity[i] = se / sw;
    }
  }

  LinearSystem& sys = system;
  begin_rows(sys, row_caps().fluid, 3);
  int* outer = sys.A.outerIndexPtr();
  int* inner = sys.A.innerIndexPtr();
  double* val = sys.A.valuePtr();
  Eigen::MatrixXd& B = sys.B;
  Eigen::MatrixXd& X = sys.X;
#pragma omp parallel
  for (int chunk = omp_get_thread_num(); chunk < sys.chunks; chunk += omp_get_num_threads()) {
    int at = sys.chunk_base[chunk];
    for (long r = sys.chunk_row[chunk]; r < sys.chunk_row[chunk + 1]; ++r) {
      const auto i = rows[r];
      outer[r] = at;
      const double eta_i = p.viscosity[i];
      double diag = p.density[i] / dt;
      Vec3 rhs = p.density[i] * (p.velocity[i] / dt + accel);
      if (!grad_old.empty()) rhs -= grad_old[i];
      int diag_at = -1;
      for (auto j : nbr.of(i)) {
        const Vec3 rij = domain.delta(p.position[i], p.position[j]);
        const double w = weight(rij.norm(), re);
        if (unknown[j] >= 0) {
          if (w == 0) continue;
          if (diag_at < 0 && j > i) diag_at = at++;  // keep column indices sorted
          // Two-phase pair rule (rheology/pair_viscosity.hpp, docs/method.md "Two-phase pairs"):
          // mortar-mortar and EPs of two different CA take the harmonic mean of their own laws'
          // viscosities, members of one body rigid_viscosity_factor times it, a mortar particle
          // next to an EP 2 eta_mortar (a no-slip surface midway).
          const double eta_ij = rheology::pair_viscosity(eta_i, p.body[i], p.viscosity[j], p.body[j]);
          const double a = c * eta_ij * w;
          diag += a;
          inner[at] = unknown[j];
          val[at] = -a;
          ++at;
        } else if (w > 0 && is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip == WallSlip::no_slip &&
                   !bar_particle(j) && !occluded(i, j, rij)) {
          const double a = c * wall_viscosity[i] * w * noslip_beta(i, j, rij);
          diag += a;
          rhs += a * p.velocity[j];
        }
      }
      if (diag_at < 0) diag_at = at++;
      // Bars: the bar term from the distance to each axis (stages/bars.cpp) in place of the sum
      // over the bar's particles, which the loop above left out.
      if (!bar_kernels.empty()) add_bar_terms(i, diag, rhs);
      if (any_murata && slip_wall[i] >= 0) {
        const auto j = slip_wall[i];
        const WallDef& wd = walls[p.wall[j]].def;
        const Vec3& nrm = p.normal[j];
        const Vec3 rel = p.velocity[i] - p.velocity[j];
        const double v_t = (rel - rel.dot(nrm) * nrm).norm();
        // Regularised Eq. 18, lagged coefficient, implicit in u*: below v_c it sticks.
        const double v_c = 1e-4;  // m/s
        const double k = (wd.slip_viscosity + wd.slip_yield / std::max(v_t, v_c)) / l0;
        diag += k;
        const Vec3 uw = p.velocity[j];
        // The normal component is left free: its share of k carries the velocity the particle gets
        // without the friction (explicit: old velocity, body force and the predictor's pressure).
        Vec3 u_free = p.velocity[i] + dt * accel;
        if (!grad_old.empty()) u_free -= (dt / p.density[i]) * grad_old[i];
        rhs += k * (uw - uw.dot(nrm) * nrm + u_free.dot(nrm) * nrm);
      }
      inner[diag_at] = static_cast<int>(r);
      val[diag_at] = diag;
      B.row(r) = rhs.transpose();
      // Initial guess: u^n, or in a Picard pass the last pass's u*.
      X.row(r) = (viscous_warm_start ? p.u_star[i] : p.velocity[i]).transpose();
    }
    sys.chunk_end[chunk] = at;
  }
  end_rows(sys);
  solver::SparseMatrix& A = sys.A;
  solver::LinearSolver& solver = viscous_pass_solver && viscosity_solver_pass ? *viscosity_solver_pass : *viscosity_solver;
  // Rigid clusters: their members' couplings are rigid_viscosity_factor (1e3) times stiffer than
  // the rest, which is what slows plain Jacobi-CG down (2,000+ iterations at 10 mm); block Jacobi
  // on each cluster takes that stiffness out of the iteration (docs/method.md, "Two-phase pairs").
  std::vector<int> group;
  if (!bodies.empty()) {
    group.resize(m);
    for (long r = 0; r < m; ++r) group[r] = p.body[rows[r]];
  }
  solver.set_row_groups(std::move(group));
  // A diagonally dominant system (a thin fluid: rho/dt outweighs eta/l0^2) has no smooth slow
  // modes for the coarse space to take: Jacobi-CG meets the tolerance in a few iterations, and
  // the two-level set-up (A Z, the coarse Cholesky) would cost more than the solve. Measured
  // (session 24): the 59k water dam break 8.4e-5; concrete No. 1's L-box 0.996 at 25 mm and
  // 0.998 at 10 mm (its pre-yield rows), which keeps it.
  std::vector<int> cells = coarse_cells(rows);
  if (!cells.empty() && diagonal_share(A) < def.coarse_dominance) cells.clear();
  solver.set_coarse_cells(std::move(cells));
  const auto res = solver.solve(A, B, X, "viscosity");
  rep.viscosity_iterations = res.iterations;
  rep.viscosity_residual = res.residual;
  for (long r = 0; r < m; ++r) {
    p.u_star[rows[r]] = X.row(r).transpose();
    if (def.dim == 2) p.u_star[rows[r]].z() = 0;
  }
  return res.iterations;
}

}  // namespace scc
