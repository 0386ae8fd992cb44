#pragma once
// A rigid cluster of fluid particles (a coarse-aggregate particle of DPMP / SI/DPMP): the
// passively moving solid (PMS) of Koshizuka, Nobe and Oka (1998), as used by Xu and Li (2021) and
// the reference paper (section 2.2). The scene keeps one per scene:add_body
// (engine/src/sim/bodies.cpp); the update is a free function so that its invariants (rigid
// motion, linear and angular momentum) are tested on their own (tests/unit/engine/test_bodies.cpp).
//
// Layout: one small table per body (members, body-frame offsets, masses, pose), apart from the
// particle arrays; a particle knows its body by the `body` field. The members' positions are set
// from the pose every step, never integrated, so the shape cannot drift.
#include <cstdint>
#include <span>
#include <vector>

#include "scc/core/types.hpp"

namespace scc {

struct RigidBody {
  std::vector<std::int32_t> members;  // particle indices
  std::vector<Vec3> local;            // member offsets from the centre in the body frame, m
  std::vector<double> mass;           // member masses rho_i l0^d, kg (per metre in 2D)
  Vec3 centre{0, 0, 0};               // centre of mass, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body frame -> world
  Vec3 velocity{0, 0, 0};             // of the centre, m/s
  Vec3 omega{0, 0, 0};                // angular velocity, rad/s (2D: z only)
  double total_mass = 0;              // kg (per metre in 2D)
  // Inertia of the members as point masses about the centre, body frame, kg m^2, and its principal
  // axes (columns) and moments (ascending): derived from local and mass by init_rigid_body.
  Mat3 inertia_local = Mat3::Zero();
  Mat3 principal_axes = Mat3::Identity();
  Vec3 principal_moments{0, 0, 0};
};

// Sets mass, total_mass, local, the inertia, orientation = identity and omega = 0 of `b` from the
// members' masses (kg, > 0) and positions relative to the first member (m; periodic images
// resolved by the caller), in member order. The members are point masses, as the particles are:
// a body of one EP has no inertia and takes no spin, a row of EPs none about its axis (its
// particles could not carry it).
Vec3 init_rigid_body(RigidBody& b, std::span<const double> mass, std::span<const Vec3> relative);

// The member's offset from the centre in the world frame at the current pose: x_m = centre + this.
inline Vec3 member_offset(const RigidBody& b, std::size_t m) { return b.orientation.toRotationMatrix() * b.local[m]; }

// One PMS update after the fluid step: the mass-weighted least-squares projection of the members'
// velocities velocity[b.members[m]] (particle-indexed) onto the rigid motions of the body, with
// the members at the current pose (d_m = member_offset):
//   V = sum m u / M,  L = sum m d x (u - V),  omega = I^+ L   (I^+: inverse on the range of I),
//   X += dt V,  q = rot(omega dt) q,  omega' = I'^+ L (I' at the new orientation),
// and writes the rigid velocities u_m = V + omega' x d'_m at the new pose. Linear momentum and the
// angular momentum about any fixed point are the same before and after, to round-off (the
// angular velocity follows L, as in torque-free rotation), and a rigid motion is left as it is.
// The caller sets the members' positions x_m = centre + member_offset (wrapping them on periodic
// axes). dim 2: motion in the x-y plane, rotation about z.
void advance_rigid_body(RigidBody& b, std::span<Vec3> velocity, double dt, int dim);

// The rigid motion of a set of point masses: velocity V of the centre of mass (m/s) and angular
// velocity omega (rad/s; 2D: z only).
struct RigidMotion {
  Vec3 velocity{0, 0, 0};
  Vec3 omega{0, 0, 0};
};

// The same mass-weighted least-squares projection as advance_rigid_body, for a set of point masses
// that is not a body (a plug of unyielded fluid, engine/src/stages/plugs.cpp): masses m_k (kg,
// > 0), offsets d_k from their centre of mass (m, world frame; sum m d = 0) and velocities u_k
// (m/s), all of one length:
//   V = sum m u / M,  L = sum m d x (u - V),  omega = I^+ L,  I = sum m (|d|^2 1 - d d^T).
// The rigid velocities V + omega x d_k keep the linear momentum and the angular momentum about
// the centre. dim 2: V in the x-y plane, omega about z.
RigidMotion rigid_projection(std::span<const double> mass, std::span<const Vec3> offset,
                             std::span<const Vec3> velocity, int dim);

}  // namespace scc
