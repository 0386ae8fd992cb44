// Plugs of unyielded Bingham fluid (yield_projection, engine/src/stages/plugs.cpp; docs/rheology.md,
// issue 10): the rigid projection itself, a jittered block at rest, and a plug in a channel.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "scc/core/error.hpp"
#include "scc/sim/rigid_body.hpp"
#include "scc/sim/scene.hpp"
#include "tank.hpp"

using namespace scc;

TEST_CASE("rigid_projection keeps momentum and leaves a rigid motion as it is") {
  const std::vector<double> mass{1.0, 2.0, 1.5, 0.5};
  std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(1, 0.2, 0), Vec3(0.3, 1.1, 0), Vec3(-0.4, 0.5, 0)};
  Vec3 c = Vec3::Zero();
  double M = 0;
  for (std::size_t k = 0; k < x.size(); ++k) c += mass[k] * x[k], M += mass[k];
  c /= M;
  std::vector<Vec3> d;
  for (const auto& xi : x) d.push_back(xi - c);
  // A rigid motion comes back unchanged.
  const Vec3 V(0.3, -0.1, 0), w(0, 0, 0.7);
  std::vector<Vec3> u;
  for (const auto& di : d) u.push_back(V + w.cross(di));
  RigidMotion r = rigid_projection(mass, d, u, 2);
  CHECK((r.velocity - V).norm() < 1e-14);
  CHECK((r.omega - w).norm() < 1e-14);
  // A non-rigid field: momentum and angular momentum about the centre are kept.
  u = {Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(-1, 0.5, 0), Vec3(0.2, -0.3, 0)};
  r = rigid_projection(mass, d, u, 2);
  Vec3 P0 = Vec3::Zero(), P1 = Vec3::Zero(), L0 = Vec3::Zero(), L1 = Vec3::Zero();
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Vec3 ur = r.velocity + r.omega.cross(d[k]);
    P0 += mass[k] * u[k], P1 += mass[k] * ur;
    L0 += mass[k] * d[k].cross(u[k]), L1 += mass[k] * d[k].cross(ur);
  }
  CHECK((P0 - P1).norm() < 1e-13);
  CHECK((L0 - L1).norm() < 1e-13);
  CHECK_THROWS_AS(rigid_projection(mass, d, std::vector<Vec3>(2), 2), ConfigError);
}

namespace {
// A Bingham block, 20 x 20 particles of l0 = 5 mm jittered by 0.1 l0 (seed 7), in the corner of a
// no-slip tank; tau_y = 2 kPa holds it (rho g H = 981 Pa at its foot).
std::unique_ptr<Scene> jittered_block(bool projection) {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.005;
  d.gravity = Vec3(0, -9.81, 0);
  d.dt_max = 2e-3;
  d.threads = 1;
  d.yield_projection = projection;
  auto s = std::make_unique<Scene>(d);
  WallDef wd;
  wd.name = "tank";
  s->add_wall(wd, test::open_tank_walls(40, 40, d.spacing));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jit(-0.1 * d.spacing, 0.1 * d.spacing);
  std::vector<Vec3> block;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) block.emplace_back((i + 0.5) * d.spacing + jit(rng), (j + 0.5) * d.spacing + jit(rng), 0.0);
  const int m = s->add_material(MaterialDef{"bingham", 1000, rheology::Bingham{2000.0, 10.0, 1e4}});
  s->add_fluid(m, block);
  return s;
}
double max_fluid_speed(const Scene& s) {
  double v = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    if (s.particles().kind[i] == ParticleKind::fluid) v = std::max(v, s.particles().velocity[i].norm());
  return v;
}
}  // namespace

