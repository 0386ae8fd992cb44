// Casting sequences (engine/src/sim/casting.cpp): an inlet pours rate x time within one layer of
// particles, an outlet counts what it takes out, a wall taken away between stages, a staged run
// that equals one long run, a run with an inlet continued from its checkpoint bit for bit, one
// HDF5 file over the stages with a changing particle count, and the errors on bad input.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "scc/core/error.hpp"
#include "scc/sim/scene.hpp"
#include "tank.hpp"

using namespace scc;
namespace fs = std::filesystem;

namespace {

constexpr double l0 = 0.01;

// A 2D open tank of wx x wy cells (3 layers of wall particles) and, with a panel, a wall of one
// cell's thickness at x = panel_x (cells) across the lower `panel_h` cells (a gate).
std::unique_ptr<Scene> tank(int wx, int wy, int panel_x = -1, int panel_h = 0) {
  SceneDef d;
  d.dim = 2;
  d.spacing = l0;
  d.gravity = Vec3(0, -9.81, 0);
  d.threads = 1;
  d.dt_max = 0.002;
  auto s = std::make_unique<Scene>(d);
  const BoundaryParticles w = test::open_tank_walls(wx, wy, l0);
  WallDef wd;
  wd.name = "tank";
  s->add_wall(wd, w);
  if (panel_x >= 0) {
    BoundaryParticles g;
    for (int j = 0; j < panel_h; ++j) {
      g.position.emplace_back((panel_x + 0.5) * l0, (j + 0.5) * l0, 0.0);
      g.normal.emplace_back(-1.0, 0.0, 0.0);
      g.layer.push_back(1);
    }
    WallDef gd;
    gd.name = "panel";
    s->add_wall(gd, g);
  }
  s->add_material(MaterialDef{"paste", 2000, rheology::Newtonian{1.0}});
  return s;
}

void fill(Scene& s, int i0, int i1, int j1) {
  std::vector<Vec3> x;
  for (int i = i0; i < i1; ++i)
    for (int j = 0; j < j1; ++j) x.emplace_back((i + 0.5) * l0, (j + 0.5) * l0, 0.0);
  s.add_fluid(0, x);
}

InletDef hose(double rate) {
  InletDef in;
  in.name = "hose";
  in.material = 0;
  in.position = Vec3(0.15, 0.22, 0);
  in.direction = Vec3(0, -1, 0);
  in.radius = 0.03;  // 6 lattice points across
  in.rate = rate;
  return in;
}

RunDef quiet(double t_end) {
  RunDef d;
  d.t_end = t_end;
  d.progress = false;
  return d;
}

long fluid_of(const Scene& s) {
  long n = 0;
  for (auto k : s.particles().kind) n += k == ParticleKind::fluid;
  return n;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("scc_cast_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void check_same_state(const Scene& a, const Scene& b) {
  const Particles &p = a.particles(), &q = b.particles();
  REQUIRE(p.size() == q.size());
  long differ = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    differ += p.position[i] != q.position[i] || p.velocity[i] != q.velocity[i] || p.pressure[i] != q.pressure[i] ||
              p.id[i] != q.id[i];
  CHECK(differ == 0);
  CHECK(a.time() == b.time());
  CHECK(a.steps() == b.steps());
}

double attr_double(hid_t obj, const char* name) {
  double v = NAN;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}

long long attr_int(hid_t obj, const char* name) {
  long long v = -1;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_LLONG, &v);
  H5Aclose(a);
  return v;
}

std::vector<double> dataset(hid_t g, const char* name) {
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  return v;
}

}  // namespace

TEST_CASE("an inlet pours rate x time within one layer of particles, on the lattice") {
  for (double rate : {0.004, 0.012}) {
    CAPTURE(rate);
    auto s = tank(30, 30);
    const long walls = static_cast<long>(s->particles().size());
    s->add_inlet(hose(rate));
    const RunReport r = s->run(quiet(0.3));
    const InletTotals t = s->inlet_totals(0);
    const double layer = 6 * l0 * l0;
    CHECK(t.asked == doctest::Approx(rate * r.time).epsilon(1e-9));  // from t = 0 to the run's end
    CHECK(t.poured <= t.asked + 1e-12);
    CHECK(t.asked - t.poured < layer);
    CHECK(t.owed == doctest::Approx(t.asked - t.poured).epsilon(1e-9));
    CHECK(t.particles == fluid_of(*s));
    CHECK(r.poured == t.particles);
    CHECK(t.poured == doctest::Approx(double(t.particles) * l0 * l0));
    // new particles get new ids, after those of the set-up
    std::set<std::int64_t> ids;
    for (std::size_t i = 0; i < s->particles().size(); ++i) {
      ids.insert(s->particles().id[i]);
      if (s->particles().kind[i] == ParticleKind::fluid) CHECK(s->particles().id[i] >= walls);
    }
    CHECK(ids.size() == s->particles().size());
  }
}

