// Scene-level checks on a small 2D tank built by hand (no geometry library).
#include <doctest/doctest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "scc/core/error.hpp"
#include "scc/sim/scene.hpp"
#include "tank.hpp"

using namespace scc;

namespace {
// A 2D tank [0, W] x [0, H] of l0-lattice walls (3 layers) below and on the sides, fluid block
// of nx x ny particles in its lower left corner.
struct Tank {
  BoundaryParticles walls;
  std::vector<Vec3> fluid;
};
Tank make_tank(int nx, int ny, int wx, int wy, double l0) {
  Tank t;
  t.walls = test::open_tank_walls(wx, wy, l0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) t.fluid.emplace_back((i + 0.5) * l0, (j + 0.5) * l0, 0.0);
  return t;
}

std::unique_ptr<Scene> tank_scene(const rheology::Law& law, int threads = 1, int nx = 20, int ny = 10, int wx = 40,
                                  double skin = 0.2) {
  SceneDef d;
  d.neighbour_skin = skin;
  d.dim = 2;
  d.spacing = 0.01;
  d.gravity = Vec3(0, -9.81, 0);
  d.threads = threads;
  auto s = std::make_unique<Scene>(d);
  const auto t = make_tank(nx, ny, wx, ny + 10, d.spacing);
  WallDef wd;
  wd.name = "tank";
  s->add_wall(wd, t.walls);
  const int m = s->add_material(MaterialDef{"fluid", 1000, law});
  s->add_fluid(m, t.fluid);
  return s;
}
}  // namespace

TEST_CASE("free-surface flags on a resting block: top row only") {
  auto s = tank_scene(rheology::Newtonian{1.0});
  s->step();
  const Particles& p = s->particles();
  int top = 0, interior_flagged = 0, top_flagged = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const int row = static_cast<int>(std::floor(p.position[i].y() / 0.01));
    const int col = static_cast<int>(std::floor(p.position[i].x() / 0.01));
    if (row == 9) {
      ++top;
      top_flagged += p.surface[i];
    } else if (row <= 6 && col <= 16) {
      interior_flagged += p.surface[i];
    }
  }
  CHECK(top == 20);
  CHECK(top_flagged == 20);
  CHECK(interior_flagged == 0);
}

TEST_CASE("Bingham with zero yield stress runs exactly as Newtonian") {
  auto a = tank_scene(rheology::Newtonian{2.0});
  auto b = tank_scene(rheology::Bingham{0.0, 2.0, 0.0});
  for (int k = 0; k < 15; ++k) {
    a->step();
    b->step();
  }
  double diff = 0;
  for (std::size_t i = 0; i < a->particles().size(); ++i)
    diff = std::max(diff, (a->particles().position[i] - b->particles().position[i]).norm());
  CHECK(diff < 1e-12);
  CHECK(a->time() == b->time());
}

TEST_CASE("the same scene with the same thread count runs bit-identically") {
  auto a = tank_scene(rheology::Bingham{5.0, 1.0, 100.0}, 2);
  auto b = tank_scene(rheology::Bingham{5.0, 1.0, 100.0}, 2);
  for (int k = 0; k < 10; ++k) {
    a->step();
    b->step();
  }
  bool same = true;
  for (std::size_t i = 0; i < a->particles().size(); ++i)
    same = same && a->particles().position[i] == b->particles().position[i] &&
           a->particles().pressure[i] == b->particles().pressure[i];
  CHECK(same);
}

TEST_CASE("neighbour lists with a skin change no result, only how often they are built") {
  // A collapsing water column: particles move every step. Both skins hold every pair the step
  // uses (the rebuild test counts the motion within the step), so the results agree bit for bit.
  auto a = tank_scene(rheology::Newtonian{1e-2}, 1, 20, 10, 40, 0.4);
  auto b = tank_scene(rheology::Newtonian{1e-2}, 1, 20, 10, 40, 1.0);
  int builds_a = 0, builds_b = 0;
  for (int k = 0; k < 40; ++k) {
    builds_a += a->step().neighbour_rebuild;
    builds_b += b->step().neighbour_rebuild;
  }
  CHECK(builds_b < builds_a);
  CHECK(builds_a < 40);
  bool same = true;
  double moved = 0;
  for (std::size_t i = 0; i < a->particles().size(); ++i) {
    same = same && a->particles().position[i] == b->particles().position[i] &&
           a->particles().pressure[i] == b->particles().pressure[i];
    moved = std::max(moved, a->particles().velocity[i].norm());
  }
  CHECK(moved > 0.1);  // the column did collapse
  CHECK(same);
}

