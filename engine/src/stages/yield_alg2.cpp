// Stage: the augmented-Lagrangian yield step ALG2 (Fortin and Glowinski 1983; Glowinski and
// Le Tallec 1989) for Bingham materials, in place of the bi-viscosity law's single viscous solve.
// Reads position, velocity, the wall poses and the predictor's grad p^n; writes u_star (scratch)
// and advances the multiplier (state: yield_multiplier_d, yield_multiplier_s), the yield part of
// the stress.
//
// Bingham: tau = eta_p eps + tau_y eps/|eps| where eps != 0, |tau - eta_p eps| <= tau_y where
// eps = 0 (eps = grad u + grad u^T deviatoric, |a| = sqrt(a:a/2), so that |eps| = gamma_dot in
// simple shear). With gamma ~ eps(u), multiplier lambda and augmentation r, per iteration:
//   (A1) (rho/dt) u - eta_p Lap u - r div eps(u) = rho (u^n/dt + g + f) - grad p^n
//        + div(lambda - r gamma)
//   (A2) T = lambda + r eps(u);  gamma = 0 if |T| <= tau_y, else (1 - tau_y/|T|) T / r
//   (A3) lambda <- lambda + r (eps(u) - gamma)
// eps is the rheology stage's corrected gradient (stages/rheology_stage.cpp), div its negative
// adjoint: <div T, v> = -sum_k V T_k : grad_h v_k, which for P_k = T_k M_k^-1 reads
//   (div T)_i = d/n0 sum_j w_ij/|r_ij|^2 (P_i + P_j) r_ij     (wall particle j: beta_ij P_i),
// exact for a linear T inside the fluid and traction-free at the free surface.
#include <cmath>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "scc/rheology/bingham.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

namespace {
double tensor_norm(const Mat3& a) { return std::sqrt(0.5 * a.cwiseProduct(a).sum()); }

Mat3 deviator(const Mat3& e, int dim) {
  Mat3 d = e;
  const double tr = e.trace() / dim;
  for (int k = 0; k < dim; ++k) d(k, k) -= tr;
  return d;
}
// (A2): gamma = (1 - tau_y/|T|) T / r where |T| > tau_y, else 0.
Mat3 relaxed_strain(const Mat3& T, double tau_y, double r) {
  const double t = tensor_norm(T);
  return t > tau_y ? Mat3((1.0 - tau_y / t) / r * T) : Mat3::Zero();
}

Mat3 unpack_symmetric(const Vec3& d, const Vec3& s) {
  Mat3 a;
  a << d.x(), s.x(), s.z(), s.x(), d.y(), s.y(), s.z(), s.y(), d.z();
  return a;
}

void pack_symmetric(const Mat3& a, Vec3& d, Vec3& s) {
  d = Vec3(a(0, 0), a(1, 1), a(2, 2));
  s = Vec3(0.5 * (a(0, 1) + a(1, 0)), 0.5 * (a(1, 2) + a(2, 1)), 0.5 * (a(0, 2) + a(2, 0)));
}
// The step's pair coefficients (positions do not move during the step): for each fluid row the
// strain pairs of strain_tensor_of, eps_i = dev(G + G^T), G = sum_k du_k a_k^T with
// du_k = u_j - u_i (fluid j) or c_k (u_w - u_i) (wall j, c_k = beta), a_k = d/n0 w/r^2 M_i^-1 r_ij;
// b_k = d/n0 w/r^2 M_j^-1 r_ij for a fluid j, so that (div T)_i = T_i A_i + sum_k T_j b_k with
// A_i = sum_k c_k a_k (the negative adjoint of eps); and the Laplacian pairs of the viscous step
// (stages/viscosity.cpp: fluid pairs and no-slip wall terms, c_l w beta) with their coefficients.
struct Stencil {
  std::vector<std::size_t> off, loff;
  std::vector<std::int32_t> j, lj;
  std::vector<Vec3> a, b, A;
  std::vector<double> c, lc;
  std::vector<std::uint8_t> wall, lwall;
};
}  // namespace

