// Fills that hold the volume asked (geometry::fill_region): the slump cone within 3 % of its
// 5.5 L at 20, 14 and 10 mm, any region within one particle layer and on average much closer (no
// systematic loss at slanted or curved walls), and the requested volume measured on the cells.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "scc/geometry/formwork.hpp"

using namespace scc;
using namespace scc::geometry;

namespace {

// The slump cone of scripts/cases/slump_flow.lua: a frustum (300 mm high, radii 100 and 50 mm)
// centred on the 0.8 m plate, the formwork open at the base and the top.
struct Cone {
  Solid inner = Solid::frustum({0.4, 0.4, 0}, {0.4, 0.4, 0.3}, 0.1, 0.05);
  Formwork formwork{{inner},
                    {Solid::box({-1, -1, -1}, {1.8, 1.8, 0}), Solid::box({-1, -1, 0.3}, {1.8, 1.8, 1.3})},
                    {}};
};

constexpr double kConeVolume = M_PI * 0.3 / 3 * (0.1 * 0.1 + 0.1 * 0.05 + 0.05 * 0.05);  // 5.498 L

}  // namespace

TEST_CASE("fill: the slump cone holds 5.5 L within 3 % at 20, 14 and 10 mm") {
  Cone cone;
  CHECK(cone.inner.volume() == doctest::Approx(kConeVolume).epsilon(1e-3));
  for (double l0 : {0.02, 0.014, 0.01}) {
    CAPTURE(l0);
    FillResult r = fill_region(cone.inner, cone.formwork, Lattice{3, l0, {0, 0, 0}});
    const double filled = static_cast<double>(r.points.size()) * l0 * l0 * l0;
    CHECK(r.filled == doctest::Approx(filled));
    CHECK(std::abs(filled / kConeVolume - 1) < 0.03);
    // The requested volume is the cone's, measured on the cells the surface cuts.
    CHECK(std::abs(r.requested / kConeVolume - 1) < 0.005);
    // Every point is inside the cone, and none is a lattice point the cone's walls take.
    BoundaryParticles walls = sample_walls(cone.formwork, Lattice{3, l0, {0, 0, 0}});
    for (const Vec3& p : r.points) REQUIRE(cone.inner.contains(p));
    double closest = HUGE_VAL;
    for (const Vec3& w : walls.position)
      for (const Vec3& p : r.points) closest = std::min(closest, (w - p).norm());
    CHECK(closest >= l0 - 1e-9);
  }
}

TEST_CASE("fill: any region within one particle layer, and without a loss at slanted walls") {
  // Regions that are not on the lattice: a tilted cylinder, a box off the lattice planes, a
  // frustum upside down. |filled - V| <= A l0 for each (A the surface area); over four lattice
  // origins the mean error is below a tenth of a layer (a margin of half a cell at the walls, as
  // the fill had before, loses half a layer every time).
  const double l0 = 0.01;
  struct Case {
    std::string name;
    Solid solid;
    double volume, area;
  };
  const double r = 0.05;
  const double rb = 0.04, rt = 0.07, hf = 0.12, slant = std::hypot(hf, rt - rb);
  const Case cases[] = {
      {"tilted cylinder", Solid::cylinder({0.1, 0.1, 0.1}, {0.25, 0.2, 0.18}, r), 0, 0},
      {"box", Solid::box({0.0123, 0.0371, 0.0049}, {0.1577, 0.1012, 0.1333}), 0, 0},
      {"frustum", Solid::frustum({0.2, 0.2, 0.03}, {0.2, 0.2, 0.03 + hf}, rb, rt), 0, 0},
  };
  for (const Case& c0 : cases) {
    Case c = c0;
    if (c.name == "tilted cylinder") {
      const double l = (Vec3(0.25, 0.2, 0.18) - Vec3(0.1, 0.1, 0.1)).norm();
      c.volume = M_PI * r * r * l;
      c.area = 2 * M_PI * r * l + 2 * M_PI * r * r;
    } else if (c.name == "box") {
      const Vec3 s = Vec3(0.1577, 0.1012, 0.1333) - Vec3(0.0123, 0.0371, 0.0049);
      c.volume = s.prod();
      c.area = 2 * (s.x() * s.y() + s.y() * s.z() + s.z() * s.x());
    } else {
      c.volume = M_PI * hf / 3 * (rb * rb + rb * rt + rt * rt);
      c.area = M_PI * (rb + rt) * slant + M_PI * (rb * rb + rt * rt);
    }
    double mean_layers = 0;
    const Vec3 origins[] = {{0, 0, 0}, {0.0025, 0.005, 0.0075}, {0.0031, 0.0077, 0.0012}, {0.007, 0.002, 0.0049}};
    for (const Vec3& o : origins) {
      CAPTURE(c.name);
      CAPTURE(o.transpose());
      FillResult res = fill_region(c.solid, Formwork{{c.solid}, {}, {}}, Lattice{3, l0, o});
      const double layers = (res.filled - c.volume) / (c.area * l0);  // error in particle layers
      CAPTURE(layers);
      CHECK(std::abs(layers) <= 1.0);
      CHECK(std::abs(res.requested / c.volume - 1) < 0.005);
      mean_layers += layers / 4;
    }
    CAPTURE(c.name);
    CHECK(std::abs(mean_layers) < 0.1);
  }
}