TEST_CASE("scene input errors name the field and the value") {
  SceneDef d;
  d.spacing = -1;
  CHECK_THROWS_WITH_AS(Scene{d}, "spacing: expected > 0, got -1", ConfigError);
  SceneDef ok;
  Scene s(ok);
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("no fluid particles"), ConfigError);
  MaterialDef m{"m", -5};
  CHECK_THROWS_WITH_AS(s.add_material(m), "material.density: expected in [0.01, 1e5] kg/m^3, got -5", ConfigError);
}

TEST_CASE("overlapping fill is refused") {
  SceneDef d;
  d.dim = 2;
  Scene s(d);
  const int m = s.add_material(MaterialDef{"w", 1000, rheology::Newtonian{1e-3}});
  std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(0.002, 0, 0)};
  s.add_fluid(m, pts);
  CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("overlaps fluid particle"), ConfigError);
}

TEST_CASE("hydrostatic pressure in a settled 2D tank is close to rho g depth") {
  // 20 x 20 particles filling the tank's width; depth measured from the actual free surface
  // (the column settles by a fraction of a spacing).
  auto s = tank_scene(rheology::Newtonian{1.0}, 1, 20, 20, 20);
  for (int k = 0; k < 300; ++k) s->step();
  const double H = s->surface_height(Vec3(0.1, 0, 0), 0.02);
  CHECK(H == doctest::Approx(0.2).epsilon(0.02));
  // mean pressure over the middle half of the row at mid depth (y = 0.105 m)
  Aabb row{Vec3(0.05, 0.10, -1), Vec3(0.15, 0.11, 1)};
  const auto st = s->box_stats(row, "pressure");
  REQUIRE(st.count > 0);
  const double expected_p = 1000 * 9.81 * (H - 0.105);
  CHECK(std::abs(st.mean - expected_p) / expected_p < 0.03);
}

// docs/stability.md, no_flow: the density term of the PPE source used to pull the rows next to the
// free surface outwards every step (0.05 l0 in 0.2 s here, growing without end).
TEST_CASE("a block whose yield stress forbids flow stays in place") {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.005;
  d.gravity = Vec3(0, -9.81, 0);
  d.threads = 1;
  Scene s(d);
  const auto t = make_tank(0, 0, 60, 40, d.spacing);
  WallDef wd;
  wd.name = "tank";
  s.add_wall(wd, t.walls);
  std::vector<Vec3> block;
  for (int i = 20; i < 40; ++i)
    for (int j = 0; j < 20; ++j) block.emplace_back((i + 0.5) * d.spacing, (j + 0.5) * d.spacing, 0.0);
  const int m = s.add_material(MaterialDef{"stiff", 2300, rheology::Bingham{1e5, 50.0, 5e6}});
  s.add_fluid(m, block);
  s.initialize();
  const std::vector<Vec3> x0 = s.particles().position;
  while (s.time() < 0.2) s.step();
  double moved = 0;
  for (std::size_t i = 0; i < x0.size(); ++i)
    if (s.particles().kind[i] == ParticleKind::fluid) moved = std::max(moved, (s.particles().position[i] - x0[i]).norm());
  CHECK(moved < 0.01 * d.spacing);
}