// eps(u) (deviatoric) at fluid particle i, on the neighbour set of shear_rate_of; minv: the
// M^-1 that the gradient used (the identity where the neighbourhood is degenerate).
Mat3 Scene::Impl::strain_tensor_of(std::size_t i, const std::vector<Vec3>& vel, Mat3* minv, bool walls_move) const {
  const double re = def.re_density * def.spacing;
  Mat3 S = Mat3::Zero();
  mps::MomentMatrix m;
  for (auto j : nbr.near(i)) {
    if (is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip != WallSlip::no_slip) continue;
    const Vec3 r = domain.delta(p.position[i], p.position[j]);
    if (is_boundary(p.kind[j]) && occluded(i, j, r)) continue;
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w == 0) continue;
    const Vec3 du = p.kind[j] == ParticleKind::fluid ? Vec3(vel[j] - vel[i])
                                                     : Vec3(noslip_beta(i, j, r) * ((walls_move ? p.velocity[j] : Vec3::Zero()) - vel[i]));
    S += (w / d2) * du * r.transpose();
    m.add(r, w / d2);
  }
  const Mat3 M = m.normalised(lc.n0_density, def.dim);
  const bool corrected = std::abs(M.determinant()) > mps::well_spread_strain;
  const Mat3 Mi = corrected ? Mat3(M.inverse()) : Mat3::Identity();
  if (minv) *minv = Mi;
  const Mat3 G = (def.dim / lc.n0_density) * S * Mi;
  Mat3 e = G + G.transpose();
  if (def.dim == 2) {
    e.row(2).setZero();
    e.col(2).setZero();
  }
  return deviator(e, def.dim);
}

