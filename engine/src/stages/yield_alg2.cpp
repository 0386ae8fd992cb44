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
// exact for a linear T inside the fluid and traction-free at the free surface. Stabilisation
// (alg2_stabilisation = theta): (A1) also carries s J u, s = theta r, a jump term that the
// gradient's odd-even null space cannot escape and that vanishes for linear u (docs/rheology.md
// "Session 21"; it is part of the fixed point, consistent to O(l0) for smooth u).
#include <algorithm>
#include <cmath>
#include <functional>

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
// strain pairs of velocity_gradient_of (stages/rheology_stage.cpp), eps_i = dev(G + G^T), G = sum_k du_k a_k^T with
// du_k = u_j - u_i (fluid j) or c_k (u_w - u_i) (wall j, c_k = beta), a_k = d/n0 w/r^2 M_i^-1 r_ij;
// b_k = d/n0 w/r^2 M_j^-1 r_ij for a fluid j, so that (div T)_i = T_i A_i + sum_k T_j b_k with
// A_i = sum_k c_k a_k (the negative adjoint of eps); and the Laplacian pairs of the viscous step
// (stages/viscosity.cpp: fluid pairs and no-slip wall terms, c_l w beta) with their coefficients.
struct Stencil {
  std::vector<std::size_t> off, loff;
  std::vector<std::int32_t> j, lj;
  std::vector<Vec3> a, b, A, lr;
  std::vector<double> c, lc;
  std::vector<std::uint8_t> wall, lwall;
};
}  // namespace