// Fluid touches a thin bar (one line of particles on its axis) at R + l0/2 from its particles, not
// at l0: the collision guard must act at collision_distance times that.
namespace {
// A wall of one particle at (0.3, 0.2) (l0 = 0.01 m) without surface guard: a bar seen end-on.
WallDef bar_wall() {
  WallDef wd;
  wd.name = "bar";
  wd.surface_guard = false;
  return wd;
}
BoundaryParticles bar_particle() {
  BoundaryParticles bar;
  bar.position.emplace_back(0.3, 0.2, 0.0);
  bar.normal.emplace_back(0.0, 1.0, 0.0);
  bar.layer.push_back(1);
  return bar;
}
// 2D, l0 = 0.01 m, no gravity, one thread, dt = 1 ms: the scene of the bar tests.
SceneDef bar_scene_def() {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.01;
  d.gravity = Vec3(0, 0, 0);
  d.threads = 1;
  d.dt_max = 1e-3;
  return d;
}
// A tank far away (it keeps the fluid "inside") and the bar wall wd on its one particle.
void add_tank_and_bar(Scene& s, const WallDef& wd) {
  const auto t = make_tank(0, 0, 60, 40, 0.01);
  WallDef tank;
  tank.name = "tank";
  s.add_wall(tank, t.walls);
  s.add_wall(wd, bar_particle());
}

// One fluid particle 0.7 l0 from a one-particle bar, approaching it at 0.1 m/s, no gravity: after
// one step of 1 ms, the collision count and the particle's x velocity.
std::pair<int, double> bar_collision(double contact, double guard_time) {
  SceneDef d = bar_scene_def();
  d.guard_time = guard_time;
  Scene s(d);
  WallDef wd = bar_wall();
  wd.contact = contact;
  add_tank_and_bar(s, wd);
  const int m = s.add_material(MaterialDef{"f", 1000, rheology::Newtonian{1e-3}});
  // 0.7 l0 from the bar, approaching it: inside 0.8 l0, outside 0.8 (R + l0/2) for R = 0.3 l0.
  const std::vector<Vec3> x{Vec3(0.307, 0.2, 0)};
  s.add_fluid(m, x, Vec3(-0.1, 0, 0));
  const int c = s.step().collisions;
  const Particles& p = s.particles();
  double u = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) u = p.velocity[i].x();
  return {c, u};
}
}  // namespace

TEST_CASE("the collision guard measures thin bars by their contact distance") {
  CHECK(bar_collision(0.0, 0.0).first == 1);
  CHECK(bar_collision(0.008, 0.0).first == 0);
}

// With guard_time the guard applies min(1, dt / guard_time) of its impulse per step, so that its
// effect per unit time does not grow as dt shrinks. The guard runs twice in a step (after the
// viscous predictor and after the correction). Restitution 0.2, u = -0.1 m/s toward the bar:
// in full (guard_time 0 or <= dt) it leaves +0.02 m/s and the second pass finds nothing; at half
// strength (dt = 1 ms, guard_time 2 ms) the first pass leaves -0.1 + 0.5 * 1.2 * 0.1 = -0.04 m/s,
// still approaching, and the second -0.04 + 0.5 * 1.2 * 0.04 = -0.016 m/s.
TEST_CASE("the collision guard acts per unit time with guard_time") {
  const auto full = bar_collision(0.0, 0.0);
  CHECK(full.first == 1);
  CHECK(full.second == doctest::Approx(0.02).epsilon(1e-3));
  const auto at_dt = bar_collision(0.0, 1e-3);
  CHECK(at_dt.second == doctest::Approx(0.02).epsilon(1e-3));
  const auto half = bar_collision(0.0, 2e-3);
  CHECK(half.first == 2);
  CHECK(half.second == doctest::Approx(-0.016).epsilon(1e-3));
}

