// Rigid clusters of fluid particles: the passively moving solid (PMS) model (Koshizuka, Nobe and
// Oka 1998), with which Xu and Li (2021) and the reference paper (section 2.2) keep the elementary
// particles of a coarse-aggregate particle together.
//
// The members are fluid particles of their material in every operator of the step (viscosity,
// pressure, guards). After the step each body replaces their motion by a rigid one:
//   V = sum m_i u_i / M,  L = sum m_i d_i x (u_i - V),  omega = I^+ L   (d_i = x_i - X at t^n),
//   X^{n+1} = X^n + dt V,  q^{n+1} = rot(omega dt) q^n,  x_i = X^{n+1} + q^{n+1} b_i,
//   omega^{n+1} = (I^{n+1})^+ L,  u_i = V + omega^{n+1} x (q^{n+1} b_i),
// with b_i the members' offsets in the body frame, fixed at the start, so the shape never drifts.
// This is the mass-weighted least-squares projection of the members' velocities onto rigid
// motions: linear and angular momentum of the members are kept exactly. The members are point
// masses in the inertia, as they are in the momentum; until 2026-12-16 each counted as a cube of
// side l0 there (so that one or two EPs had a finite I), which the point velocities cannot carry:
// every step lost the fraction sum m l0^2/6 / sum m (|d|^2 + l0^2/6) of the body's spin (40 %
// for two EPs), a spurious torque growing as 1/dt.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "scc/core/error.hpp"
#include "scc/sim/rigid_body.hpp"
#include "scc/sim/scene.hpp"
#include "scene_impl.hpp"

