// One I-MPS time step (docs/method.md, section "time step"):
//   neighbours -> rheology (effective viscosity) -> implicit viscosity -> prediction ->
//   collision guard -> number density and free surface -> implicit PPE -> correction.
#include <omp.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "scene_impl.hpp"

namespace scc {
namespace {

using mps::weight;
inline bool is_boundary(ParticleKind k) { return k != ParticleKind::fluid; }

// Copy a CSR assembled in plain arrays into an Eigen row-major matrix (inner indices sorted).
void to_eigen(std::size_t n, const std::vector<int>& outer, const std::vector<int>& inner,
              const std::vector<double>& val, solver::SparseMatrix& A) {
  A.resize(static_cast<int>(n), static_cast<int>(n));
  A.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A.innerIndexPtr());
  std::copy(val.begin(), val.end(), A.valuePtr());
}

}  // namespace

// Row offsets of a CSR matrix over the unknowns `rows`: the diagonal plus one entry per unknown
// neighbour within re (weights > 0) at positions pos.
std::vector<int> Scene::Impl::row_offsets(const std::vector<std::int32_t>& rows, const std::vector<Vec3>& pos,
                                          double re) const {
  const long m = static_cast<long>(rows.size());
  std::vector<int> outer(m + 1, 0);
#pragma omp parallel for schedule(static)
  for (long r = 0; r < m; ++r) {
    const auto i = rows[r];
    int cnt = 1;
    for (auto j : nbr.of(i))
      if (unknown[j] >= 0 && weight(domain.delta(pos[i], pos[j]).norm(), re) > 0) ++cnt;
    outer[r + 1] = cnt;
  }
  for (long r = 0; r < m; ++r) outer[r + 1] += outer[r];
  return outer;
}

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
        p.active[i] = !((x.array() >= b.lo.array()).all() && (x.array() <= b.hi.array()).all());
      }
    }
  }
}

double Scene::Impl::choose_dt() const {
  double umax = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) umax = std::max(umax, p.velocity[i].norm());
  for (const auto& w : walls) umax = std::max(umax, w.velocity.norm());
  double dt = std::min(def.dt_max, clock.dt_limit);
  if (umax > 0) dt = std::min(dt, def.courant * def.spacing / umax);
  // At rest (the first step) the velocity limit says nothing and dt_max alone would rule: bound dt
  // also by the acceleration, dt <= courant sqrt(l0 / |a|): a particle starting from rest moves at
  // most courant^2 l0 in one step (docs/stability.md). No effect while dt_max is below it (defaults).
  const double acc = (def.gravity + def.body_force).norm();
  if (acc > 0) dt = std::min(dt, def.courant * std::sqrt(def.spacing / acc));
  if (dt < def.dt_min) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "time step %.3g s fell below dt_min = %.3g s at t = %.6g s (max speed %.3g m/s)",
                  dt, def.dt_min, clock.time, umax);
    throw NumericalError(buf);
  }
  return dt;
}

// Strain rate from the velocity gradient (corrective-matrix MPS gradient), normal stress from the
// clamped, neighbour-averaged pressure, and the effective viscosity of each particle's law.
void Scene::Impl::compute_rheology(double dt) {
  const double re = def.re_density * def.spacing;
  const int dim = def.dim;
  const double n0 = lc.n0_density;
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    Mat3 S = Mat3::Zero(), M = Mat3::Zero();
    double sw = 0, swp = 0;
    for (auto j : nbr.of(i)) {
      if (is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip != WallSlip::no_slip) continue;
      const Vec3 r = domain.delta(p.position[i], p.position[j]);
      const double d2 = r.squaredNorm();
      const double w = weight(std::sqrt(d2), re);
      if (w == 0) continue;
      const Vec3 du = p.kind[j] == ParticleKind::fluid ? Vec3(p.velocity[j] - p.velocity[i])
                                                       : Vec3(noslip_beta(i, j, r) * (p.velocity[j] - p.velocity[i]));
      S += (w / d2) * du * r.transpose();
      M += (w / d2) * r * r.transpose();
      if (p.kind[j] == ParticleKind::fluid) {
        sw += w;
        swp += w * std::max(p.pressure[j], 0.0);
      }
    }
    if (dim == 2) M(2, 2) = 1;
    Mat3 G;
    // Corrective matrix where the neighbourhood is well spread; plain MPS gradient otherwise.
    const double det = M.determinant();
    const double det_ideal = std::pow(n0 / dim, dim);
    if (std::abs(det) > 1e-3 * det_ideal) G = S * M.inverse();
    else G = (dim / n0) * S;
    const Mat3 D = 0.5 * (G + G.transpose());
    const double gd = std::sqrt(2.0 * D.cwiseProduct(D).sum());
    p.shear_rate[i] = gd;
    rheology::PointState st;
    st.shear_rate = gd;
    st.shear_strain = p.shear_strain[i];
    if (need_normal_stress) {
      st.normal_stress = (std::max(p.pressure[i], 0.0) + swp) / (1.0 + sw);
      if (!restraints.empty()) st.normal_stress = std::max(0.0, st.normal_stress + restraint_stress(i, dt));
      p.normal_stress[i] = st.normal_stress;
    }
    const auto r = rheology::evaluate(materials[p.material[i]].law, st);
    p.viscosity[i] = r.viscosity;
    p.preyield_viscosity[i] = r.preyield_viscosity;
    p.branch[i] = static_cast<std::int8_t>(r.branch);
  }
}