// A bar met through its geometry (WallDef::bars, stages/bars.cpp) keeps fluid R + 0.3 l0 off its
// axis whatever its particles; bad bars are refused.
TEST_CASE("bars: fluid is kept R + 0.3 l0 off the axis; a bad bar is a ConfigError") {
  Scene s(bar_scene_def());
  WallDef wd = bar_wall();
  wd.bars.push_back(RebarAxis{Vec3(0.3, 0.2, -0.5), Vec3(0.3, 0.2, 0.5), 0.003});
  WallDef bad = wd;
  bad.bars[0].b = bad.bars[0].a;
  CHECK_THROWS_WITH_AS(s.add_wall(bad, bar_particle()), doctest::Contains("bar 1: the axis end points coincide"), ConfigError);
  bad = wd;
  bad.bars[0].radius = 0;
  CHECK_THROWS_WITH_AS(s.add_wall(bad, bar_particle()), doctest::Contains("bar 1: radius: expected > 0 m"), ConfigError);
  add_tank_and_bar(s, wd);
  const int m = s.add_material(MaterialDef{"f", 1000, rheology::Newtonian{1e-3}});
  // 0.55 l0 from the axis, at rest (the collision guard leaves it): inside R + 0.3 l0 = 0.6 l0.
  s.add_fluid(m, std::vector<Vec3>{Vec3(0.3055, 0.2, 0)}, Vec3::Zero());
  const auto rep = s.step();
  CHECK(rep.collisions >= 1);
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) {
      CHECK((p.position[i] - Vec3(0.3, 0.2, 0)).norm() >= 0.006 - 1e-9);
      CHECK(p.position[i].y() == doctest::Approx(0.2));
    }
}

// The wall-surface guard (stages/guards.cpp) puts fluid that came closer than 0.3 l0 to a wall's
// surface back there; a particle behind the wall particles' own plane -- on the rim of an open
// tank, over the top row of a side wall -- is in or over the wall and is left alone (pushing it
// along the side face's normal threw it 1.1 l0 into the tank at any dt).
TEST_CASE("surface guard: fluid in front of a wall is put back, fluid over the wall's rim is left") {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.01;
  d.gravity = Vec3::Zero();
  d.threads = 1;
  Scene s(d);
  const auto t = make_tank(0, 0, 20, 10, d.spacing);  // walls up to the row centred at y = 9.5 l0
  WallDef wd;
  wd.name = "tank";
  s.add_wall(wd, t.walls);
  const int m = s.add_material(MaterialDef{"f", 1000, rheology::Newtonian{1e-3}});
  const double l0 = d.spacing;
  // In front of the left wall (its particles at x = -0.5 l0, surface at 0): 0.05 l0 from it.
  // On the rim: over the top row (0.45 l0 above its centre), 0.3 l0 behind the first layer's plane.
  s.add_fluid(m, std::vector<Vec3>{Vec3(0.05 * l0, 5.5 * l0, 0), Vec3(-0.8 * l0, 9.95 * l0, 0)});
  REQUIRE_NOTHROW(s.step());
  const Particles& p = s.particles();
  std::vector<Vec3> fluid;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) fluid.push_back(p.position[i]);
  REQUIRE(fluid.size() == 2);
  CHECK(fluid[0].x() >= 0.3 * l0 - 1e-12);       // put back 0.3 l0 in front of the surface
  CHECK(fluid[0].x() < 0.4 * l0);
  CHECK((fluid[1] - Vec3(-0.8 * l0, 9.95 * l0, 0)).norm() < 0.3 * l0);  // left on the rim
}

// PMS rigid clusters (engine/src/sim/bodies.cpp).
namespace {
std::unique_ptr<Scene> body_scene(double rho_body, Vec3 velocity, Vec3 gravity, double eta_body = 20.0,
                                  Vec3 shift = Vec3::Zero()) {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.01;
  d.gravity = gravity;
  d.threads = 1;
  auto s = std::make_unique<Scene>(d);
  const auto t = make_tank(0, 0, 30, 40, d.spacing);
  WallDef wd;
  wd.name = "tank";
  s->add_wall(wd, t.walls);
  const int mortar = s->add_material(MaterialDef{"mortar", 2150, rheology::Newtonian{20.0}});
  const int ca = s->add_material(MaterialDef{"ca", rho_body, rheology::Newtonian{eta_body}});
  // An L-shaped aggregate of four particles in the middle of a 30 x 30 bath.
  std::vector<Vec3> shape{Vec3(0.145, 0.155, 0), Vec3(0.155, 0.155, 0), Vec3(0.165, 0.155, 0), Vec3(0.145, 0.165, 0)};
  for (auto& x : shape) x += shift;
  std::vector<Vec3> bath;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      const Vec3 x((i + 0.5) * d.spacing, (j + 0.5) * d.spacing, 0);
      bool taken = false;
      for (const auto& y : shape) taken = taken || (x - y).norm() < 1e-9;
      if (!taken) bath.push_back(x);
    }
  s->add_fluid(mortar, bath);
  s->add_body(ca, shape, velocity);
  return s;
}
// How far body 0 of each scene has sunk (m, down positive) after `steps` steps from its start.
std::vector<double> sunk(std::initializer_list<Scene*> scenes, int steps) {
  std::vector<double> out;
  for (Scene* s : scenes) {
    s->initialize();
    const double y0 = s->body_centre(0).y();
    for (int k = 0; k < steps; ++k) s->step();
    out.push_back(y0 - s->body_centre(0).y());
  }
  return out;
}
std::vector<Vec3> members(const Scene& s) {
  std::vector<Vec3> out;
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == 0) out.push_back(p.position[i]);
  return out;
}
}  // namespace