// The u-step (A1) as a matrix-free conjugate-gradient solve of the exact operator
//   (rho/dt) u - eta_p Lap u - r div eps(u) = rho (u^n/dt + g + f) - grad p^n + div(lambda - r gamma),
// symmetric positive definite (div is eps's negative adjoint), Jacobi-preconditioned; the walls'
// velocities enter through F(0).
void Scene::Impl::yield_alg2(double dt, StepReport& rep) {
  const long n = static_cast<long>(p.size());
  alg2_lambda.resize(n);
  alg2_gamma.assign(n, Mat3::Zero());
  alg2_minv.assign(n, Mat3::Identity());
  alg2_work.assign(n, Mat3::Zero());
  std::vector<double> r_of(n, 0.0), ty_of(n, 0.0), eta_of(n, 0.0);
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    if (!alg2_material[p.material[i]]) throw ConfigError("yield_solver = \"alg2\": every fluid must be a Bingham material with a yield stress (prototype)");
    const auto& b = std::get<rheology::Bingham>(materials[p.material[i]].law);
    r_of[i] = def.alg2_penalty > 0 ? def.alg2_penalty : b.plastic_viscosity;
    ty_of[i] = b.yield_stress;
    eta_of[i] = b.plastic_viscosity;
    p.viscosity[i] = b.plastic_viscosity;
  }
  // The multiplier from its state fields; gamma from (A2) at u^n; M^-1 at this step's positions.
  for (long i = 0; i < n; ++i) {
    if (r_of[i] == 0) continue;
    alg2_lambda[i] = unpack_symmetric(p.yield_multiplier_d[i], p.yield_multiplier_s[i]);
    alg2_gamma[i] = relaxed_strain(alg2_lambda[i] + r_of[i] * strain_tensor_of(i, p.velocity, &alg2_minv[i]), ty_of[i], r_of[i]);
  }
  Stencil st;
  {
    const double re = def.re_density * def.spacing, rl = def.re_laplacian * def.spacing;
    const double cl = 2.0 * def.dim / (lc.lambda * lc.n0_laplacian), k0 = def.dim / lc.n0_density;
    st.off.assign(n + 1, 0);
    st.loff.assign(n + 1, 0);
    st.A.assign(n, Vec3::Zero());
    for (long i = 0; i < n; ++i) {
      st.off[i] = st.j.size();
      st.loff[i] = st.lj.size();
      if (r_of[i] == 0) continue;
      for (auto j : nbr.near(i)) {
        const bool wall = is_boundary(p.kind[j]);
        if (wall && walls[p.wall[j]].def.slip != WallSlip::no_slip) continue;
        const Vec3 r = domain.delta(p.position[i], p.position[j]);
        if (wall && occluded(i, j, r)) continue;
        const double d2 = r.squaredNorm();
        const double w = weight(std::sqrt(d2), re);
        if (w == 0) continue;
        const double c = wall ? noslip_beta(i, j, r) : 1.0;
        const Vec3 a = k0 * (w / d2) * (alg2_minv[i] * r);
        st.j.push_back(static_cast<std::int32_t>(j));
        st.a.push_back(a);
        st.b.push_back(wall ? Vec3::Zero() : Vec3(k0 * (w / d2) * (alg2_minv[j] * r)));
        st.c.push_back(c);
        st.wall.push_back(wall);
        st.A[i] += c * a;
      }
      for (auto j : nbr.of(i)) {
        const Vec3 r = domain.delta(p.position[i], p.position[j]);
        const double w = weight(r.norm(), rl);
        if (w == 0) continue;
        const bool fluid = p.kind[j] == ParticleKind::fluid;
        if (!fluid && !(is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip == WallSlip::no_slip && !bar_particle(j) &&
                        !occluded(i, j, r)))
          continue;
        st.lj.push_back(static_cast<std::int32_t>(j));
        st.lc.push_back(cl * w * (fluid ? 1.0 : noslip_beta(i, j, r)));
        st.lwall.push_back(!fluid);
      }
    }
    st.off[n] = st.j.size();
    st.loff[n] = st.lj.size();
  }
  const int dim = def.dim;
  auto strain = [&](long i, const std::vector<Vec3>& u, bool walls_move) {
    Mat3 G = Mat3::Zero();
    for (std::size_t k = st.off[i]; k < st.off[i + 1]; ++k) {
      const auto j = st.j[k];
      const Vec3 du = st.wall[k] ? Vec3(st.c[k] * ((walls_move ? p.velocity[j] : Vec3::Zero()) - u[i])) : Vec3(u[j] - u[i]);
      G += du * st.a[k].transpose();
    }
    Mat3 e = G + G.transpose();
    if (dim == 2) {
      e.row(2).setZero();
      e.col(2).setZero();
    }
    return deviator(e, dim);
  };
  auto divergence = [&](long i, const std::vector<Mat3>& T) {
    Vec3 f = T[i] * st.A[i];
    for (std::size_t k = st.off[i]; k < st.off[i + 1]; ++k)
      if (!st.wall[k]) f += T[st.j[k]] * st.b[k];
    if (dim == 2) f.z() = 0;
    return f;
  };
  auto laplacian = [&](long i, const std::vector<Vec3>& u, bool walls_move) {
    Vec3 l = Vec3::Zero();
    for (std::size_t k = st.loff[i]; k < st.loff[i + 1]; ++k) {
      const auto j = st.lj[k];
      const Vec3 uj = st.lwall[k] ? (walls_move ? p.velocity[j] : Vec3::Zero()) : u[j];
      l += st.lc[k] * (uj - u[i]);
    }
    return l;
  };
  compute_predictor();
  const Vec3 accel = def.gravity + def.body_force;
  std::vector<Mat3> eps(n, Mat3::Zero());
  // F(u) = (rho/dt) u - eta_p Lap u - r div eps(u) (walls at their velocity).
  auto apply = [&](const std::vector<Vec3>& u, std::vector<Vec3>& out, bool with_inertia, bool walls_move = false) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) eps[i] = r_of[i] * strain(i, u, walls_move);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      out[i] = -eta_of[i] * laplacian(i, u, walls_move) - divergence(i, eps);
      if (with_inertia) out[i] += (p.density[i] / dt) * u[i];
      if (def.dim == 2) out[i].z() = 0;
    }
  };
  std::vector<Vec3> zero(n, Vec3::Zero()), f0(n, Vec3::Zero()), rhs(n, Vec3::Zero()), x(n), rr(n), z(n), d(n), q(n);
  // Wall terms: F(0) with zero fluid velocity (wall particles keep theirs).
  for (long i = 0; i < n; ++i) zero[i] = p.kind[i] == ParticleKind::fluid ? Vec3::Zero() : p.velocity[i];
  apply(zero, f0, false, true);
  std::vector<double> diag(n, 0.0);
  {
    const double re = def.re_laplacian * def.spacing;
    const double c = 2.0 * def.dim / (lc.lambda * lc.n0_laplacian);
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      double sw = 0;
      for (auto j : nbr.of(i)) sw += weight(domain.delta(p.position[i], p.position[j]).norm(), re);
      diag[i] = p.density[i] / dt + (eta_of[i] + r_of[i]) * c * sw;
    }
  }
  int iterations = 0;
  double change = 0;
  std::vector<Vec3> u = p.velocity;
  for (int k = 0; k < def.alg2_iterations; ++k) {
    // (A1)
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) alg2_work[i] = alg2_lambda[i] - r_of[i] * alg2_gamma[i];
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      Vec3 b = p.density[i] * (p.velocity[i] / dt + accel) + divergence(i, alg2_work) - f0[i];
      if (!grad_old.empty()) b -= grad_old[i];
      if (def.dim == 2) b.z() = 0;
      rhs[i] = b;
    }
    for (long i = 0; i < n; ++i) x[i] = p.kind[i] == ParticleKind::fluid ? u[i] : Vec3::Zero();
    apply(x, q, true);
    double rz = 0, bnorm = 0;
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      rr[i] = rhs[i] - q[i];
      z[i] = rr[i] / diag[i];
      d[i] = z[i];
      rz += rr[i].dot(z[i]);
      bnorm += rhs[i].squaredNorm();
    }
    const double tol2 = std::pow(def.solver_tolerance, 2) * bnorm;
    int it = 0;
    for (; it < def.solver_max_iterations; ++it) {
      double r2 = 0;
      for (long i = 0; i < n; ++i)
        if (r_of[i] > 0) r2 += rr[i].squaredNorm();
      if (r2 <= tol2) break;
      apply(d, q, true);
      double dq = 0;
      for (long i = 0; i < n; ++i)
        if (r_of[i] > 0) dq += d[i].dot(q[i]);
      const double alpha = rz / dq;
      double rz1 = 0;
      for (long i = 0; i < n; ++i) {
        if (r_of[i] == 0) continue;
        x[i] += alpha * d[i];
        rr[i] -= alpha * q[i];
        z[i] = rr[i] / diag[i];
        rz1 += rr[i].dot(z[i]);
      }
      const double beta = rz1 / rz;
      rz = rz1;
      for (long i = 0; i < n; ++i)
        if (r_of[i] > 0) d[i] = z[i] + beta * d[i];
    }
    if (it >= def.solver_max_iterations) throw SolverError("ALG2: the u-step's conjugate gradients did not converge", it, 0);
    iterations += it;
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) u[i] = x[i];
    // (A2), (A3)
    change = 0;
#pragma omp parallel for schedule(static) reduction(max : change)
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      const Mat3 e = strain(i, u, true);
      const Mat3 g = relaxed_strain(alg2_lambda[i] + r_of[i] * e, ty_of[i], r_of[i]);
      const Mat3 dl = r_of[i] * (e - g);
      change = std::max(change, tensor_norm(dl));
      alg2_lambda[i] += dl;
      alg2_gamma[i] = g;
    }
  }
  rep.alg2_change = change;
  for (long i = 0; i < n; ++i)
    if (r_of[i] > 0) {
      p.u_star[i] = u[i];
      pack_symmetric(alg2_lambda[i], p.yield_multiplier_d[i], p.yield_multiplier_s[i]);
      p.branch[i] = static_cast<std::int8_t>(tensor_norm(alg2_gamma[i]) > 0 ? rheology::Branch::yielded
                                                                          : rheology::Branch::preyield);
    }
  rep.viscosity_iterations = iterations;
}

}  // namespace scc