namespace {
double distance_to_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * ab)).norm();
}
}  // namespace

// The shear strain counts from the moment the particle enters the interval of a bar set and is
// reset when it leaves; the stress acts only inside. With several sets the first that holds the
// particle applies.
double Scene::Impl::restraint_stress(std::size_t i, double dt) {
  const Vec3& x = p.position[i];
  for (const auto& r : restraints)
    for (const auto& bar : r.bars)
      if (distance_to_segment(x, bar.a, bar.b) < r.reach) {
        p.restraint_strain[i] += p.shear_rate[i] * dt;
        return rheology::restraint_stress(r.law, p.restraint_strain[i]);
      }
  p.restraint_strain[i] = 0;
  return 0;
}

// (rho_i/dt)(u*_i - u_i) - [div(eta grad u*)]_i = rho_i (g + f) + slip forces; one matrix, three
// right-hand sides. Harmonic-mean pair viscosity; boundary neighbours of no-slip walls carry the
// wall velocity into the right-hand side; free-slip and Murata walls stay out of the Laplacian, a
// Murata wall acting through its slip stress (Eq. 18) on the first fluid row instead.
int Scene::Impl::solve_viscosity(double dt, StepReport& rep) {
  const double l0 = def.spacing;
  const double re = def.re_laplacian * l0;
  const double c = 2.0 * def.dim / (lc.lambda * lc.n0_laplacian);
  const std::size_t n = p.size();
  unknown.assign(n, -1);
  std::vector<std::int32_t> rows;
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

  // Pressure predictor: u* carries -(dt/rho) grad p^n, so that a resting, very viscous fluid is
  // held by its pressure and not by viscous stresses at the walls (the splitting error of the plain
  // scheme grows with dt eta / (rho L^2), docs/method.md). The PPE stays memoryless (it sees the
  // velocity without this gradient), so p^n is fed back only through the viscous solve; to keep
  // that loop from amplifying local pressure noise (seen at the L-box gate corner) the predictor
  // takes the compressive part max(p, 0), the repulsive p_hat_min gradient, and at most
  // 2 rho |g + f| of it (hydrostatic support needs rho |g + f|).
  grad_old.clear();
  if (def.incremental_pressure) {
    grad_old.assign(n, Vec3::Zero());
    std::vector<double> p_pos(n);
    for (std::size_t i = 0; i < n; ++i) p_pos[i] = std::max(p.pressure[i], 0.0);
#pragma omp parallel for schedule(static)
    for (long r = 0; r < m; ++r) {
      const auto i = rows[r];
      Vec3 g = pressure_gradient(i, p.position, p_pos, p.body[i] < 0);
      const double cap = 2.0 * p.density[i] * accel.norm();
      if (g.norm() > cap) g *= cap > 0 ? cap / g.norm() : 0.0;  // no body force: no predictor
      grad_old[i] = g;
    }
  }

  const std::vector<int> outer = row_offsets(rows, p.position, re);
  std::vector<int> inner(outer[m]);
  std::vector<double> val(outer[m]);
  Eigen::MatrixXd B(m, 3), X(m, 3);
#pragma omp parallel for schedule(static)
  for (long r = 0; r < m; ++r) {
    const auto i = rows[r];
    const double eta_i = p.viscosity[i];
    double diag = p.density[i] / dt;
    Vec3 rhs = p.density[i] * (p.velocity[i] / dt + accel);
    if (!grad_old.empty()) rhs -= grad_old[i];
    int at = outer[r];
    int diag_at = -1;
    for (auto j : nbr.of(i)) {
      const double w = weight(domain.delta(p.position[i], p.position[j]).norm(), re);
      if (unknown[j] >= 0) {
        if (w == 0) continue;
        if (diag_at < 0 && j > i) diag_at = at++;  // keep column indices sorted
        // Members of rigid bodies count rigid_viscosity_factor times stiffer in the pair mean: the
        // body does not deform within the step (else it flows like a drop and the PMS averaging
        // after the step leaves it too little drag: a settling aggregate as viscous as its mortar
        // sank 29 % too fast, docs/validation.md), and against fluid the harmonic mean then tends
        // to 2 eta_fluid, the no-slip surface midway between the particles.
        const double ei = p.body[i] >= 0 ? rigid_viscosity_factor * eta_i : eta_i;
        const double ej = p.body[j] >= 0 ? rigid_viscosity_factor * p.viscosity[j] : p.viscosity[j];
        const double eta_ij = 2.0 * ei * ej / (ei + ej);
        const double a = c * eta_ij * w;
        diag += a;
        inner[at] = unknown[j];
        val[at] = -a;
        ++at;
      } else if (w > 0 && is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip == WallSlip::no_slip) {
        const double a = c * eta_i * w * noslip_beta(i, j, domain.delta(p.position[i], p.position[j]));
        diag += a;
        rhs += a * p.velocity[j];
      }
    }
    if (diag_at < 0) diag_at = at++;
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
    X.row(r) = p.velocity[i].transpose();
  }
  solver::SparseMatrix A;
  to_eigen(m, outer, inner, val, A);
  const auto res = viscosity_solver->solve(A, B, X, "viscosity");
  rep.viscosity_iterations = res.iterations;
  rep.viscosity_residual = res.residual;
  for (long r = 0; r < m; ++r) {
    p.u_star[rows[r]] = X.row(r).transpose();
    if (def.dim == 2) p.u_star[rows[r]].z() = 0;
  }
  return res.iterations;
}