TEST_CASE("a rectangular exit whose ends fall on lattice points pours its own width, not a point more") {
  auto s = tank(20, 30);
  InletDef in = hose(0.006);
  in.shape = InletShape::rectangle;
  in.width = 0.06;                        // 6 l0
  in.position = Vec3(0.105, 0.22, 0);     // ends at 0.075 and 0.135, both lattice points
  s->add_inlet(in);
  s->run(quiet(0.3));
  const InletTotals t = s->inlet_totals(0);
  REQUIRE(t.particles > 12);
  CHECK(t.particles % 6 == 0);  // whole layers of 6 (both ends in: layers of 7)
  CHECK(t.asked - t.poured < 6 * l0 * l0);
  double lo = 1, hi = 0;
  for (std::size_t i = 0; i < s->particles().size(); ++i)
    if (s->particles().kind[i] == ParticleKind::fluid && s->particles().position[i].y() > 0.2) {
      lo = std::min(lo, s->particles().position[i].x());
      hi = std::max(hi, s->particles().position[i].x());
    }
  // [0.075, 0.135): the point at 0.135 is not the exit's (the stream under it may spread a little)
  CHECK(lo > 0.075 - 0.002);
  CHECK(lo < 0.075 + 0.002);
  CHECK(hi > 0.125 - 0.002);
  CHECK(hi < 0.125 + 0.002);
}

TEST_CASE("a nozzle above a rising pool keeps its rate, and an exit under the concrete is reported blocked") {
  // A 6 l0 exit 0.25 m up in a tank 0.12 m wide: the pool rises at rate / width, 0.17 m/s.
  auto s = tank(12, 40);
  InletDef in = hose(0.02);
  in.shape = InletShape::rectangle;
  in.width = 0.06;
  in.position = Vec3(0.06, 0.25, 0);
  in.speed = 1.0;
  s->add_inlet(in);
  const double layer = 6 * l0 * l0, width = 0.12;
  double behind = 0;  // the most owed after a step while the pool was below the exit
  long steps_below = 0;
  // Until the pool (poured / width, the concrete that fell) is 3 l0 below the exit: never a layer behind.
  s->run(quiet(3.0), [&](const StepReport&) {
    const InletTotals t = s->inlet_totals(0);
    behind = std::max(behind, t.owed);
    ++steps_below;
    return t.poured / width < 0.25 - 3 * l0;
  });
  const InletTotals a = s->inlet_totals(0);
  CHECK(a.poured / width >= 0.25 - 3 * l0);
  CHECK(steps_below > 300);
  CHECK(behind < layer);
  CHECK(a.blocked == 0);
  CHECK(a.owed_max < layer);
  CHECK(a.asked - a.poured < layer);
  double top = 0;  // the pool really stands under the exit: the highest particle below the stream
  for (std::size_t i = 0; i < s->particles().size(); ++i)
    if (s->particles().kind[i] == ParticleKind::fluid && std::abs(s->particles().position[i].x() - 0.06) > 0.04)
      top = std::max(top, s->particles().position[i].y());
  CHECK(top > 0.25 - 6 * l0);
  // Pouring on until the concrete stands 5 l0 over the exit: it falls behind, and says so.
  s->run(quiet(s->time() + 0.8));
  const InletTotals b = s->inlet_totals(0);
  CHECK(b.blocked > 0);
  CHECK(b.owed_max >= layer);
  CHECK(b.poured + b.owed == doctest::Approx(b.asked).epsilon(1e-9));  // late, not lost
}