// The u-step (A1) as a matrix-free conjugate-gradient solve of the exact operator
//   (rho/dt) u - eta_p Lap u - r div eps(u) + s J u = rho (u^n/dt + g + f) - grad p^n + div(lambda - r gamma),
// symmetric positive definite (div is eps's negative adjoint, J positive semidefinite: the
// stabilisation below), Jacobi-preconditioned; the walls' velocities enter through F(0). With
// alg2_multiplier_projection the multiplier is first replaced by its least-squares part in the
// range of eps (one more CG solve).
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
  // The multiplier from its state fields.
  for (long i = 0; i < n; ++i)
    if (r_of[i] > 0) alg2_lambda[i] = unpack_symmetric(p.yield_multiplier_d[i], p.yield_multiplier_s[i]);
  // alg2_balanced_weights: symmetric pair weights w'_ij = w_ij max(0, 1 + (psi_i - psi_j) . r_ij)
  // whose first moment sum_j w'_ij r_ij / |r_ij|^2 vanishes at every interior fluid particle
  // (fluid, not on the free surface, no wall or surface particle among its neighbours; psi = 0
  // elsewhere). On such a neighbourhood the adjoint divergence gives a uniform stress (nearly) no
  // force: T (A_i + sum b_k) = T d/n0 sum_j w'/r^2 (M_i^-1 + M_j^-1) r_ij, whose first-moment part
  // is gone and whose rest is of the order of l0 grad M^-1 (docs/rheology.md, "Session 22").
  // psi solves, to first order, K psi = -mu: mu_i = sum_j w/r^2 r_ij, (K psi)_i = sum_j w/r^2
  // r_ij r_ij^T (psi_i - psi_j), symmetric positive definite on the interior (psi = 0 around it),
  // by block-Jacobi CG to 1e-10 of a one-sided neighbourhood's moments (a SolverError otherwise).
  // M^-1 is then taken with w'.
  std::vector<Vec3> psi(n, Vec3::Zero());
  const double re_b = def.re_density * def.spacing;
  auto pair_scale = [&](long i, long j, const Vec3& r) {
    return def.alg2_balanced_weights ? std::max(0.0, 1.0 + (psi[i] - psi[j]).dot(r)) : 1.0;
  };
  if (def.alg2_balanced_weights) {
    std::vector<std::uint8_t> inner(n, 0);
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0 || p.surface[i]) continue;
      bool cut = false;
      for (auto j : nbr.near(i)) {
        if (p.kind[j] != ParticleKind::fluid || p.surface[j] || r_of[j] == 0) {
          const Vec3 r = domain.delta(p.position[i], p.position[j]);
          if (weight(r.norm(), re_b) > 0) { cut = true; break; }
        }
      }
      inner[i] = !cut;
    }
    const int dim = def.dim;
    // The interior rows' pairs (j, r_ij, w/r^2), once: K's products in the CG read them.
    std::vector<std::size_t> off(n + 1, 0);
    std::vector<std::int32_t> pj;
    std::vector<Vec3> pr;
    std::vector<double> pc;
    std::vector<Vec3> rhs(n, Vec3::Zero()), res(n), z(n), q(n), kq(n);
    std::vector<Mat3> dinv(n, Mat3::Identity());
    std::vector<double> side(n, 0.0);  // sum_j w/r^2 |r_ij|: the first moment of a one-sided neighbourhood
    for (long i = 0; i < n; ++i) {
      off[i] = pj.size();
      if (!inner[i]) continue;
      Mat3 K = Mat3::Zero();
      for (auto j : nbr.near(i)) {
        const Vec3 r = domain.delta(p.position[i], p.position[j]);
        const double d2 = r.squaredNorm();
        const double w = weight(std::sqrt(d2), re_b);
        if (w == 0) continue;
        pj.push_back(static_cast<std::int32_t>(j));
        pr.push_back(r);
        pc.push_back(w / d2);
        rhs[i] -= (w / d2) * r;
        side[i] += (w / d2) * r.norm();
        K += (w / d2) * r * r.transpose();
      }
      if (dim == 2) { K(2, 2) = 1; rhs[i].z() = 0; }
      dinv[i] = K.inverse();
    }
    off[n] = pj.size();
    auto apply_k = [&](const std::vector<Vec3>& x, std::vector<Vec3>& y) {
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        y[i].setZero();
        for (std::size_t k = off[i]; k < off[i + 1]; ++k) {
          const auto j = pj[k];
          y[i] += pc[k] * pr[k] * pr[k].dot(x[i] - (inner[j] ? x[j] : Vec3::Zero()));
        }
      }
    };
    auto dot = [&](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
      double sum = 0;
      for (long i = 0; i < n; ++i) sum += a[i].dot(b[i]);
      return sum;
    };
    res = rhs;
    for (long i = 0; i < n; ++i) z[i] = dinv[i] * res[i];
    q = z;
    double rz = dot(res, z);
    const double norm0 = std::sqrt(dot(rhs, rhs));
    // The tolerance is relative to the first moments a one-sided neighbourhood would have (a
    // lattice's rhs is round-off, which no relative reduction of it could meet).
    double one_sided = 0;
    for (long i = 0; i < n; ++i) one_sided += side[i] * side[i];
    const double tol = 1e-10 * std::sqrt(one_sided);
    constexpr int max_it = 1000;
    bool converged = !(norm0 > tol);
    int it = 0;
    for (; it < max_it && !converged; ++it) {
      apply_k(q, kq);
      const double alpha = rz / dot(q, kq);
      for (long i = 0; i < n; ++i) {
        psi[i] += alpha * q[i];
        res[i] -= alpha * kq[i];
      }
      converged = std::sqrt(dot(res, res)) < tol;
      if (converged) break;
      for (long i = 0; i < n; ++i) z[i] = dinv[i] * res[i];
      const double rz1 = dot(res, z);
      for (long i = 0; i < n; ++i) q[i] = z[i] + (rz1 / rz) * q[i];
      rz = rz1;
    }
    if (!converged)
      throw SolverError("alg2_balanced_weights: the first-moment solve K psi = -mu did not reach 1e-10 (of a one-sided neighbourhood's moments) in " +
                            std::to_string(max_it) + " iterations at t = " + format_number(clock.time) + " s",
                        it, std::sqrt(dot(res, res)) / std::max(std::sqrt(one_sided), 1e-300));
  }
  // M^-1 at this step's positions: velocity_gradient_of's moment matrix (its pairs, its test for a
  // degenerate neighbourhood), each pair weighted by pair_scale (1 without the balanced weights,
  // so the same bits as velocity_gradient_of's; its gradient is not needed here).
  for (long i = 0; i < n; ++i) {
    if (r_of[i] == 0) continue;
    mps::MomentMatrix m;
    for (auto j : nbr.near(i)) {
      if (is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip != WallSlip::no_slip) continue;
      const Vec3 r = domain.delta(p.position[i], p.position[j]);
      if (is_boundary(p.kind[j]) && occluded(i, j, r)) continue;
      const double d2 = r.squaredNorm();
      const double w = weight(std::sqrt(d2), re_b);
      if (w == 0) continue;
      m.add(r, pair_scale(i, j, r) * w / d2);
    }
    const Mat3 M = m.normalised(lc.n0_density, def.dim);
    alg2_minv[i] = std::abs(M.determinant()) > mps::well_spread_strain ? Mat3(M.inverse()) : Mat3::Identity();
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
        const double w0 = weight(std::sqrt(d2), re);
        if (w0 == 0) continue;
        const double w = w0 * pair_scale(i, j, r);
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
        st.lr.push_back(r);
        st.lc.push_back(cl * w * (fluid ? 1.0 : noslip_beta(i, j, r)));
        st.lwall.push_back(!fluid);
      }
    }
    st.off[n] = st.j.size();
    st.loff[n] = st.lj.size();
  }
  // The force the adjoint divergence gives a uniform stress T, T (A_i + sum_k b_k): zero on a
  // neighbourhood symmetric under point reflection (a lattice, a lattice in linear shear), nonzero
  // where sheared rows have slid to unequal offsets (docs/rheology.md, "Session 22"). Reported as
  // the largest l0 |A_i + sum_k b_k| over the fluid away from walls and the free surface (a
  // neighbourhood there is cut, and a wall carries the traction), a number per unit stress: the
  // spurious force per volume is about |T| / l0 times it.
  double uniform = 0;
  for (long i = 0; i < n; ++i) {
    if (r_of[i] == 0 || p.surface[i]) continue;
    Vec3 m = st.A[i];
    bool cut = false;
    for (std::size_t k = st.off[i]; k < st.off[i + 1] && !cut; ++k) {
      cut = st.wall[k] || p.surface[st.j[k]] != 0;
      m += st.b[k];
    }
    if (!cut) uniform = std::max(uniform, def.spacing * m.norm());
  }
  rep.alg2_uniform_force = uniform;
  const int dim = def.dim;
  // The corrected velocity gradient G_i (the strain's, before symmetrising).
  auto gradient = [&](long i, const std::vector<Vec3>& u, bool walls_move) {
    Mat3 G = Mat3::Zero();
    for (std::size_t k = st.off[i]; k < st.off[i + 1]; ++k) {
      const auto j = st.j[k];
      const Vec3 du = st.wall[k] ? Vec3(st.c[k] * ((walls_move ? p.velocity[j] : Vec3::Zero()) - u[i])) : Vec3(u[j] - u[i]);
      G += du * st.a[k].transpose();
    }
    return G;
  };
  auto strain_of_gradient = [&](const Mat3& G) {
    Mat3 e = G + G.transpose();
    if (dim == 2) {
      e.row(2).setZero();
      e.col(2).setZero();
    }
    return deviator(e, dim);
  };
  auto strain = [&](long i, const std::vector<Vec3>& u, bool walls_move) { return strain_of_gradient(gradient(i, u, walls_move)); };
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
  // The stabilisation s J u: J is the Hessian of E(u) = 1/2 sum_pairs s_ij w_ij |d_ij|^2 over the
  // Laplacian's fluid pairs, d_ij = u_j - u_i - (G_i + G_j) r_ij / 2, which vanishes for a linear u
  // (a rigid plug) and is O(l0^3) for a smooth one, but sees the odd-even modes that the corrected
  // gradient, and so eps, cannot (G = 0 there, d_ij = u_j - u_i). Symmetric positive semidefinite:
  //   (J u)_i = -sum_j s_ij w_ij d_ij - (div Q)_i,  Q_i = -1/2 sum_j s_ij w_ij d_ij r_ij^T,
  // div the adjoint of the gradient above; s_ij = (s_i + s_j)/2, s_i = alg2_stabilisation r_i.
  std::vector<double> s_of(n, 0.0);
  const bool stabilised = def.alg2_stabilisation > 0;
  for (long i = 0; i < n; ++i)
    if (r_of[i] > 0) s_of[i] = def.alg2_stabilisation * r_of[i];
  std::vector<Mat3> grad_u(stabilised ? n : 0), jump_q(stabilised ? n : 0);
  std::vector<Vec3> jump_direct(stabilised ? n : 0);
  auto jump_pairs = [&](const std::vector<Vec3>& u) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      jump_q[i].setZero();
      jump_direct[i].setZero();
      if (r_of[i] == 0) continue;
      for (std::size_t k = st.loff[i]; k < st.loff[i + 1]; ++k) {
        if (st.lwall[k]) continue;
        const auto j = st.lj[k];
        if (r_of[j] == 0) continue;
        const Vec3& rij = st.lr[k];
        const Vec3 dij = u[j] - u[i] - 0.5 * (grad_u[i] + grad_u[j]) * rij;
        const Vec3 f = 0.5 * (s_of[i] + s_of[j]) * st.lc[k] * dij;
        jump_direct[i] -= f;
        jump_q[i] -= 0.5 * f * rij.transpose();
      }
    }
  };
  compute_predictor();
  const Vec3 accel = def.gravity + def.body_force;
  std::vector<Mat3> eps(n, Mat3::Zero());
  // F(u) = (rho/dt) u - eta_p Lap u - r div eps(u) + s J u (walls at their velocity).
  auto apply = [&](const std::vector<Vec3>& u, std::vector<Vec3>& out, bool with_inertia, bool walls_move = false) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) {
        const Mat3 G = gradient(i, u, walls_move);
        if (stabilised) grad_u[i] = G;
        eps[i] = r_of[i] * strain_of_gradient(G);
      }
    if (stabilised) jump_pairs(u);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      out[i] = -eta_of[i] * laplacian(i, u, walls_move) - divergence(i, eps);
      if (stabilised) out[i] += jump_direct[i] - divergence(i, jump_q);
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
      diag[i] = p.density[i] / dt + (eta_of[i] + r_of[i] + s_of[i]) * c * sw;
    }
  }
  int iterations = 0;
  // Jacobi-preconditioned conjugate gradients on the fluid rows: A x = rhs, x holding the start.
  auto solve = [&](const std::function<void(const std::vector<Vec3>&, std::vector<Vec3>&)>& A, const std::vector<double>& dg,
                   const char* what) {
    A(x, q);
    double rz = 0, bnorm = 0, r2 = 0;
#pragma omp parallel for schedule(static) reduction(+ : rz, bnorm, r2)
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      rr[i] = rhs[i] - q[i];
      z[i] = rr[i] / dg[i];
      d[i] = z[i];
      rz += rr[i].dot(z[i]);
      bnorm += rhs[i].squaredNorm();
      r2 += rr[i].squaredNorm();
    }
    const double tol2 = std::pow(def.solver_tolerance, 2) * bnorm;
    int it = 0;
    for (; it < def.solver_max_iterations && r2 > tol2; ++it) {
      A(d, q);
      double dq = 0;
#pragma omp parallel for schedule(static) reduction(+ : dq)
      for (long i = 0; i < n; ++i)
        if (r_of[i] > 0) dq += d[i].dot(q[i]);
      const double alpha = rz / dq;
      double rz1 = 0;
      r2 = 0;
#pragma omp parallel for schedule(static) reduction(+ : rz1, r2)
      for (long i = 0; i < n; ++i) {
        if (r_of[i] == 0) continue;
        x[i] += alpha * d[i];
        rr[i] -= alpha * q[i];
        z[i] = rr[i] / dg[i];
        rz1 += rr[i].dot(z[i]);
        r2 += rr[i].squaredNorm();
      }
      const double beta = rz1 / rz;
      rz = rz1;
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i)
        if (r_of[i] > 0) d[i] = z[i] + beta * d[i];
    }
    if (r2 > tol2) throw SolverError(what, it, std::sqrt(r2 / std::max(bnorm, 1e-300)));
    iterations += it;
  };
  if (def.alg2_multiplier_projection) {
    // The multiplier's part in the null space of div (odd-even stress modes that exert no force)
    // taken out: lambda <- eps(phi) with -div eps(phi) = -div lambda (least squares, walls at rest).
    std::vector<double> dg(n, 0.0);
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) dg[i] = (diag[i] - p.density[i] / dt) / (eta_of[i] + r_of[i] + s_of[i]);
    for (long i = 0; i < n; ++i) {
      x[i] = Vec3::Zero();
      if (r_of[i] == 0) continue;
      rhs[i] = -divergence(i, alg2_lambda);
      if (def.dim == 2) rhs[i].z() = 0;
    }
    solve([&](const std::vector<Vec3>& v, std::vector<Vec3>& out) {
      for (long i = 0; i < n; ++i)
        if (r_of[i] > 0) eps[i] = strain(i, v, false);
      for (long i = 0; i < n; ++i) {
        if (r_of[i] == 0) continue;
        out[i] = -divergence(i, eps);
        if (def.dim == 2) out[i].z() = 0;
      }
    }, dg, "ALG2: the multiplier's projection did not converge");
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) alg2_lambda[i] = strain(i, x, false);
  }
  // gamma from (A2) at u^n.
  for (long i = 0; i < n; ++i)
    if (r_of[i] > 0) alg2_gamma[i] = relaxed_strain(alg2_lambda[i] + r_of[i] * strain(i, p.velocity, true), ty_of[i], r_of[i]);
  double change = 0;
  std::vector<Vec3> u = p.velocity;
  for (int k = 0; k < def.alg2_iterations; ++k) {
    // (A1)
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
      if (r_of[i] > 0) alg2_work[i] = alg2_lambda[i] - r_of[i] * alg2_gamma[i];
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (r_of[i] == 0) continue;
      Vec3 b = p.density[i] * (p.velocity[i] / dt + accel) + divergence(i, alg2_work) - f0[i];
      if (!grad_old.empty()) b -= grad_old[i];
      if (def.dim == 2) b.z() = 0;
      rhs[i] = b;
    }
    for (long i = 0; i < n; ++i) x[i] = p.kind[i] == ParticleKind::fluid ? u[i] : Vec3::Zero();
    solve([&](const std::vector<Vec3>& v, std::vector<Vec3>& out) { apply(v, out, true); }, diag,
          "ALG2: the u-step's conjugate gradients did not converge");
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
