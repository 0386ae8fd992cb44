// Rigid clusters of fluid particles: the passively moving solid (PMS) model (Koshizuka, Nobe and
// Oka 1998), with which Xu and Li (2021) and the reference paper (section 2.2) keep the elementary
// particles of a coarse-aggregate particle together.
//
// The members are fluid particles of their material in every operator of the step (viscosity,
// pressure, guards). After the step each body replaces their motion by a rigid one:
//   V = sum m_i u_i / M,  L = sum m_i d_i x (u_i - V),  omega = I^-1 L   (d_i = x_i - X at t^n),
//   X^{n+1} = X^n + dt V,  q^{n+1} = rot(omega dt) q^n,  x_i = X^{n+1} + q^{n+1} b_i,
//   u_i = V + omega x (q^{n+1} b_i),
// with b_i the members' offsets in the body frame, fixed at the start, so the shape never drifts.
// Linear and angular momentum of the members are kept exactly. Each member counts as a cube (a
// square in 2D) of side l0 in the inertia, so a body of one or two particles has a finite I.
#include <cmath>

#include "scc/core/error.hpp"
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

void Scene::Impl::init_body(RigidBody& b) {
  const double l0 = def.spacing;
  const double vol = std::pow(l0, def.dim);
  const double self = l0 * l0 / 6.0;  // cube (square) of side l0 about its centre, per unit mass
  b.mass.clear();
  b.local.clear();
  b.total_mass = 0;
  // Centre of mass, measured from the first member (minimum image on periodic axes).
  const Vec3 x0 = p.position[b.members[0]];
  Vec3 c = Vec3::Zero();
  for (auto i : b.members) {
    const double m = p.density[i] * vol;
    b.mass.push_back(m);
    b.total_mass += m;
    c += m * domain.delta(x0, p.position[i]);
  }
  b.centre = x0 + c / b.total_mass;
  domain.wrap(b.centre);
  b.orientation = Eigen::Quaterniond::Identity();
  b.inertia_local = Mat3::Zero();
  for (std::size_t k = 0; k < b.members.size(); ++k) {
    const Vec3 d = domain.delta(b.centre, p.position[b.members[k]]);
    b.local.push_back(d);
    b.inertia_local += b.mass[k] * ((d.squaredNorm() + self) * Mat3::Identity() - d * d.transpose());
  }
  // The members start with the body's velocity (add_body gives them one).
  b.velocity = p.velocity[b.members[0]];
  b.omega = Vec3::Zero();
}

void Scene::Impl::move_bodies(double dt) {
  const long nb = static_cast<long>(bodies.size());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < nb; ++k) {
    RigidBody& b = bodies[k];
    const Mat3 R = b.orientation.toRotationMatrix();
    Vec3 P = Vec3::Zero();
    for (std::size_t m = 0; m < b.members.size(); ++m) P += b.mass[m] * p.velocity[b.members[m]];
    const Vec3 V = P / b.total_mass;
    Vec3 L = Vec3::Zero();
    for (std::size_t m = 0; m < b.members.size(); ++m)
      L += b.mass[m] * (R * b.local[m]).cross(p.velocity[b.members[m]] - V);
    const Mat3 I = R * b.inertia_local * R.transpose();
    const Vec3 w = def.dim == 2 ? Vec3(0, 0, L.z() / I(2, 2)) : Vec3(I.ldlt().solve(L));
    b.velocity = V;
    if (def.dim == 2) b.velocity.z() = 0;
    b.omega = w;
    b.centre += dt * b.velocity;
    domain.wrap(b.centre);
    const double angle = w.norm() * dt;
    if (angle > 0) b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized())) * b.orientation;
    b.orientation.normalize();
    const Mat3 Rn = b.orientation.toRotationMatrix();
    for (std::size_t m = 0; m < b.members.size(); ++m) {
      const auto i = b.members[m];
      const Vec3 d = Rn * b.local[m];
      p.position[i] = b.centre + d;
      if (def.dim == 2) p.position[i].z() = 0;
      domain.wrap(p.position[i]);
      p.velocity[i] = b.velocity + w.cross(d);
      if (def.dim == 2) p.velocity[i].z() = 0;
    }
  }
}

}  // namespace scc