TEST_CASE("a rigid body keeps its shape and moves as one") {
  auto s = body_scene(2720, Vec3(0.05, 0, 0), Vec3(0, -9.81, 0));
  REQUIRE(s->body_count() == 1);
  s->initialize();
  const auto x0 = members(*s);
  const Vec3 c0 = s->body_centre(0);
  for (int k = 0; k < 60; ++k) s->step();
  const auto x1 = members(*s);
  double worst = 0;
  for (std::size_t a = 0; a < x0.size(); ++a)
    for (std::size_t b = a + 1; b < x0.size(); ++b)
      worst = std::max(worst, std::abs((x1[a] - x1[b]).norm() - (x0[a] - x0[b]).norm()));
  CHECK(worst < 1e-12);
  // Member velocities are the rigid motion of the body.
  const Particles& p = s->particles();
  const Vec3 c = s->body_centre(0), v = s->body_velocity(0), w = s->body_angular_velocity(0);
  double off = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] == 0) off = std::max(off, (p.velocity[i] - v - w.cross(p.position[i] - c)).norm());
  CHECK(off < 1e-12);
  // Heavier than the mortar (2720 against 2150 kg/m^3): it sinks; the push to the right is damped.
  CHECK(c.y() < c0.y() - 1e-4);
  CHECK(c.x() > c0.x());
}

TEST_CASE("a body as dense as its bath sinks far less than a heavy one") {
  auto heavy = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0));
  auto neutral = body_scene(2150, Vec3::Zero(), Vec3(0, -9.81, 0));
  const auto d = sunk({heavy.get(), neutral.get()}, 100);
  CHECK(d[0] > 5 * std::abs(d[1]));
}

// The two-phase rule (rheology/pair_viscosity.hpp): mortar meets an EP as a no-slip surface,
// 2 eta_mortar, whatever the EP's own law. The old rule, the harmonic mean with 1e3 eta_EP, gave
// a soft aggregate (eta_EP = 1e-4 eta_mortar here: 3.6 instead of 40 Pa s against the mortar) a
// nearly free-slip surface, and it sank faster.
TEST_CASE("a body sinks at the same speed whatever its own viscosity: mortar meets it as a wall") {
  auto stiff = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0), 20.0);
  auto soft = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0), 2e-3);
  const auto d = sunk({stiff.get(), soft.get()}, 100);
  const double d_stiff = d[0], d_soft = d[1];
  MESSAGE("sunk: " << d_stiff << " m (EP 20 Pa s), " << d_soft << " m (EP 0.002 Pa s)");
  REQUIRE(d_stiff > 1e-4);
  CHECK(std::abs(d_soft - d_stiff) < 0.01 * d_stiff);
}