namespace scc {

int Scene::add_body(int material, std::span<const Vec3> positions, const Vec3& velocity) {
  impl_->check_not_initialized("bodies");
  if (positions.empty()) throw ConfigError("body: no particles given");
  const std::size_t first = impl_->p.size();
  add_fluid(material, positions, velocity);
  const int id = static_cast<int>(impl_->bodies.size());
  RigidBody b;
  for (std::size_t i = first; i < impl_->p.size(); ++i) {
    impl_->p.body[i] = id;
    b.members.push_back(static_cast<std::int32_t>(i));
  }
  impl_->init_body(b);
  impl_->bodies.push_back(std::move(b));
  return id;
}

long Scene::body_count() const { return static_cast<long>(impl_->bodies.size()); }

namespace {
const RigidBody& body_at(const std::vector<RigidBody>& bodies, int k) {
  if (k < 0 || k >= static_cast<int>(bodies.size()))
    throw ConfigError(expected("body id", "in [0, " + std::to_string(bodies.size()) + ")", k));
  return bodies[k];
}
}  // namespace

Vec3 Scene::body_centre(int k) const { return body_at(impl_->bodies, k).centre; }
Vec3 Scene::body_velocity(int k) const { return body_at(impl_->bodies, k).velocity; }
Vec3 Scene::body_angular_velocity(int k) const { return body_at(impl_->bodies, k).omega; }

void Scene::Impl::init_bodies() {
  for (auto& b : bodies) init_body(b);
}

Vec3 init_rigid_body(RigidBody& b, std::span<const double> mass, std::span<const Vec3> relative) {
  if (mass.size() != relative.size() || mass.empty())
    throw ConfigError("rigid body: expected as many masses as positions, and at least one, got " +
                      std::to_string(mass.size()) + " and " + std::to_string(relative.size()));
  b.mass.assign(mass.begin(), mass.end());
  b.total_mass = 0;
  Vec3 c = Vec3::Zero();
  for (std::size_t k = 0; k < mass.size(); ++k) {
    if (!(mass[k] > 0)) throw ConfigError(expected("rigid body: member mass", "> 0", mass[k]));
    b.total_mass += mass[k];
    c += mass[k] * relative[k];
  }
  c /= b.total_mass;
  b.local.clear();
  b.inertia_local = Mat3::Zero();
  for (std::size_t k = 0; k < mass.size(); ++k) {
    const Vec3 d = relative[k] - c;
    b.local.push_back(d);
    b.inertia_local += mass[k] * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(b.inertia_local);
  b.principal_axes = eig.eigenvectors();
  b.principal_moments = eig.eigenvalues();
  b.orientation = Eigen::Quaterniond::Identity();
  b.omega = Vec3::Zero();
  return c;
}

namespace {
// omega = I^+ L for the body at rotation R: in the principal frame, each component over its
// moment, none about an axis with no moment (a single EP; the axis of a row of EPs, about which
// L has no component either). A moment below 1e-12 of the largest counts as none (round-off of
// a row of points).
Vec3 spin_of(const RigidBody& b, const Mat3& R, const Vec3& L, int dim) {
  if (dim == 2) {
    const double izz = b.inertia_local(2, 2);
    return izz > 0 ? Vec3(0, 0, L.z() / izz) : Vec3::Zero();
  }
  const Vec3 Lp = (R * b.principal_axes).transpose() * L;  // L in the principal frame
  const double floor = 1e-12 * b.principal_moments(2);
  Vec3 wp = Vec3::Zero();
  for (int k = 0; k < 3; ++k)
    if (b.principal_moments(k) > floor) wp(k) = Lp(k) / b.principal_moments(k);
  return R * b.principal_axes * wp;
}

// omega = I^+ L for an inertia given in the world frame (eigen-decomposed here), as spin_of.
Vec3 spin_of_world(const Mat3& I, const Vec3& L, int dim) {
  if (dim == 2) return I(2, 2) > 0 ? Vec3(0, 0, L.z() / I(2, 2)) : Vec3::Zero();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  const Vec3 moments = eig.eigenvalues();
  const Vec3 Lp = eig.eigenvectors().transpose() * L;
  const double floor = 1e-12 * moments(2);
  Vec3 wp = Vec3::Zero();
  for (int k = 0; k < 3; ++k)
    if (moments(k) > floor) wp(k) = Lp(k) / moments(k);
  return eig.eigenvectors() * wp;
}
}  // namespace

RigidMotion rigid_projection(std::span<const double> mass, std::span<const Vec3> offset,
                             std::span<const Vec3> velocity, int dim) {
  if (mass.size() != offset.size() || mass.size() != velocity.size() || mass.empty())
    throw ConfigError("rigid projection: expected as many masses, offsets and velocities, and at least one, got " +
                      std::to_string(mass.size()) + ", " + std::to_string(offset.size()) + " and " +
                      std::to_string(velocity.size()));
  double M = 0;
  Vec3 P = Vec3::Zero();
  for (std::size_t k = 0; k < mass.size(); ++k) {
    M += mass[k];
    P += mass[k] * velocity[k];
  }
  RigidMotion r;
  r.velocity = P / M;
  Vec3 L = Vec3::Zero();
  Mat3 I = Mat3::Zero();
  for (std::size_t k = 0; k < mass.size(); ++k) {
    const Vec3& d = offset[k];
    L += mass[k] * d.cross(velocity[k] - r.velocity);
    I += mass[k] * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  r.omega = spin_of_world(I, L, dim);
  if (dim == 2) {
    r.velocity.z() = 0;
    r.omega.x() = r.omega.y() = 0;
  }
  return r;
}

void advance_rigid_body(RigidBody& b, std::span<Vec3> velocity, double dt, int dim) {
  const Mat3 R = b.orientation.toRotationMatrix();
  Vec3 P = Vec3::Zero();
  for (std::size_t m = 0; m < b.members.size(); ++m) P += b.mass[m] * velocity[b.members[m]];
  const Vec3 V = P / b.total_mass;
  Vec3 L = Vec3::Zero();
  for (std::size_t m = 0; m < b.members.size(); ++m)
    L += b.mass[m] * (R * b.local[m]).cross(velocity[b.members[m]] - V);
  const Vec3 w = spin_of(b, R, L, dim);
  b.velocity = V;
  if (dim == 2) b.velocity.z() = 0;
  b.centre += dt * b.velocity;
  const double angle = w.norm() * dt;
  if (angle > 0) b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized())) * b.orientation;
  b.orientation.normalize();
  const Mat3 Rn = b.orientation.toRotationMatrix();
  // The angular momentum is kept, not the angular velocity: at the new orientation the same L
  // needs omega' = I'^+ L (keeping omega changed L by O(omega dt) per step for a body whose
  // inertia is not isotropic, a rod or a plate in 3D).
  b.omega = spin_of(b, Rn, L, dim);
  for (std::size_t m = 0; m < b.members.size(); ++m) {
    Vec3& u = velocity[b.members[m]];
    u = b.velocity + b.omega.cross(Rn * b.local[m]);
    if (dim == 2) u.z() = 0;
  }
}

void Scene::Impl::init_body(RigidBody& b) {
  const double vol = std::pow(def.spacing, def.dim);
  // Masses and positions relative to the first member (minimum image on periodic axes).
  const Vec3 x0 = p.position[b.members[0]];
  std::vector<double> mass;
  std::vector<Vec3> rel;
  for (auto i : b.members) {
    mass.push_back(p.density[i] * vol);
    rel.push_back(domain.delta(x0, p.position[i]));
  }
  b.centre = x0 + init_rigid_body(b, mass, rel);
  domain.wrap(b.centre);
  // The members start with the body's velocity (add_body gives them one).
  b.velocity = p.velocity[b.members[0]];
}

void Scene::Impl::move_bodies(double dt) {
  const long nb = static_cast<long>(bodies.size());
  std::span<Vec3> velocity(p.velocity);
#pragma omp parallel for schedule(static)
  for (long k = 0; k < nb; ++k) {
    RigidBody& b = bodies[k];
    advance_rigid_body(b, velocity, dt, def.dim);
    domain.wrap(b.centre);
    const Mat3 Rn = b.orientation.toRotationMatrix();
    for (std::size_t m = 0; m < b.members.size(); ++m) {
      const auto i = b.members[m];
      p.position[i] = b.centre + Rn * b.local[m];
      if (def.dim == 2) p.position[i].z() = 0;
      domain.wrap(p.position[i]);
    }
    // The surface guard skips members (their positions come from the pose): the body as a whole.
    body_wall_guard(b);
    domain.wrap(b.centre);
  }
}

}  // namespace scc