TEST_CASE("an inlet whose rate and position are functions of time pours what the rate integrates to") {
  auto s = tank(40, 30);
  InletDef in = hose(0);
  in.position_fn = [](double t) { return Vec3(0.08 + 0.4 * std::min(t, 0.5), 0.22, 0); };  // moves 0.2 m
  in.rate_fn = [](double t) { return t < 0.2 ? 0.01 : 0.0; };                              // stops at 0.2 s
  s->add_inlet(in);
  s->run(quiet(0.35));
  const InletTotals t = s->inlet_totals(0);
  CHECK(t.asked == doctest::Approx(0.01 * 0.2).epsilon(0.02));  // to the step that passes 0.2 s
  CHECK(t.asked - t.poured < 6 * l0 * l0);
  CHECK(t.t_last < 0.2 + 1e-9);
  // the hose moved: the particles span more than the exit's width
  double lo = 1, hi = 0;
  for (std::size_t i = 0; i < s->particles().size(); ++i)
    if (s->particles().kind[i] == ParticleKind::fluid) {
      lo = std::min(lo, s->particles().position[i].x());
      hi = std::max(hi, s->particles().position[i].x());
    }
  CHECK(hi - lo > 0.1);
}

TEST_CASE("an outlet counts what it takes out") {
  auto s = tank(30, 30);
  fill(*s, 0, 30, 10);
  const long before = fluid_of(*s);
  OutletDef o;
  o.name = "drain";
  o.region = Aabb{Vec3(0.0, 0.0, -1), Vec3(0.05, 0.03, 1)};  // a sink in a corner of the floor
  s->add_outlet(o);
  const RunReport r = s->run(quiet(0.2));
  const OutletTotals t = s->outlet_totals(0);
  CHECK(t.particles >= 15);  // the 5 x 3 particles that sat there at once, and more that followed
  CHECK(t.particles + fluid_of(*s) == before);
  CHECK(r.drained == t.particles);
  CHECK(t.volume == doctest::Approx(double(t.particles) * l0 * l0));
  for (std::size_t i = 0; i < s->particles().size(); ++i)
    if (s->particles().kind[i] == ParticleKind::fluid) {
      const Vec3& x = s->particles().position[i];
      CHECK_FALSE((x.x() <= 0.05 && x.y() <= 0.03));
    }
}

TEST_CASE("a wall taken away between stages lets the fluid go; what rested on it is reported") {
  auto s = tank(40, 30, 15, 20);
  fill(*s, 0, 15, 15);
  s->run(quiet(0.05));
  const double x_before = s->flow_front(0, 1);
  CHECK(x_before < 0.16);
  const long walls_before = static_cast<long>(s->particles().size()) - fluid_of(*s);
  const long touching = s->remove_wall(s->wall_id("panel"), false);
  CHECK(touching >= 14);  // the column of fluid beside it
  CHECK(s->wall_removed(1));
  CHECK(static_cast<long>(s->particles().size()) - fluid_of(*s) == walls_before - 20);
  CHECK_THROWS_WITH_AS(s->remove_wall(1), doctest::Contains("removed already"), ConfigError);
  CHECK_THROWS_WITH_AS(s->remove_wall(0), doctest::Contains("last wall"), ConfigError);
  s->run(quiet(0.25));
  CHECK(s->flow_front(0, 1) > 0.2);  // the column collapsed into the second half
}

TEST_CASE("a staged sequence where nothing changes between stages equals one long run") {
  auto one = tank(30, 30);
  fill(*one, 0, 10, 10);
  one->add_inlet(hose(0.006));
  one->run(quiet(0.12));
  auto staged = tank(30, 30);
  fill(*staged, 0, 10, 10);
  staged->add_inlet(hose(0.006));
  staged->run(quiet(0.05));
  staged->run(quiet(0.09));
  staged->run(quiet(0.12));
  check_same_state(*one, *staged);
  CHECK(one->inlet_totals(0).poured == staged->inlet_totals(0).poured);
  CHECK(one->inlet_totals(0).owed == staged->inlet_totals(0).owed);
}