// An EP meets a no-slip wall through the mortar between them: its wall term takes its mortar
// neighbours' viscosity, not its own CA-assembly law's (docs/method.md, "Two-phase pairs"). With
// its own, a body of 1e3 times the mortar's viscosity stuck to the wall it slid along.
TEST_CASE("a body sliding down a no-slip wall feels the mortar's drag there, whatever its own viscosity") {
  const Vec3 at_wall(-0.14, 0, 0);  // the L's left column in the first fluid column, beside the tank's wall
  auto stiff = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0), 2e4, at_wall);
  auto soft = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0), 20.0, at_wall);
  auto away = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0), 20.0);
  const auto d = sunk({stiff.get(), soft.get(), away.get()}, 100);
  const double d_stiff = d[0], d_soft = d[1], d_free = d[2];
  MESSAGE("sunk beside the wall: " << d_stiff << " m (EP 2e4 Pa s), " << d_soft << " m (EP 20 Pa s); in the middle "
                                   << d_free << " m");
  REQUIRE(d_soft > 1e-4);
  CHECK(d_soft < d_free);  // the wall does hold it back
  CHECK(std::abs(d_stiff - d_soft) < 0.02 * d_soft);
}

// docs/validation.md, settling: with the repulsive MPS gradient the hydrostatic pressure exerted
// position-dependent forces on a distorted arrangement, and a heavy aggregate slowed down as if
// held by a spring (-35 % per quarter second). The consistent gradient lets it sink steadily.
TEST_CASE("a heavy body sinks at a steady speed") {
  auto s = body_scene(2720, Vec3::Zero(), Vec3(0, -9.81, 0));
  s->initialize();
  auto mean_vy = [&](double t0, double t1) {
    double sum = 0;
    int n = 0;
    while (s->time() < t1) {
      s->step();
      if (s->time() >= t0) {
        sum += s->body_velocity(0).y();
        ++n;
      }
    }
    return sum / n;
  };
  const double v1 = mean_vy(0.15, 0.3);
  const double v2 = mean_vy(0.3, 0.45);
  CHECK(v1 < 0);
  // The old gradient: -70 % from the first to the second interval; now a few % (the bath's own
  // viscous transient, rho L^2 / eta ~ 10 s here, is still running).
  CHECK(std::abs(v2 - v1) < 0.15 * std::abs(v1));
}

namespace {
// A free-falling 2D drop (no walls): after the first step from rest every particle moves at about
// g dt, so max_speed decides whether a step of a given dt is accepted.
std::unique_ptr<Scene> falling_drop(double dt_max, double max_speed, int max_retries, int solver_iterations = 5000,
                                    double max_step_motion = 1.0) {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.01;
  d.gravity = Vec3(0, -9.81, 0);
  d.threads = 1;
  d.courant = 1.0;
  d.dt_max = dt_max;
  d.max_speed = max_speed;
  d.max_retries = max_retries;
  d.solver_max_iterations = solver_iterations;
  d.max_step_motion = max_step_motion;
  auto s = std::make_unique<Scene>(d);
  std::vector<Vec3> x;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) x.emplace_back((i + 0.5) * 0.01, (j + 0.5) * 0.01, 0.0);
  s->add_fluid(s->add_material(MaterialDef{"fluid", 1000, rheology::Newtonian{1.0}}), x);
  return s;
}
}  // namespace

TEST_CASE("a failed step is rejected and retried with half the time step") {
  // dt = 10 ms gives |u| ~ 0.098 m/s > 0.07: rejected; 5 ms gives 0.049: accepted.
  auto s = falling_drop(0.01, 0.07, 4);
  const auto rep = s->step();
  CHECK(rep.rejected == 1);
  CHECK(rep.dt == doctest::Approx(0.005));
  CHECK(s->time() == doctest::Approx(0.005));
  CHECK(s->steps() == 1);
  // Without retries the same step fails.
  auto t = falling_drop(0.01, 0.07, 0);
  CHECK_THROWS_AS(t->step(), NumericalError);
}

TEST_CASE("a rejected step leaves the state as it was") {
  // The pressure solve cannot converge in one iteration: every attempt fails.
  auto s = falling_drop(0.005, 100, 2, 1);
  s->initialize();
  const Particles before = s->particles();
  CHECK_THROWS_WITH_AS(s->step(), doctest::Contains("rejected 3 times"), SolverError);
  const Particles& after = s->particles();
  CHECK(s->time() == 0);
  CHECK(s->steps() == 0);
  bool same = true;
  for (std::size_t i = 0; i < after.size(); ++i)
    same = same && after.position[i] == before.position[i] && after.velocity[i] == before.velocity[i] &&
           after.pressure[i] == before.pressure[i] && after.velocity_old[i] == before.velocity_old[i];
  CHECK(same);
}


