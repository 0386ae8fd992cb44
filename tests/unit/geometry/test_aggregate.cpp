// Shape metrics of numerical CA particles (geometry/aggregate.hpp) against values by hand.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <vector>

#include "scc/core/error.hpp"
#include "scc/geometry/aggregate.hpp"

using namespace scc;
using namespace scc::geometry;
using Cells = std::vector<std::array<int, 3>>;

namespace {
constexpr double l0 = 0.01;
}

TEST_CASE("aggregate_metrics: one EP is a cube of side l0, SI 1") {
  // V = l0^3, S = 6 l0^2, box l0 x l0 x l0, SI = 6 l0^3 / (6 l0^2 l0) = 1.
  Cells c{{{3, -2, 7}}};
  auto m = aggregate_metrics(c, l0);
  CHECK(m.particles == 1);
  CHECK(m.volume == doctest::Approx(1e-6).epsilon(1e-12));
  CHECK(m.surface == doctest::Approx(6e-4).epsilon(1e-12));
  CHECK(m.length == doctest::Approx(l0).epsilon(1e-9));
  CHECK(m.breadth == doctest::Approx(l0).epsilon(1e-9));
  CHECK(m.thickness == doctest::Approx(l0).epsilon(1e-9));
  CHECK(m.specific_surface == doctest::Approx(600).epsilon(1e-12));
  CHECK(m.shape_index == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(m.hull_volume == doctest::Approx(1e-6).epsilon(1e-9));
  CHECK(m.hull_surface == doctest::Approx(6e-4).epsilon(1e-9));
}

TEST_CASE("aggregate_metrics: a 2 x 1 x 1 bar") {
  // V = 2 l0^3, S = 2 * 6 - 2 shared = 10 faces, box 2 x 1 x 1: breadth l0,
  // SS = 10 / (2 l0) = 500 1/m, SI = 6 * 2 / (10 * 1) = 1.2.
  Cells c{{{0, 0, 0}}, {{1, 0, 0}}};
  auto m = aggregate_metrics(c, l0);
  CHECK(m.particles == 2);
  CHECK(m.volume == doctest::Approx(2e-6).epsilon(1e-12));
  CHECK(m.surface == doctest::Approx(10e-4).epsilon(1e-12));
  CHECK(m.length == doctest::Approx(2 * l0).epsilon(1e-9));
  CHECK(m.breadth == doctest::Approx(l0).epsilon(1e-9));
  CHECK(m.thickness == doctest::Approx(l0).epsilon(1e-9));
  CHECK(m.specific_surface == doctest::Approx(500).epsilon(1e-12));
  CHECK(m.shape_index == doctest::Approx(1.2).epsilon(1e-9));
  CHECK(m.hull_volume == doctest::Approx(2e-6).epsilon(1e-9));
  CHECK(m.hull_surface == doctest::Approx(10e-4).epsilon(1e-9));
}

TEST_CASE("aggregate_metrics: a 2 x 2 x 2 cube") {
  // V = 8 l0^3, S = 24 l0^2 (4 per side), breadth 2 l0, SS = 24 / (8 l0) = 300 1/m,
  // SI = 6 * 8 / (24 * 2) = 1.
  Cells c;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) c.push_back({i, j, k});
  auto m = aggregate_metrics(c, l0);
  CHECK(m.particles == 8);
  CHECK(m.volume == doctest::Approx(8e-6).epsilon(1e-12));
  CHECK(m.surface == doctest::Approx(24e-4).epsilon(1e-12));
  CHECK(m.breadth == doctest::Approx(2 * l0).epsilon(1e-9));
  CHECK(m.specific_surface == doctest::Approx(300).epsilon(1e-12));
  CHECK(m.shape_index == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(m.hull_volume == doctest::Approx(8e-6).epsilon(1e-9));
}

TEST_CASE("aggregate_metrics: an L of three EPs (concave: hull differs from the union)") {
  // Union: V = 3 l0^3, S = 18 - 4 = 14 faces, box 2 x 2 x 1, breadth 2 l0,
  // SI = 6 * 3 / (14 * 2) = 9/14. Hull: the 2 x 2 square less a corner triangle, area 3.5 l0^2,
  // times l0; hull surface 2 * 3.5 + perimeter (2 + 2 + 1 + 1 + sqrt 2) * 1.
  Cells c{{{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}};
  auto m = aggregate_metrics(c, l0);
  CHECK(m.surface == doctest::Approx(14e-4).epsilon(1e-12));
  CHECK(m.length == doctest::Approx(2 * l0).epsilon(1e-9));
  CHECK(m.breadth == doctest::Approx(2 * l0).epsilon(1e-9));
  CHECK(m.thickness == doctest::Approx(l0).epsilon(1e-9));
  CHECK(m.shape_index == doctest::Approx(9.0 / 14.0).epsilon(1e-9));
  CHECK(m.hull_volume == doctest::Approx(3.5e-6).epsilon(1e-9));
  CHECK(m.hull_surface == doctest::Approx((7 + 6 + std::sqrt(2.0)) * 1e-4).epsilon(1e-9));
}

TEST_CASE("aggregate_metrics: errors") {
  Cells none;
  CHECK_THROWS_WITH_AS(aggregate_metrics(none, l0), doctest::Contains("expected at least one EP offset"), ConfigError);
  Cells one{{{0, 0, 0}}};
  CHECK_THROWS_WITH_AS(aggregate_metrics(one, 0.0), doctest::Contains("l0: expected > 0, got 0"), ConfigError);
  Cells twice{{{0, 0, 0}}, {{1, 2, 3}}, {{1, 2, 3}}};
  CHECK_THROWS_WITH_AS(aggregate_metrics(twice, l0), doctest::Contains("EP offset (1, 2, 3) given twice"), ConfigError);
}
