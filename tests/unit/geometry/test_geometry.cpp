// Geometry library: solids (analytic and CGAL mesh), lattices, wall/solid/bar sampling, fill, L-box.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "scc/core/error.hpp"
#include "scc/geometry/formwork.hpp"

using namespace scc;
using namespace scc::geometry;

namespace {

std::map<int, int> count_layers(const BoundaryParticles& bp) {
  std::map<int, int> c;
  for (auto l : bp.layer) ++c[l];
  return c;
}

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("scc_geometry_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// A cube [0, s]^3 as an OFF file with quad faces, outward oriented.
void write_off_cube(const std::filesystem::path& path, double s, bool drop_one_face = false) {
  std::ofstream f(path);
  f << "OFF\n8 " << (drop_one_face ? 5 : 6) << " 0\n";
  for (int i = 0; i < 8; ++i) f << (i & 1 ? s : 0) << ' ' << (i & 2 ? s : 0) << ' ' << (i & 4 ? s : 0) << '\n';
  f << "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n";
  if (!drop_one_face) f << "4 1 3 7 5\n";
}

}  // namespace

TEST_CASE("box: contains, distance and closest point are exact") {
  Solid b = Solid::box({0, 0, 0}, {1, 2, 3});
  CHECK(b.contains({0.5, 1, 1.5}));
  CHECK(b.contains({0, 0, 0}));  // on the surface counts as inside
  CHECK_FALSE(b.contains({1.0000001, 1, 1}));
  CHECK(b.distance({0.5, 1, 1.5}) == doctest::Approx(0.5));
  CHECK(b.distance({0.2, 1, 1.5}) == doctest::Approx(0.2));
  CHECK(b.distance({2, 3, 1}) == doctest::Approx(std::sqrt(2.0)));
  CHECK(b.distance({-1, 1, 1}) == doctest::Approx(1.0));
  Vec3 q = b.closest_point({0.5, 1.9, 1.5});
  CHECK(q.isApprox(Vec3(0.5, 2, 1.5)));
  CHECK(b.volume() == doctest::Approx(6.0));
  CHECK(b.bounds().hi.isApprox(Vec3(1, 2, 3)));
  CHECK_THROWS_AS(Solid::box({0, 0, 0}, {1, 0, 1}), ConfigError);
  Solid m = b.translated({1, 0, 0});
  CHECK(m.contains({1.5, 1, 1}));
  CHECK_FALSE(m.contains({0.5, 1, 1}));
}

TEST_CASE("cylinder and frustum: volume, inside and distance") {
  const double r = 0.1, h = 0.3;
  Solid c = Solid::cylinder({0, 0, 0}, {0, 0, h}, r);
  CHECK(c.volume() == doctest::Approx(M_PI * r * r * h).epsilon(1e-12));
  CHECK(c.contains({0.099, 0, 0.1}));
  CHECK_FALSE(c.contains({0.071, 0.071, 0.1}));  // radius 0.1004
  CHECK(c.distance({0.2, 0, 0.15}) == doctest::Approx(0.1));
  CHECK(c.distance({0, 0, 0.35}) == doctest::Approx(0.05));
  CHECK(c.distance({0.05, 0, 0.15}) == doctest::Approx(0.05));  // inside: to the side
  CHECK(c.distance({0.15, 0, 0.4}) == doctest::Approx(std::hypot(0.05, 0.1)));  // to the rim
  // Lattice count inside ~ volume / l0^3.
  Lattice lat{3, 0.01, {0, 0, 0}};
  int n = 0;
  for (const Vec3& p : lattice_points(lat, c.bounds())) n += c.contains(p);
  CHECK(n * 1e-6 == doctest::Approx(c.volume()).epsilon(0.02));
  CHECK_THROWS_AS(Solid::cylinder({0, 0, 0}, {0, 0, 1}, -1), ConfigError);

  // The slump cone: 0.1 m top radius, 0.2 m bottom, 0.3 m high (apex side up).
  Solid f = Solid::frustum({0, 0, 0}, {0, 0, 0.3}, 0.1, 0.05);
  CHECK(f.volume() == doctest::Approx(M_PI * 0.3 * (0.01 + 0.005 + 0.0025) / 3));
  CHECK(f.contains({0.074, 0, 0.15}));
  CHECK_FALSE(f.contains({0.076, 0, 0.15}));
  // Distance from a point on the axis plane to the slanted side: (0.2, 0.15) to line rho = 0.1 - s/6.
  double d = (0.2 - 0.075) * std::cos(std::atan(1.0 / 6));
  CHECK(f.distance({0, 0.2, 0.15}) == doctest::Approx(d));
  CHECK(f.bounds().lo.isApprox(Vec3(-0.1, -0.1, 0)));
}

TEST_CASE("mesh: an OFF cube reads and agrees with the box") {
  auto dir = temp_dir();
  write_off_cube(dir / "cube.off", 0.1);
  Solid m = Solid::mesh((dir / "cube.off").string());
  Solid b = Solid::box({0, 0, 0}, {0.1, 0.1, 0.1});
  CHECK(m.volume() == doctest::Approx(1e-3));
  CHECK(m.describe().find("cube.off") != std::string::npos);
  int agree = 0, total = 0;
  Lattice lat{3, 0.01, {-0.003, -0.002, -0.001}};
  for (const Vec3& p : lattice_points(lat, {{-0.02, -0.02, -0.02}, {0.12, 0.12, 0.12}})) {
    ++total;
    agree += m.contains(p) == b.contains(p);
    if (!b.contains(p)) CHECK(m.distance(p) == doctest::Approx(b.distance(p)).epsilon(1e-9));
  }
  CHECK(total > 2000);
  CHECK(agree == total);
  CHECK(m.closest_point({0.05, 0.05, 0.2}).isApprox(Vec3(0.05, 0.05, 0.1)));
  // Translated meshes move their inside test too.
  Solid t = m.translated({1, 0, 0});
  CHECK(t.contains({1.05, 0.05, 0.05}));
  CHECK_FALSE(t.contains({0.05, 0.05, 0.05}));
  // A solid written and read back: the faceted cylinder keeps its volume to the facet error.
  Solid c = Solid::cylinder({0, 0, 0}, {0, 0, 0.2}, 0.05);
  c.write((dir / "cyl.off").string());
  Solid cm = Solid::mesh((dir / "cyl.off").string());
  CHECK(cm.volume() == doctest::Approx(c.volume()).epsilon(0.002));
  CHECK(cm.contains({0.04, 0, 0.1}));
  CHECK_FALSE(cm.contains({0.06, 0, 0.1}));
  std::filesystem::remove_all(dir);
}

TEST_CASE("mesh: an open surface is a ConfigError naming the file; a missing file an IoError") {
  auto dir = temp_dir();
  write_off_cube(dir / "open_cube.off", 0.1, true);
  try {
    Solid::mesh((dir / "open_cube.off").string());
    FAIL("expected ConfigError");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("open_cube.off") != std::string::npos);
    CHECK(std::string(e.what()).find("closed") != std::string::npos);
  }
  CHECK_THROWS_AS(Solid::mesh((dir / "none.off").string()), IoError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("fill: a 0.1 m box at l0 = 0.01 gives 1000 points in 3D and 100 in 2D") {
  Formwork fw{{Solid::box({0, 0, 0}, {0.1, 0.1, 0.1})}, {}, {}};
  auto pts = fill(fw.cavity[0], fw, Lattice{3, 0.01, {0, 0, 0}});
  CHECK(pts.size() == 1000);
  for (const Vec3& p : pts) CHECK(fw.cavity[0].distance(p) >= 0.005 - 1e-9);
  Formwork fw2{{Solid::box({0, 0, -0.5}, {0.1, 0.1, 0.5})}, {}, {}};
  auto pts2 = fill(fw2.cavity[0], fw2, Lattice{2, 0.01, {0, 0, 0}});
  CHECK(pts2.size() == 100);
  for (const Vec3& p : pts2) CHECK(p.z() == 0.0);
  // Deterministic: same call, same order.
  CHECK(fill(fw.cavity[0], fw, Lattice{3, 0.01, {0, 0, 0}}) == pts);
}

TEST_CASE("sample_walls: a closed box has 3 layers with the right counts, unit inward normals") {
  const double l0 = 0.01;
  Solid box = Solid::box({0, 0, 0}, {0.1, 0.1, 0.1});
  Formwork fw{{box}, {}, {}};
  auto bp = sample_walls(fw, Lattice{3, l0, {0, 0, 0}}, 3);
  auto c = count_layers(bp);
  // Faces, edges (rounded: distance <= layer * l0) and corners, counted by hand for a 10^3 cavity:
  // layer 1: 6*100 + 12*10 + 8; layer 2: 600 + 12*10*2 + 8*3; layer 3: 600 + 12*10*5 + 8*13.
  CHECK(c[1] == 728);
  CHECK(c[2] == 864);
  CHECK(c[3] == 1304);
  CHECK(c.size() == 3);
  const Vec3 mid(0.05, 0.05, 0.05);
  for (std::size_t i = 0; i < bp.position.size(); ++i) {
    CHECK_FALSE(box.contains(bp.position[i]));
    CHECK(bp.normal[i].norm() == doctest::Approx(1.0));
    CHECK(bp.normal[i].dot(mid - bp.position[i]) > 0);
  }
  // A face particle's normal is the face normal.
  for (std::size_t i = 0; i < bp.position.size(); ++i)
    if (bp.position[i].isApprox(Vec3(0.045, 0.055, -0.015))) CHECK(bp.normal[i].isApprox(Vec3(0, 0, 1)));

  auto bp2 = sample_walls(Formwork{{Solid::box({0, 0, -0.5}, {0.1, 0.1, 0.5})}, {}, {}}, Lattice{2, l0, {0, 0, 0}});
  auto c2 = count_layers(bp2);
  CHECK(c2[1] == 44);  // 4*10 + 4
  CHECK(c2[2] == 48);  // 4*10 + 4*2
  CHECK(c2[3] == 60);  // 4*10 + 4*5
}

TEST_CASE("sample_walls: an open top has no particles above it; obstacles get inner layers") {
  const double l0 = 0.01;
  Solid box = Solid::box({0, 0, 0}, {0.1, 0.1, 0.1});
  Formwork fw{{box}, {Solid::box({-1, -1, 0.1}, {1.1, 1.1, 1.1})}, {}};
  auto bp = sample_walls(fw, Lattice{3, l0, {0, 0, 0}});
  double ztop = -1;
  for (const Vec3& p : bp.position) ztop = std::max(ztop, p.z());
  CHECK(ztop == doctest::Approx(0.095));
  // Closed box less its top: the top face (100 per layer) and the rounded rim above z = 0.1.
  auto c = count_layers(bp);
  CHECK(c[1] == 728 - 100 - 4 * 10 - 4);
  CHECK(c[3] == 1304 - 100 - 4 * 50 - 4 * 13);

  // An obstacle block in the middle: particles inside it, normals out of it.
  Solid block = Solid::box({0.03, 0.03, 0.0}, {0.07, 0.07, 0.04});
  Formwork fwo{{box}, {}, {block}};
  auto bo = sample_walls(fwo, Lattice{3, l0, {0, 0, 0}});
  int inside = 0;
  for (std::size_t i = 0; i < bo.position.size(); ++i)
    if (block.contains(bo.position[i])) {
      ++inside;
      CHECK(bo.normal[i].dot(bo.position[i] - Vec3(0.05, 0.05, 0.02)) > 0);
    }
  CHECK(inside == 4 * 4 * 4);  // all of it lies within 3 l0 of its surface
  CHECK(bo.position.size() == 728 + 864 + 1304 + 64);
  auto pts = fill(box, fwo, Lattice{3, l0, {0, 0, 0}});
  CHECK(pts.size() == 1000 - 64);
}

TEST_CASE("sample_solid: a plate gets layers by depth and normals out of it") {
  Solid plate = Solid::box({0.2, 0, 0}, {0.23, 0.2, 0.15});
  auto bp = sample_solid(plate, Lattice{3, 0.01, {0, 0, 0}});
  CHECK(bp.position.size() == 3 * 20 * 15);
  for (std::size_t i = 0; i < bp.position.size(); ++i) {
    const Vec3& p = bp.position[i];
    CHECK(bp.normal[i].norm() == doctest::Approx(1.0));
    CHECK_FALSE(plate.contains(p + 0.016 * bp.normal[i]));  // out: no particle is deeper than 1.5 l0
    if (std::abs(p.x() - 0.215) < 1e-9 && p.y() > 0.02 && p.y() < 0.18 && p.z() > 0.02 && p.z() < 0.13)
      CHECK(bp.layer[i] == 2);
    if (std::abs(p.x() - 0.205) < 1e-9) CHECK(bp.layer[i] == 1);
  }
}

// The L-box gate against its side walls (docs/geometry.md): with its side faces y = 0 and y = 0.2
// covered, the particles of the row next to a side wall face the fluid (-x / +x), not the wall;
// without, the corner particle's normal points into the side wall and the middle column is a
// first-layer particle too.
TEST_CASE("sample_solid: covered faces are not surfaces") {
  Solid plate = Solid::box({0.2, 0, 0}, {0.23, 0.2, 0.15});
  const Lattice lat{3, 0.01, {0, 0, 0}};
  const auto plain = sample_solid(plate, lat);
  std::array<bool, 6> covered{};
  covered[2] = covered[3] = true;  // -y, +y
  const auto gate = sample_solid(plate, lat, 3, covered);
  REQUIRE(gate.position.size() == plain.position.size());
  auto at = [](const BoundaryParticles& b, const Vec3& x) {
    for (std::size_t i = 0; i < b.position.size(); ++i)
      if ((b.position[i] - x).norm() < 1e-9) return i;
    FAIL("no particle at the point");
    return std::size_t{0};
  };
  const Vec3 corner(0.205, 0.005, 0.075), middle(0.215, 0.005, 0.075), far_corner(0.225, 0.195, 0.075);
  CHECK(plain.normal[at(plain, corner)].y() == doctest::Approx(-1.0));
  CHECK(plain.layer[at(plain, middle)] == 1);
  CHECK(gate.normal[at(gate, corner)].x() == doctest::Approx(-1.0));
  CHECK(gate.layer[at(gate, corner)] == 1);
  CHECK(gate.layer[at(gate, middle)] == 2);
  CHECK(gate.normal[at(gate, far_corner)].x() == doctest::Approx(1.0));
  // Covering is for boxes, and something must stay a surface.
  CHECK_THROWS_AS(sample_solid(Solid::cylinder({0, 0, 0}, {0, 0, 0.1}, 0.05), lat, 3, covered), ConfigError);
  std::array<bool, 6> all;
  all.fill(true);
  CHECK_THROWS_AS(sample_solid(plate, lat, 3, all), ConfigError);
}

TEST_CASE("bars: rings or an axis line, rows with clear spacing, and fill keeps off them") {
  const double l0 = 0.01;
  Lattice lat{3, l0, {0, 0, 0}};
  // R = 5 mm at l0 = 10 mm: one line of particles on the axis.
  Bar thin{{0.05, 0.05, 0}, {0.05, 0.05, 0.1}, 0.005};
  auto line = sample_bars({thin}, lat);
  CHECK(line.position.size() == 10);
  for (std::size_t i = 0; i < line.position.size(); ++i) {
    CHECK(line.position[i].head<2>().isApprox(Eigen::Vector2d(0.05, 0.05)));
    CHECK(line.normal[i].norm() == doctest::Approx(1.0));
    CHECK(std::abs(line.normal[i].z()) < 1e-12);
    CHECK(line.layer[i] == 1);
  }
  // R = 20 mm: rings of radius 15 mm, about l0 apart around (round(2 pi 15 / 10) = 9).
  Bar thick{{0, 0, 0}, {0, 0, 0.1}, 0.02};
  auto ring = sample_bars({thick}, lat);
  CHECK(ring.position.size() == 10 * 9);
  for (std::size_t i = 0; i < ring.position.size(); ++i) {
    const Vec3& p = ring.position[i];
    CHECK(std::hypot(p.x(), p.y()) == doctest::Approx(0.015));
    CHECK(ring.normal[i].isApprox(Vec3(p.x(), p.y(), 0).normalized()));
  }
  // 2D: a bar across the plane is a disc (one point here), one in the plane two lines.
  auto disc = sample_bars({Bar{{0.1, 0.1, -0.5}, {0.1, 0.1, 0.5}, 0.02}}, Lattice{2, l0, {0, 0, 0}});
  CHECK(disc.position.size() == 9);
  for (const Vec3& p : disc.position) CHECK(p.z() == 0.0);
  auto strip = sample_bars({Bar{{0, 0.1, 0}, {0.1, 0.1, 0}, 0.02}}, Lattice{2, l0, {0, 0, 0}});
  CHECK(strip.position.size() == 20);
  CHECK_THROWS_AS(sample_bars({Bar{{0, 0, 0}, {0.1, 0.1, 0.1}, 0.01}}, Lattice{2, l0, {0, 0, 0}}), ConfigError);

  // The paper's rows: 3 bars of 10 mm with 42.5 mm clear, centred across 0.2 m.
  auto bars = rebar_rows(RebarRowsDef{});
  REQUIRE(bars.size() == 9);
  CHECK(bars[0].a.y() == doctest::Approx(0.0475));
  CHECK(bars[1].a.y() == doctest::Approx(0.1));
  CHECK(bars[2].a.y() == doctest::Approx(0.1525));
  CHECK(bars[1].a.y() - bars[0].a.y() - 2 * bars[0].radius == doctest::Approx(0.0425));  // clear gap
  CHECK(bars[0].a.y() - bars[0].radius == doctest::Approx(0.0425));                       // gap to the wall
  CHECK(bars[3].a.x() == doctest::Approx(0.6));
  CHECK(bars[0].a.z() == 0.0);
  CHECK(bars[0].b.z() == doctest::Approx(0.15));
  RebarRowsDef bad;
  bad.along = bad.axis;
  CHECK_THROWS_AS(rebar_rows(bad), ConfigError);

  // fill keeps R + l0/2 from the axis: the 4 columns around a bar on a lattice corner go.
  Solid box = Solid::box({0, 0, 0}, {0.1, 0.1, 0.1});
  Formwork fw{{box}, {}, {}};
  auto pts = fill(box, fw, lat, {}, {thin});
  CHECK(pts.size() == 1000 - 40);
  for (const Vec3& p : pts) CHECK(std::hypot(p.x() - 0.05, p.y() - 0.05) >= 0.01 - 1e-9);
}

TEST_CASE("lbox: vertical room holds 24 L, the gate closes the passage, walls as documented") {
  LboxDef def;  // paper L-box, l0 = 0.01
  Lbox lb = lbox(def);
  Lattice lat{3, def.spacing, {0, 0, 0}};
  auto vertical = fill(lb.vertical_room, lb.formwork, lat, {lb.gate});
  CHECK(vertical.size() == 24000);  // 24 L / l0^3
  CHECK(lb.vertical_room.volume() == doctest::Approx(0.024));
  auto horizontal = fill(lb.horizontal_room, lb.formwork, lat, {lb.gate});
  CHECK(horizontal.size() == 77 * 20 * 15);  // 0.8 m less the 3 l0 gate, x 0.2 x 0.15

  auto walls = sample_walls(lb.formwork, lat, def.layers);
  auto gate = sample_solid(lb.gate, lat, def.layers);
  CHECK(gate.position.size() == 3 * 20 * 15);
  bool above_open_room = false, in_cavity = false, lip = false;
  for (const Vec3& p : walls.position) {
    if (p.x() > 0.23 && p.z() > 0.15) above_open_room = true;
    if (lb.formwork.contains(p)) in_cavity = true;
    if (p.x() > 0.2 && p.x() < 0.23 && p.z() > 0.15 && p.z() < 0.6) lip = true;
  }
  CHECK_FALSE(above_open_room);  // the horizontal room is open-topped by default
  CHECK_FALSE(in_cavity);
  CHECK(lip);  // the fixed wall above the passage, where the lifted gate hides
  // Lifted by 0.3 m, every gate particle above h_room is in the slot, on a fixed-wall site.
  int hidden = 0;
  for (const Vec3& p : gate.position) {
    Vec3 q = p + Vec3(0, 0, 0.3);
    bool in_slot = (q.array() >= lb.gate_slot.lo.array()).all() && (q.array() <= lb.gate_slot.hi.array()).all();
    CHECK(in_slot);
    hidden += in_slot;
  }
  CHECK(hidden == 900);
  for (const Vec3& p : gate.position)  // the closed gate hides nothing
    CHECK_FALSE(((p.array() >= lb.gate_slot.lo.array()).all() && (p.array() <= lb.gate_slot.hi.array()).all()));

  LboxDef closed = def;
  closed.horizontal_top = true;
  auto walls_closed = sample_walls(lbox(closed).formwork, lat, def.layers);
  int roof = 0;
  for (const Vec3& p : walls_closed.position)
    if (p.x() > 0.3 && p.x() < 0.9 && p.y() > 0 && p.y() < 0.2 && p.z() > 0.15) ++roof;
  CHECK(roof == 60 * 20 * 3);

  LboxDef d2 = def;
  d2.dim = 2;
  Lbox lb2 = lbox(d2);
  CHECK(fill(lb2.vertical_room, lb2.formwork, Lattice{2, 0.01, {0, 0, 0}}, {lb2.gate}).size() == 20 * 60);

  LboxDef bad = def;
  bad.h_room = 0.7;
  try {
    lbox(bad);
    FAIL("expected ConfigError");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("h_room: expected") == 0);
  }
}