// Pairs closer than collision_distance * l0 that still approach each other exchange momentum
// (restitution e); boundary particles act as infinitely heavy. Each particle computes its own
// change from the old velocities, so the result does not depend on the loop order.
int Scene::Impl::collision_guard(double dt, std::vector<Vec3>& pos, std::vector<Vec3>& vel) {
  const double dc = def.collision_distance * def.spacing;
  if (dc <= 0) return 0;
  const double e = def.collision_restitution;
  const long n = static_cast<long>(p.size());
  std::vector<Vec3> du(p.size(), Vec3::Zero());
  int count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    for (auto j : nbr.of(i)) {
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
      du[i] -= (1.0 + e) * share * vn * en;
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
// front of the first-layer particles, along their normals.
int Scene::Impl::surface_guard() {
  const double l0 = def.spacing;
  const double h_min = 0.3 * l0;
  const long n = static_cast<long>(p.size());
  int count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    // Moving walls are left out: the edge of a lifting gate pushed fluid into the floor.
    const std::int32_t jw = nearest_wall(i, [](const WallState& w) { return w.def.surface_guard && !w.motion; });
    if (jw < 0) continue;
    const Vec3& nrm = p.normal[jw];
    const double h = domain.delta(p.position[jw], p.position[i]).dot(nrm) - 0.5 * l0;
    if (h >= h_min) continue;
    p.position[i] += (h_min - h) * nrm;
    const double vn = (p.velocity[i] - p.velocity[jw]).dot(nrm);
    if (vn < 0) p.velocity[i] -= vn * nrm;
    ++count;
  }
  return count;
}

// Number density at the predicted positions and the free-surface flags: n* < beta n0 and fewer
// than surface_count * N0 neighbours (the second test keeps interior particles with a momentary
// low density from losing their pressure). Wall particles with no fluid within re_laplacian take
// no part in the PPE (flagged as surface).
void Scene::Impl::free_surface() {
  const double re = def.re_density * def.spacing;
  const double re_l = def.re_laplacian * def.spacing;
  const double n0 = lc.n0_density;
  const double beta = def.surface_beta;
  const double cmin = def.surface_count * lc.count0;
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] == ParticleKind::dummy || !p.active[i]) {
      p.surface[i] = 0;
      p.number_density[i] = 0;
      continue;
    }
    double nd = 0;
    int cnt = 0;
    bool fluid_near = p.kind[i] == ParticleKind::fluid;
    for (auto j : nbr.of(i)) {
      const double d = domain.delta(p.r_star[i], p.r_star[j]).norm();
      const double w = weight(d, re);
      if (w > 0) { nd += w; ++cnt; }
      if (!fluid_near && p.kind[j] == ParticleKind::fluid && d < re_l) fluid_near = true;
    }
    p.number_density[i] = nd;
    p.surface[i] = !fluid_near || (nd < beta * n0 && cnt < cmin);
  }
}