TEST_CASE("a jittered Bingham block below yield stays at rest with yield_projection, and creeps without") {
  auto on = jittered_block(true);
  auto off = jittered_block(false);
  double v_on = 0, v_off = 0;
  while (on->time() < 0.5) on->step();
  while (off->time() < 0.5) off->step();
  v_on = max_fluid_speed(*on);
  v_off = max_fluid_speed(*off);
  MESSAGE("max speed at 0.5 s: projection " << v_on << " m/s, none " << v_off << " m/s");
  CHECK(v_on < 1e-6);
  CHECK(v_off > 1e-4);
  // Every particle is in one plug, which touches the floor.
  const auto& p = on->particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) CHECK(p.plug[i] == p.plug[on->particles().size() - 1]);
}

namespace {
// Plane Poiseuille flow of a Bingham fluid, periodic in x (40 l0), 20 l0 across between no-slip
// plates, driven by a body force: G = rho f = 200 Pa/m, tau_y = 0.5 Pa, so the plug is 2 tau_y / G = 5 mm = 10 l0
// wide (half the channel), eta_p = 1 Pa s.
std::unique_ptr<Scene> bingham_channel(bool projection) {
  SceneDef d;
  d.dim = 2;
  d.spacing = 5e-4;
  d.gravity = Vec3::Zero();
  d.body_force = Vec3(0.2, 0, 0);
  d.dt_max = 2e-3;
  d.threads = 1;
  d.yield_projection = projection;
  const int nx = 40, ny = 20;
  d.periodic[0] = true;
  d.periodic_lo = Vec3(0, 0, 0);
  d.periodic_hi = Vec3(nx * d.spacing, 0, 0);
  auto s = std::make_unique<Scene>(d);
  BoundaryParticles w;
  for (int i = 0; i < nx; ++i)
    for (int k = 1; k <= 3; ++k) {
      w.position.emplace_back((i + 0.5) * d.spacing, (0.5 - k) * d.spacing, 0.0);
      w.normal.emplace_back(0.0, 1.0, 0.0);
      w.layer.push_back(static_cast<std::int8_t>(k));
      w.position.emplace_back((i + 0.5) * d.spacing, (ny - 0.5 + k) * d.spacing, 0.0);
      w.normal.emplace_back(0.0, -1.0, 0.0);
      w.layer.push_back(static_cast<std::int8_t>(k));
    }
  WallDef wd;
  wd.name = "plates";
  s->add_wall(wd, w);
  std::vector<Vec3> fluid;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) fluid.emplace_back((i + 0.5) * d.spacing, (j + 0.5) * d.spacing, 0.0);
  const int m = s->add_material(MaterialDef{"bingham", 1000, rheology::Bingham{0.5, 1.0, 1000.0}});
  s->add_fluid(m, fluid);
  return s;
}
}  // namespace

TEST_CASE("a plug in a Bingham channel moves rigidly with yield_projection") {
  auto s = bingham_channel(true);
  // At 0.1 s (the flow has reached 0.53 of its 0.63 mm/s) the plug is four rows wide; the plug
  // test reads the kernel-averaged shear rate (re = 2.1 l0), which sees the sheared layer's rates
  // (0.1 1/s one l0 outside the yield surface, against gamma_dot_c = 5e-4 1/s), so the detected
  // plug is narrower than the exact one, and at steady state (0.4 s) it is no longer detected:
  // then the regularised law alone carries it (docs/rheology.md).
  while (s->time() < 0.1) s->step();
  const auto& p = s->particles();
  double lo = 1e30, hi = -1e30, vy = 0;
  int members = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid && p.plug[i] >= 0 && std::abs(p.position[i].y() - 5e-3) < 1e-3) {
      ++members;
      lo = std::min(lo, p.velocity[i].x());
      hi = std::max(hi, p.velocity[i].x());
      vy = std::max(vy, std::abs(p.velocity[i].y()));
    }
  MESSAGE("centre plug members " << members << ", u in [" << lo << ", " << hi << "] m/s");
  REQUIRE(members >= 80);  // at least two rows about the centre line are in plugs
  CHECK(lo > 1e-4);        // it moves ...
  CHECK(hi - lo < 1e-12 * hi + 1e-15);  // ... as one
  CHECK(vy < 1e-6 * hi);  // the mean of the normal velocities: round-off
}