TEST_CASE("a run with a moving inlet and an outlet continued from its checkpoint is bit-identical") {
  const fs::path dir = fresh_dir("ckpt");
  auto make = [] {
    auto s = tank(30, 30);
    fill(*s, 0, 30, 4);
    InletDef in = hose(0.03);
    in.position_fn = [](double t) { return Vec3(0.1 + 0.5 * t, 0.22, 0); };
    s->add_inlet(in);
    OutletDef o;
    o.name = "drain";
    o.region = Aabb{Vec3(0.25, 0.0, -1), Vec3(0.30, 0.02, 1)};
    s->add_outlet(o);
    return s;
  };
  RunDef d;
  d.t_end = 0.1;
  d.progress = false;
  d.output_every = 0.01;
  d.checkpoint_every = 0.02;
  auto ref = make();
  d.output = (dir / "ref.h5").string();
  d.checkpoint_file = (dir / "ref.ckpt.h5").string();
  const RunReport rref = ref->run(d);
  REQUIRE(ref->inlet_totals(0).particles > 20);
  struct Stop {};
  auto a = make();
  d.output = (dir / "cut.h5").string();
  d.checkpoint_file = (dir / "cut.ckpt.h5").string();
  CHECK_THROWS_AS(a->run(d, [](const StepReport& r) {
    if (r.time > 0.067) throw Stop{};
    return true;
  }), Stop);
  auto b = make();
  d.restart = d.checkpoint_file;
  const RunReport rb = b->run(d);
  CHECK(rb.restarted);
  CHECK(rb.steps == rref.steps);
  CHECK(rb.poured == rref.poured);
  CHECK(rb.drained == rref.drained);
  check_same_state(*ref, *b);
  CHECK(b->inlet_totals(0).poured == ref->inlet_totals(0).poured);
  CHECK(b->inlet_totals(0).owed == ref->inlet_totals(0).owed);
  CHECK(b->outlet_totals(0).particles == ref->outlet_totals(0).particles);
  fs::remove_all(dir);
}

