#pragma once
// MPS operators at one particle (Koshizuka and Oka 1996), over a neighbour list:
//   n_i          = sum_j w_ij
//   <grad phi>_i = d/n0 sum_j (phi_j - phi_hat_i) r_ij / |r_ij|^2 w_ij
//   <lap phi>_i  = 2d/(lambda n0) sum_j (phi_j - phi_i) w_ij
//   <div u>_i    = d/n0 sum_j (u_j - u_i) . r_ij / |r_ij|^2 w_ij
// The time step assembles its matrices with the same weights and coefficients; these functions
// are the reference the unit tests hold the operators to (exact on linear and quadratic fields
// on a lattice).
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

}  // namespace scc::mps