// PPE with the mixed source of Tanaka and Masunaga (2010):
//   (1/rho) lap p - alpha p / dt^2 = (1 - gamma) div u* / dt - gamma (n* - n0) / (n0 dt^2)
// arithmetic-mean pair density, p = 0 on the free surface, wall particles as unknowns; for a
// particle with a free-surface neighbour within re_density, n* - n0 is replaced by max(n* - n0, 0).
void Scene::Impl::solve_pressure(double dt, StepReport& rep) {
  const double l0 = def.spacing;
  const double re_l = def.re_laplacian * l0;
  const double re_d = def.re_density * l0;
  const double c = 2.0 * def.dim / (lc.lambda * lc.n0_laplacian);
  const double gd = def.dim / lc.n0_density;
  const double gamma = def.density_weight;
  const double n0 = lc.n0_density;
  const std::size_t n = p.size();
  unknown.assign(n, -1);
  std::vector<std::int32_t> rows;
  int surface = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i] || p.kind[i] == ParticleKind::dummy) continue;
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
  auto vel = [&](std::int32_t j) -> Vec3 {
    if (p.kind[j] != ParticleKind::fluid) return p.velocity[j];
    if (predictor) return p.u_star[j] + (dt / p.density[j]) * grad_old[j];
    return p.u_star[j];
  };
  const std::vector<int> outer = row_offsets(rows, p.r_star, re_l);
  std::vector<int> inner(outer[m]);
  std::vector<double> val(outer[m]);
  Eigen::MatrixXd B(m, 1), X(m, 1);
  bool dirichlet = false;
  const double alpha = def.compressibility / (dt * dt);