TEST_CASE("a staged sequence with a wall removed continues from a checkpoint in its second stage") {
  const fs::path dir = fresh_dir("staged");
  struct Stop {};
  // stage 1: fluid behind a panel; stage 2: the panel taken away, a hose pours
  auto sequence = [&](Scene& s, const std::string& name, bool stop, const std::string& restart) {
    RunDef d1 = quiet(0.03);
    d1.output = (dir / (name + ".h5")).string();
    d1.output_every = 0.01;
    d1.checkpoint_file = (dir / (name + ".ckpt.h5")).string();
    d1.checkpoint_every = 0.01;
    d1.restart = restart;
    d1.stage = "rest";
    s.run(d1);
    s.remove_wall(s.wall_id("panel"), false);
    s.add_inlet(hose(0.03));
    RunDef d2 = d1;
    d2.t_end = 0.09;
    d2.stage = "open";
    d2.append = true;
    d2.restart.clear();
    return s.run(d2, [&](const StepReport& r) {
      if (stop && r.time > 0.062) throw Stop{};
      return true;
    });
  };
  auto make = [] {
    auto s = tank(40, 30, 15, 20);
    fill(*s, 0, 15, 12);
    return s;
  };
  auto ref = make();
  const RunReport r2 = sequence(*ref, "ref", false, "");
  CHECK(r2.stage == "open");
  auto a = make();
  CHECK_THROWS_AS(sequence(*a, "cut", true, ""), Stop);
  auto b = make();
  const RunReport b2 = sequence(*b, "cut", false, (dir / "cut.ckpt.h5").string());
  CHECK(b2.restarted);
  check_same_state(*ref, *b);
  CHECK(b->wall_removed(1));

  // One file over both stages: every frame reads, the particle count changes, ids stay.
  hid_t f = H5Fopen((dir / "ref.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  hid_t st0 = H5Gopen2(f, "/meta/stages/00000", H5P_DEFAULT), st1 = H5Gopen2(f, "/meta/stages/00001", H5P_DEFAULT);
  REQUIRE(st0 >= 0);
  REQUIRE(st1 >= 0);
  const long long first1 = attr_int(st1, "first_frame");
  CHECK(attr_int(st0, "first_frame") == 0);
  CHECK(first1 == attr_int(st0, "frames"));  // its last frame was replaced by the scene after the changes
  CHECK(attr_double(st1, "t_start") == doctest::Approx(attr_double(st0, "t_end")));
  CHECK(attr_double(st1, "t_end") == doctest::Approx(ref->time()));
  const long long frames = first1 + attr_int(st1, "frames");
  H5Gclose(st0);
  H5Gclose(st1);
  std::set<std::size_t> counts;
  std::vector<double> ids0;
  double t_prev = -1;
  for (long long k = 0; k < frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/%05lld", k);
    hid_t g = H5Gopen2(f, name, H5P_DEFAULT);
    REQUIRE(g >= 0);
    const double t = attr_double(g, "time");
    CHECK(t > t_prev);
    t_prev = t;
    const auto id = dataset(g, "id");
    const auto pos = dataset(g, "position");
    CHECK(pos.size() == 3 * id.size());
    counts.insert(id.size());
    if (k == 0) ids0 = id;
    if (k == frames - 1) {
      // every fluid particle of the first frame is still there (nothing left the tank)
      std::set<double> last(id.begin(), id.end());
      hid_t g0 = H5Gopen2(f, "/frames/00000", H5P_DEFAULT);
      const auto kind = dataset(g0, "kind");
      H5Gclose(g0);
      long missing = 0;
      for (std::size_t i = 0; i < ids0.size(); ++i) missing += kind[i] == 0 && !last.count(ids0[i]);
      CHECK(missing == 0);
    }
    H5Gclose(g);
  }
  char after[32];
  std::snprintf(after, sizeof after, "/frames/%05lld", frames);
  CHECK(H5Lexists(f, after, H5P_DEFAULT) == 0);
  CHECK(counts.size() > 2);  // the panel went, the hose poured
  H5Fclose(f);
  fs::remove_all(dir);
}

TEST_CASE("bad inlets, outlets and stage changes stop with the cause") {
  auto s = tank(30, 30, 15, 10);
  fill(*s, 0, 10, 5);
  s->initialize();
  InletDef in = hose(0.004);
  in.position = Vec3(0.5, 0.2, 0);
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("outside the formwork"), ConfigError);
  in = hose(0.004);
  in.position = Vec3(0.1, 0.012, 0);
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("points into wall 'tank'"), ConfigError);
  in = hose(0.004);
  in.position = Vec3(0.1, 0.2, 0);
  in.direction = Vec3(1, 0, 0);
  in.radius = 0.01;
  in.position = Vec3(0.135, 0.05, 0);
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("points into wall 'panel'"), ConfigError);
  in = hose(-1);
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("rate: expected >= 0"), ConfigError);
  in = hose(NAN);
  CHECK_THROWS_AS(s->add_inlet(in), ConfigError);
  in = hose(0.004);
  in.speed = -2;
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("speed: expected >= 0"), ConfigError);
  in = hose(0.05);
  in.speed = 0.5;  // 6 points x 0.01 m x 0.5 m/s = 0.03 m^2/s
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("needs an exit speed of at least"), ConfigError);
  in = hose(0.5);  // 0.5 m^2/s x 2 ms = 1e-3 m^2: more than a layer of 6e-4 m^2
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("layers of particles per step at dt = 0.002 s"), ConfigError);
  in = hose(0.004);
  in.radius = 0.002;
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("radius: expected >= l0/2"), ConfigError);
  in = hose(0.004);
  in.material = 7;
  CHECK_THROWS_WITH_AS(s->add_inlet(in), doctest::Contains("an existing material"), ConfigError);
  CHECK(s->inlet_count() == 0);
  s->add_inlet(hose(0.004));
  CHECK_THROWS_WITH_AS(s->add_inlet(hose(0.004)), doctest::Contains("already defined"), ConfigError);
  OutletDef o;
  o.name = "drain";
  o.region = Aabb{Vec3(0.1, 0.1, 0), Vec3(0.0, 0.2, 0)};
  CHECK_THROWS_WITH_AS(s->add_outlet(o), doctest::Contains("min < max"), ConfigError);
  // a hose moving into a wall during the run
  InletDef moving = hose(0.02);
  moving.name = "moving";
  moving.position = Vec3(0.22, 0.2, 0);
  moving.position_fn = [](double t) { return Vec3(0.22, 0.2 - 4 * t, 0); };
  s->add_inlet(moving);
  CHECK_THROWS_WITH_AS(s->run(quiet(0.1)), doctest::Contains("inlet 'moving'"), ConfigError);
  // changes while a run is going
  auto r = tank(30, 30);
  fill(*r, 0, 10, 5);
  CHECK_THROWS_WITH_AS(r->run(quiet(0.01), [&](const StepReport&) {
    r->add_inlet(hose(0.004));
    return true;
  }), doctest::Contains("not allowed while a run is going"), ConfigError);
  CHECK_THROWS_WITH_AS(r->run(quiet(0.02), [&](const StepReport&) {
    r->remove_wall(0);
    return true;
  }), doctest::Contains("not allowed while a run is going"), ConfigError);
}