TEST_CASE("a run that fails writes its last good state as a frame and records the fault") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("scc_fault_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // Free fall: |u| passes max_speed = 0.2 m/s after about 0.02 s, whatever the retries do.
  auto s = falling_drop(0.005, 0.2, 2);
  RunDef d;
  d.t_end = 1;
  d.output = (dir / "fault.h5").string();
  d.output_every = 10;  // only the first frame on schedule
  d.progress = false;
  d.checkpoint_file = (dir / "fault.ckpt.h5").string();
  CHECK_THROWS_WITH_AS(s->run(d), doctest::Contains("rejected 3 times"), NumericalError);
  const double t_good = s->time();
  CHECK(t_good > 0.01);
  hid_t f = H5Fopen(d.output.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  auto attr = [&](const char* obj, const char* name) {
    double v = NAN;
    hid_t a = H5Aopen_by_name(f, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
      H5Aread(a, H5T_NATIVE_DOUBLE, &v);
      H5Aclose(a);
    }
    return v;
  };
  CHECK(attr("/frames/00001", "time") == t_good);  // the last good state, after the scheduled frame 0
  CHECK(attr("/meta", "fault_time") == t_good);
  CHECK(attr("/meta", "fault_step") == double(s->steps() + 1));
  CHECK(H5Aexists_by_name(f, "/meta", "fault", H5P_DEFAULT) > 0);
  H5Fclose(f);
  CHECK(fs::exists(d.checkpoint_file));  // the last good state, to continue from
  // on_fault = "stop": no retry, the first failure ends the run
  auto t = falling_drop(0.005, 0.2, 2);
  d.on_fault = "stop";
  d.output.clear();
  d.checkpoint_file.clear();
  try {
    t->run(d);
    FAIL("expected a NumericalError");
  } catch (const NumericalError& e) {
    CHECK(std::string(e.what()).find("rejected") == std::string::npos);
    CHECK(std::string(e.what()).find("above max_speed") != std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("a particle that jumps more than max_step_motion fails the step") {
  // Free fall at dt = 10 ms: the first step moves a particle g dt^2 = 1e-3 m = 0.1 l0, the second
  // 0.2 l0; a limit of 0.15 l0 lets the first pass and fails the second.
  auto s = falling_drop(0.01, 100, 0, 5000, 0.15);
  CHECK_NOTHROW(s->step());
  CHECK_THROWS_WITH_AS(s->step(), doctest::Contains("l0 in one step"), NumericalError);
  auto t = falling_drop(0.01, 100, 0, 5000, 0.25);
  CHECK_NOTHROW(t->step());
  CHECK_NOTHROW(t->step());
}

namespace {
// An empty 2D tank wx x wy l0 (l0 = 10 mm, dt_max 2 ms, gravity, 1 thread) for the body guard tests.
std::unique_ptr<Scene> empty_tank(int wx, int wy) {
  SceneDef d;
  d.dim = 2;
  d.spacing = 0.01;
  d.gravity = Vec3(0, -9.81, 0);
  d.threads = 1;
  d.dt_max = 2e-3;
  auto s = std::make_unique<Scene>(d);
  const auto t = make_tank(0, 0, wx, wy, d.spacing);
  WallDef wd;
  wd.name = "tank";
  s->add_wall(wd, t.walls);
  return s;
}
}  // namespace

// The surface guard for bodies (stages/guards.cpp, body_wall_guard): a member's position comes
// from its body's pose, so the guard moves the body. A 3-EP bar falls at 1 m/s onto the floor of
// an empty tank: every member stays at least 0.3 l0 off the floor's surface, the shape is kept.
TEST_CASE("a body that hits a wall is kept off it as a whole and keeps its shape") {
  auto s = empty_tank(30, 40);
  const double l0 = s->def().spacing;
  const int ca = s->add_material(MaterialDef{"ca", 2700, rheology::Newtonian{20.0}});
  const std::vector<Vec3> shape{Vec3(0.145, 0.02, 0), Vec3(0.155, 0.02, 0), Vec3(0.165, 0.022, 0)};
  s->add_body(ca, shape, Vec3(0, -1.0, 0));
  s->initialize();
  double lowest = 1;
  for (int k = 0; k < 60; ++k) {
    s->step();
    for (const auto& x : members(*s)) lowest = std::min(lowest, x.y());
  }
  const auto m = members(*s);
  REQUIRE(m.size() == 3);
  MESSAGE("lowest member centre over 60 steps: " << lowest << " m (floor surface at 0)");
  CHECK(lowest >= 0.3 * l0 - 1e-12);
  CHECK(std::abs((m[1] - m[0]).norm() - (shape[1] - shape[0]).norm()) < 1e-12);
  CHECK(std::abs((m[2] - m[0]).norm() - (shape[2] - shape[0]).norm()) < 1e-12);
}

namespace {
// The empty tank, 40 x 20 l0, with a plate of boundary particles (3 layers, 6 high, face at
// x = 0.055 m, normals +x) that moves along +x at `speed`. Returns the scene and the plate's wall id.
std::pair<std::unique_ptr<Scene>, int> pushing_plate(double speed) {
  auto s = empty_tank(40, 20);
  const double l0 = s->def().spacing;
  BoundaryParticles plate;
  for (int layer = 1; layer <= 3; ++layer)
    for (int j = 0; j < 6; ++j) {
      plate.position.emplace_back(0.05 - (layer - 1) * l0, (j + 0.5) * l0, 0.0);
      plate.normal.emplace_back(1.0, 0.0, 0.0);
      plate.layer.push_back(static_cast<std::int8_t>(layer));
    }
  WallDef pd;
  pd.name = "plate";
  const int pw = s->add_wall(pd, plate);
  s->set_wall_motion(pw, [speed](double time) { return Vec3(speed * time, 0, 0); });
  return {std::move(s), pw};
}

// The smallest distance of a particle of body 0 to the particles of wall `wall`.
double closest_to_wall(const Scene& s, int wall) {
  const Particles& p = s.particles();
  double closest = 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] != 0) continue;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (p.kind[j] == ParticleKind::wall && p.wall[j] == wall) closest = std::min(closest, (p.position[i] - p.position[j]).norm());
  }
  return closest;
}
}  // namespace

// The same for a moving wall (the lifting gate, the slump cone): a plate of boundary particles
// pushed at 0.5 m/s along the floor of an empty tank meets a 3-EP bar lying on it. The bar is
// pushed ahead as a whole: no member comes closer than 0.8 l0 to a particle of the plate (the
// collision guard alone changes one member's velocity, which the body shares out over its members).
TEST_CASE("a moving wall pushes a body ahead of it as a whole") {
  auto [s, pw] = pushing_plate(0.5);
  const double l0 = s->def().spacing;
  const int ca = s->add_material(MaterialDef{"ca", 2700, rheology::Newtonian{20.0}});
  const std::vector<Vec3> shape{Vec3(0.075, 0.005, 0), Vec3(0.085, 0.005, 0), Vec3(0.095, 0.005, 0)};
  s->add_body(ca, shape, Vec3::Zero());
  s->initialize();
  double closest = 1;
  for (int k = 0; k < 100; ++k) {
    s->step();
    closest = std::min(closest, closest_to_wall(*s, pw));
  }
  const auto m = members(*s);
  MESSAGE("closest member - plate distance over 100 steps: " << closest / l0 << " l0; bar at x = " << m[0].x());
  CHECK(closest >= 0.8 * l0 - 1e-9);
  CHECK(m[0].x() > 0.05 + 0.5 * 0.2);  // ahead of the plate, which has moved 0.1 m
  CHECK(std::abs((m[2] - m[0]).norm() - (shape[2] - shape[0]).norm()) < 1e-12);
}
