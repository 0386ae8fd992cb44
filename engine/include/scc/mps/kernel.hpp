#pragma once
// MPS weight function and the model constants of an ideal lattice (Koshizuka and Oka 1996).
#include <cmath>

#include "scc/core/types.hpp"

namespace scc::mps {

// w(r) = re/r - 1 for 0 < r < re, else 0.
inline double weight(double r, double re) { return (r > 0 && r < re) ? re / r - 1.0 : 0.0; }

// Constants of the initial (ideal, square/cubic) lattice of spacing l0 in `dim` dimensions.
struct LatticeConstants {
  double n0_density = 0;    // n0 with re_density
  double n0_laplacian = 0;  // n0 with re_laplacian
  double lambda = 0;        // sum r^2 w / sum w with re_laplacian, m^2
  int count0 = 0;           // neighbours within re_density
};

// re_density and re_laplacian in metres.
LatticeConstants ideal_lattice(int dim, double l0, double re_density, double re_laplacian);

// Periodic images: delta(a, b) = b - a, wrapped to the nearest image along periodic axes.
struct Domain {
  bool periodic[3] = {false, false, false};
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};

  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  Vec3 delta(const Vec3& a, const Vec3& b) const {
    Vec3 d = b - a;
    if (any_periodic()) {
      for (int k = 0; k < 3; ++k)
        if (periodic[k]) {
          const double len = hi[k] - lo[k];
          d[k] -= len * std::round(d[k] / len);
        }
    }
    return d;
  }
  void wrap(Vec3& p) const {
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) {
        const double len = hi[k] - lo[k];
        p[k] = lo[k] + std::fmod(std::fmod(p[k] - lo[k], len) + len, len);
      }
  }
};

}  // namespace scc::mps
