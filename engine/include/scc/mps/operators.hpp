#pragma once
// MPS operators at one particle (Koshizuka and Oka 1996), over a neighbour list:
//   n_i          = sum_j w_ij
//   <grad phi>_i = d/n0 sum_j (phi_j - phi_hat_i) r_ij / |r_ij|^2 w_ij
//   <lap phi>_i  = 2d/(lambda n0) sum_j (phi_j - phi_i) w_ij
//   <div u>_i    = d/n0 sum_j (u_j - u_i) . r_ij / |r_ij|^2 w_ij
// and the first-order consistent (corrective-matrix) gradient the step uses for the strain rate and
// the pressure force (Randles and Libersky 1996; in MPS e.g. Khayyer and Gotoh 2011):
//   M_i          = d/n0 sum_j r_ij r_ij^T / |r_ij|^2 w_ij          (the identity on a perfect lattice)
//   <grad phi>_i = M_i^-1 d/n0 sum_j (phi_j - phi_i) r_ij / |r_ij|^2 w_ij   (exact for linear phi)
// The time step assembles its matrices with the same weights and coefficients; these functions
// are the reference the unit tests hold the operators to (exact on linear and quadratic fields
// on a lattice, the corrected gradient exact on linear fields on a disordered arrangement).
#include <Eigen/LU>
#include <cmath>
#include <span>

#include "scc/mps/kernel.hpp"

namespace scc::mps {

template <class Pos, class Accept>
double number_density(std::size_t i, const Pos& pos, std::span<const std::int32_t> nb, double re,
                      const Domain& dom, Accept&& accept) {
  double n = 0;
  for (auto j : nb)
    if (accept(j)) n += weight(dom.delta(pos[i], pos[j]).norm(), re);
  return n;
}

// phi_hat = phi_i for the plain gradient; pass the neighbourhood minimum for the stabilised one.
template <class Pos, class Field, class Accept>
Vec3 gradient(std::size_t i, const Pos& pos, const Field& phi, double phi_hat, std::span<const std::int32_t> nb,
              double re, double n0, int dim, const Domain& dom, Accept&& accept) {
  Vec3 g = Vec3::Zero();
  for (auto j : nb) {
    if (!accept(j)) continue;
    const Vec3 r = dom.delta(pos[i], pos[j]);
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w > 0) g += (phi[j] - phi_hat) * w / d2 * r;
  }
  return (dim / n0) * g;
}

template <class Pos, class Field, class Accept>
double laplacian(std::size_t i, const Pos& pos, const Field& phi, std::span<const std::int32_t> nb, double re,
                 double n0, double lambda, int dim, const Domain& dom, Accept&& accept) {
  double l = 0;
  for (auto j : nb)
    if (accept(j)) l += (phi[j] - phi[i]) * weight(dom.delta(pos[i], pos[j]).norm(), re);
  return 2.0 * dim / (lambda * n0) * l;
}

template <class Pos, class Vel, class Accept>
double divergence(std::size_t i, const Pos& pos, const Vel& u, std::span<const std::int32_t> nb, double re,
                  double n0, int dim, const Domain& dom, Accept&& accept) {
  double s = 0;
  for (auto j : nb) {
    if (!accept(j)) continue;
    const Vec3 r = dom.delta(pos[i], pos[j]);
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w > 0) s += (u[j] - u[i]).dot(r) * w / d2;
  }
  return (dim / n0) * s;
}

// The moment matrix of the corrective gradient, accumulated pair by pair and normalised by d/n0.
struct MomentMatrix {
  Mat3 sum = Mat3::Zero();  // sum_j w_ij r_ij r_ij^T / |r_ij|^2

  void add(const Vec3& r, double w_over_r2) { sum += w_over_r2 * r * r.transpose(); }
  // d/n0 sum; in 2D the z-z entry is 1 (the plane's gradients have no z part).
  Mat3 normalised(double n0, int dim) const {
    Mat3 M = (dim / n0) * sum;
    if (dim == 2) M(2, 2) = 1;
    return M;
  }
};

// Neighbourhoods whose normalised moment matrix has |det M| at least this share of a perfect
// lattice's (1) get the corrected gradient; the others keep the plain MPS one. The strain rate
// takes the correction almost everywhere (a one-sided neighbourhood at a wall or the surface is
// still well defined for a velocity gradient); the pressure force only where the neighbourhood
// is well spread (next to the free surface the plain p_hat_min form keeps particles apart).
inline constexpr double well_spread_strain = 1e-3;
inline constexpr double well_spread_pressure = 0.1;

// Corrected gradient of a scalar field at particle i, or the plain MPS gradient (phi_hat = phi_i)
// where |det M| <= threshold.
template <class Pos, class Field, class Accept>
Vec3 corrected_gradient(std::size_t i, const Pos& pos, const Field& phi, std::span<const std::int32_t> nb, double re,
                        double n0, int dim, const Domain& dom, double threshold, Accept&& accept) {
  MomentMatrix m;
  Vec3 b = Vec3::Zero();
  for (auto j : nb) {
    if (!accept(j)) continue;
    const Vec3 r = dom.delta(pos[i], pos[j]);
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w == 0) continue;
    m.add(r, w / d2);
    b += (w / d2) * (phi[j] - phi[i]) * r;
  }
  b *= dim / n0;
  const Mat3 M = m.normalised(n0, dim);
  Vec3 g = std::abs(M.determinant()) > threshold ? Vec3(M.inverse() * b) : b;
  if (dim == 2) g.z() = 0;
  return g;
}

// Corrected velocity gradient G_ab = d u_a / d x_b at particle i from the pair sums
// S = sum (u_j - u_i) r_ij^T w / r^2 and the moment matrix: G = (d/n0) S M^-1, or (d/n0) S where
// |det M| <= threshold.
inline Mat3 corrected_velocity_gradient(const Mat3& S, const MomentMatrix& m, double n0, int dim, double threshold) {
  const Mat3 M = m.normalised(n0, dim);
  const Mat3 Sn = (dim / n0) * S;
  return std::abs(M.determinant()) > threshold ? Mat3(Sn * M.inverse()) : Sn;
}

}  // namespace scc::mps