TEST_CASE("fill: 2D, a disc within one layer; requested is the fillable part of the region") {
  // A disc of radius 0.1 m (a cylinder across the plane) at l0 = 10 mm, area pi r^2 times the
  // 1 m slab; its perimeter times l0 is one layer.
  const double l0 = 0.01, r = 0.1;
  Solid disc = Solid::cylinder({0.3, 0.3, -0.5}, {0.3, 0.3, 0.5}, r);
  FillResult d = fill_region(disc, Formwork{{disc}, {}, {}}, Lattice{2, l0, {0, 0, 0}});
  CHECK(std::abs(d.filled - M_PI * r * r) <= 2 * M_PI * r * l0);
  CHECK(d.filled == doctest::Approx(static_cast<double>(d.points.size()) * l0 * l0));
  CHECK(d.requested == doctest::Approx(M_PI * r * r).epsilon(0.005));

  // A region larger than the cavity: only the part inside the formwork is requested.
  Solid cavity = Solid::box({0, 0, 0}, {0.05, 0.1, 0.1});
  Solid region = Solid::box({0, 0, 0}, {0.1, 0.1, 0.1});
  FillResult half = fill_region(region, Formwork{{cavity}, {}, {}}, Lattice{3, l0, {0, 0, 0}});
  CHECK(half.points.size() == 500);
  CHECK(half.requested == doctest::Approx(0.5e-3).epsilon(1e-9));
  CHECK(half.filled == doctest::Approx(0.5e-3));

  // An obstacle and a bar: neither is requested; fluid keeps R + l0/2 off the bar's axis, which
  // the requested volume (the bar's own cylinder out) shows as a shortfall.
  Solid box = Solid::box({0, 0, 0}, {0.1, 0.1, 0.1});
  Solid block = Solid::box({0.03, 0.03, 0.0}, {0.07, 0.07, 0.04});
  FillResult ob = fill_region(box, Formwork{{box}, {}, {block}}, Lattice{3, l0, {0, 0, 0}});
  CHECK(ob.points.size() == 1000 - 64);
  CHECK(ob.requested == doctest::Approx(1e-3 - 64e-6).epsilon(1e-9));
  Bar bar{{0.05, 0.05, 0}, {0.05, 0.05, 0.1}, 0.005};
  FillResult br = fill_region(box, Formwork{{box}, {}, {}}, Lattice{3, l0, {0, 0, 0}}, {}, {bar});
  CHECK(br.points.size() == 1000 - 40);
  CHECK(br.requested == doctest::Approx(1e-3 - M_PI * 0.005 * 0.005 * 0.1).epsilon(0.002));
}
