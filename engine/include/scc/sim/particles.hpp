#pragma once
// Particle storage as a structure of arrays: one contiguous array per field.
//
// Layout and rationale: the hot loops (neighbour sums, matrix assembly) stream position, kind and
// one or two scalar fields, so each field is its own array; a particle struct would drag all
// fields through the cache. Vec3 fields are 24 bytes, scalars 8, flags 1: about 200 bytes per
// particle with the rheology fields. Rejected: Eigen 3xN matrices (no gain for the gather-heavy
// neighbour loops, clumsier resizing), per-particle objects (virtual calls in hot loops).
#include <cstdint>
#include <vector>

#include "scc/core/types.hpp"

namespace scc {

struct Particles {
  // Always present.
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<double> pressure;        // Pa
  std::vector<ParticleKind> kind;
  std::vector<std::int32_t> material;  // fluid: material id; boundary: -1
  std::vector<std::int32_t> wall;      // boundary: wall id; fluid: -1
  std::vector<Vec3> normal;            // boundary: unit normal into the fluid; fluid: 0
  std::vector<std::int32_t> body;      // fluid in a rigid body (a CA particle): body id; else -1
  std::vector<std::int8_t> layer;      // boundary: 1 = wall, 2.. = dummy (depth (layer - 1/2) l0); fluid: 0
  std::vector<double> density;         // kg/m^3 (boundary: 0, unused)
  std::vector<double> number_density;  // n_i with re_density, updated each step
  std::vector<std::int8_t> surface;    // 1 if on the free surface (Dirichlet p = 0)
  // Rheology fields (filled when a material law needs them; else all zero).
  std::vector<double> viscosity;       // effective viscosity, Pa s
  std::vector<double> shear_rate;      // 1/s
  std::vector<double> shear_strain;    // gamma_i, accumulated while yielded
  std::vector<double> preyield_viscosity;  // Pa s
  std::vector<std::int8_t> branch;     // rheology::Branch
  std::vector<double> normal_stress;   // sigma_n used by the law, Pa (incl. rebar restraint)
  std::vector<double> restraint_strain;  // shear strain since entering a rebar interval (Eq. 17), -

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
};

}  // namespace scc