#pragma omp parallel for schedule(static) reduction(|| : dirichlet)
  for (long r = 0; r < m; ++r) {
    const auto i = rows[r];
    double diag = alpha;
    double div = 0;
    bool near_surface = false;
    int at = outer[r];
    int diag_at = -1;
    for (auto j : nbr.of(i)) {
      if (!p.active[j]) continue;
      const Vec3 rij = domain.delta(p.r_star[i], p.r_star[j]);
      const double d = rij.norm();
      const double wd = weight(d, re_d);
      if (wd > 0) {
        div += (vel(j) - vel(i)).dot(rij) * wd / (d * d);
        near_surface = near_surface || (p.surface[j] && p.kind[j] == ParticleKind::fluid);
      }
      if (p.kind[j] == ParticleKind::dummy) continue;
      const double w = weight(d, re_l);
      if (w == 0) continue;
      const double a = c * w * 2.0 / (p.density[i] + p.density[j]);
      diag += a;
      if (unknown[j] >= 0) {
        if (diag_at < 0 && j > i) diag_at = at++;
        inner[at] = unknown[j];
        val[at] = -a;
        ++at;
      } else {
        dirichlet = true;  // neighbour on the free surface: p_j = 0
      }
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
  solver::SparseMatrix A;
  to_eigen(m, outer, inner, val, A);
  if (!dirichlet && alpha == 0) {
    // A closed, completely filled container: the pressure is fixed up to a constant. A tiny
    // compressibility pins it without changing the solution noticeably.
    const double eps = 1e-10 * A.diagonal().maxCoeff();
    for (long r = 0; r < m; ++r) A.coeffRef(r, r) += eps;
  }
  const auto res = pressure_solver->solve(A, B, X, "pressure");
  rep.pressure_iterations = res.iterations;
  rep.pressure_residual = res.residual;
  for (std::size_t i = 0; i < n; ++i) p.pressure[i] = unknown[i] >= 0 ? X(unknown[i], 0) : 0.0;
}

// u = u* - (dt / rho_i) grad p; r = r* + dt (u - u*). The gradient (docs/method.md, step 9):
// where particle i is not next to the free surface and its neighbourhood is well spread, the
// first-order consistent gradient G = M^-1 (d/n0) sum (p_j - p_i) r_ij w_ij / r_ij^2, with the
// moment matrix M = (d/n0) sum r_ij r_ij^T w_ij / r_ij^2 (exact for any linear field, so the
// hydrostatic pressure exerts no force on a disordered particle arrangement), plus, if `repulsive`,
// the anti-clustering term -q (d/n0) sum r_ij w_ij / r_ij^2 with q = min_j (p_j - p_i - G.r_ij) <= 0,
// the largest drop of the pressure below its linear fit (zero for a linear field). Elsewhere the
// MPS gradient with p_hat_i = min of the neighbourhood pressure (repulsive) or p_i.
Vec3 Scene::Impl::pressure_gradient(std::size_t i, const std::vector<Vec3>& pos, const std::vector<double>& pr,
                                     bool repulsive) const {
  const double re = def.re_density * def.spacing;
  const double c = def.dim / lc.n0_density;
  auto take = [&](std::int32_t j) { return p.kind[j] != ParticleKind::dummy && p.active[j]; };
  bool near_surface = p.surface[i] != 0;
  Mat3 M = Mat3::Zero();
  Vec3 b = Vec3::Zero(), s = Vec3::Zero();
  double pmin = pr[i];
  for (auto j : nbr.of(i)) {
    if (!take(j)) continue;
    const Vec3 r = domain.delta(pos[i], pos[j]);
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w == 0) continue;
    near_surface = near_surface || (p.kind[j] == ParticleKind::fluid && p.surface[j]);
    M += (w / d2) * r * r.transpose();
    b += (w / d2) * (pr[j] - pr[i]) * r;
    s += (w / d2) * r;
    pmin = std::min(pmin, pr[j]);
  }
  M *= c;
  if (def.dim == 2) M(2, 2) = 1;
  // Well spread: det M at least a tenth of an ideal lattice's (M = I there).
  if (!near_surface && std::abs(M.determinant()) > 0.1) {
    Vec3 G = M.inverse() * (c * b);
    if (def.dim == 2) G.z() = 0;
    if (!repulsive) return G;
    double q = 0;
    for (auto j : nbr.of(i)) {
      if (!take(j)) continue;
      const Vec3 r = domain.delta(pos[i], pos[j]);
      if (weight(r.norm(), re) > 0) q = std::min(q, pr[j] - pr[i] - G.dot(r));
    }
    Vec3 g = G - q * c * s;
    if (def.dim == 2) g.z() = 0;
    return g;
  }
  const double phat = repulsive ? pmin : pr[i];
  return c * (b + (pr[i] - phat) * s);
}

void Scene::Impl::correct(double dt) {
  const long n = static_cast<long>(p.size());
  const bool incremental = !grad_old.empty();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    // Members of a rigid body need no anti-clustering term: they cannot cluster.
    Vec3 g = pressure_gradient(i, p.r_star, p.pressure, p.body[i] < 0);
    // Pressure predictor: u* already holds -(dt/rho) grad p^n; replace it by the new gradient.
    if (incremental) g -= grad_old[i];
    Vec3 u = p.u_star[i] - (dt / p.density[i]) * g;
    if (def.dim == 2) u.z() = 0;
    p.velocity[i] = u;
    p.position[i] = p.r_star[i] + dt * (u - p.u_star[i]);
    domain.wrap(p.position[i]);
  }
}

void Scene::Impl::check_state() const {
  const double tol = 2 * def.spacing;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    bool below = false;
    if (const int k = outside_bounds(p.position[i], tol, below); k >= 0) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "step %ld (t = %.6g s): fluid particle %zu of material '%s' at ", clock.steps, clock.time, i,
                    materials[p.material[i]].name.c_str());
      throw NumericalError(std::string(buf) + format_vec(p.position[i]) +
                           " has left the formwork (beyond the boundary particles on " + "xyz"[k] +
                           (below ? " below " : " above ") + format_number(below ? bounds.lo[k] : bounds.hi[k]) +
                           " m): it leaked through a wall or over its top; refine the spacing, raise the walls or lower courant");
    }
    const double s = p.velocity[i].norm();
    if (!std::isfinite(s) || !p.position[i].allFinite() || s > def.max_speed) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "step %ld (t = %.6g s): fluid particle %zu of material '%s' at ", clock.steps, clock.time,
                    i, materials[p.material[i]].name.c_str());
      throw NumericalError(std::string(buf) + format_vec(p.position[i]) + " has velocity " + format_vec(p.velocity[i]) +
                           (std::isfinite(s) ? " above max_speed" : " (not finite)") +
                           "; the step is unstable: lower dt_max or courant, or check the material constants");
    }
  }
}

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
  s.save_state(s.undo);
  double dt = s.choose_dt();
  int rejected = 0;
  while (true) {
    try {
      StepReport rep = s.advance(dt);
      rep.rejected = rejected;
      s.clock.rejected += rejected;
      s.clock.dt_limit = std::min(s.def.dt_max, s.clock.dt_limit * s.def.dt_growth);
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
  if (rejected >= def.max_retries || next < def.dt_min) {
    if (rejected == 0) throw;
    const std::string note = " (the step was rejected " + std::to_string(rejected + 1) + " times, dt down to " +
                             format_number(dt) + " s)";
    if (const auto* se = dynamic_cast<const SolverError*>(&e)) throw SolverError(se->what() + note, se->iterations, se->residual);
    throw NumericalError(e.what() + note);
  }
  ++rejected;
  if (progress_warnings)
    std::fprintf(stderr, "step %ld rejected at t = %.6g s with dt = %.3g s (%s); retrying with dt = %.3g s\n",
                 clock.steps + 1, clock.time, dt, e.what(), next);
  dt = next;
  clock.dt_limit = next;
}

StepReport Scene::Impl::advance(double dt) {
  Impl& s = *this;
  StepReport rep;
  double t0 = omp_get_wtime();
  if (s.any_motion) s.update_walls(s.clock.time + dt, dt);  // fixed walls: no moving-wall stage

  const long n = static_cast<long>(s.p.size());
  // Fluid particles get neighbour lists; wall particles only when fluid is within reach of them
  // (walls far from the concrete take no part in the step).
  std::vector<std::uint8_t> query(n), target(n), walls_near(n);
  for (long i = 0; i < n; ++i) {
    target[i] = s.p.active[i];
    query[i] = s.p.active[i] && s.p.kind[i] == ParticleKind::fluid;
    walls_near[i] = s.p.active[i] && s.p.kind[i] == ParticleKind::wall;
  }
  const double skin = 0;  // pairs that come within re during the step are left out (< 0.2 l0 motion)
  const double radius = std::max(s.def.re_laplacian, s.def.re_density) * s.def.spacing + skin;
  s.nbr.build(s.p.position, query, target, radius, s.domain, walls_near);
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
  if (s.need_rheology) s.compute_rheology(dt);
  double t2 = omp_get_wtime();
  rep.t_rheology = t2 - t1;

  s.solve_viscosity(dt, rep);
  double t3 = omp_get_wtime();
  rep.t_viscosity = t3 - t2;

  for (long i = 0; i < n; ++i) {
    if (s.p.kind[i] == ParticleKind::fluid) s.p.r_star[i] = s.p.position[i] + dt * s.p.u_star[i];
    else s.p.r_star[i] = s.p.position[i];
  }
  rep.collisions = s.collision_guard(dt, s.p.r_star, s.p.u_star);
  s.free_surface();
  double t4 = omp_get_wtime();
  s.solve_pressure(dt, rep);
  double t5 = omp_get_wtime();
  rep.t_pressure = t5 - t4;
  s.correct(dt);
  // Again after the pressure correction, which can push a particle through a wall in one step.
  rep.collisions += s.collision_guard(dt, s.p.position, s.p.velocity);
  rep.collisions += s.surface_guard();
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
