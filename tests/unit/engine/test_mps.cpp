// MPS kernel, operators and neighbour search.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "scc/core/error.hpp"
#include "scc/mps/bar.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/neighbours.hpp"
#include "scc/mps/operators.hpp"

using namespace scc;
using namespace scc::mps;

namespace {
std::vector<Vec3> lattice(int dim, int m, double l0) {
  std::vector<Vec3> p;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < (dim == 3 ? m : 1); ++k) p.emplace_back(i * l0, j * l0, dim == 3 ? k * l0 : 0.0);
  return p;
}
auto all = [](std::int32_t) { return true; };
}  // namespace

TEST_CASE("weight function") {
  CHECK(weight(1.0, 2.0) == doctest::Approx(1.0));
  CHECK(weight(2.0, 2.0) == 0.0);
  CHECK(weight(0.0, 2.0) == 0.0);
  CHECK(weight(3.0, 2.0) == 0.0);
}

TEST_CASE("ideal lattice constants, 2D, re = 2.1 l0") {
  // Neighbours within 2.1: 4 at 1, 4 at sqrt2, 4 at 2 -> n0 = 4(2.1-1) + 4(2.1/sqrt2-1) + 4(2.1/2-1)
  const auto c = ideal_lattice(2, 1.0, 2.1, 2.1);
  const double n0 = 4 * 1.1 + 4 * (2.1 / std::sqrt(2.0) - 1) + 4 * 0.05;
  CHECK(c.n0_density == doctest::Approx(n0));
  CHECK(c.count0 == 12);
  const double lam = (4 * 1 * 1.1 + 4 * 2 * (2.1 / std::sqrt(2.0) - 1) + 4 * 4 * 0.05) / n0;
  CHECK(c.lambda == doctest::Approx(lam));
}

TEST_CASE("operators exact on linear and quadratic fields at an interior lattice particle") {
  for (int dim : {2, 3}) {
    CAPTURE(dim);
    const double l0 = 0.01;
    const int m = 11;
    auto pos = lattice(dim, m, l0);
    const double re = 2.1 * l0, rl = 3.1 * l0;
    const auto c = ideal_lattice(dim, l0, re, rl);
    Domain dom;
    std::vector<std::uint8_t> yes(pos.size(), 1);
    NeighbourList nl;
    nl.build(pos, yes, yes, rl, dom);
    const std::size_t centre = dim == 3 ? (5 * m + 5) * m + 5 : 5 * m + 5;
    const Vec3 g(1.5, -2.0, dim == 3 ? 0.7 : 0.0);
    std::vector<double> lin(pos.size()), quad(pos.size());
    std::vector<Vec3> u(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) {
      lin[i] = 3.0 + g.dot(pos[i]);
      quad[i] = pos[i].squaredNorm();
      u[i] = Vec3(2 * pos[i].x(), -pos[i].y(), dim == 3 ? 4 * pos[i].z() : 0.0);  // div = 1 (2D) or 5 (3D)
    }
    const Vec3 grad = gradient(centre, pos, lin, lin[centre], nl.of(centre), re, c.n0_density, dim, dom, all);
    CHECK((grad - g).norm() < 1e-9);
    const double lap = laplacian(centre, pos, quad, nl.of(centre), rl, c.n0_laplacian, c.lambda, dim, dom, all);
    CHECK(lap == doctest::Approx(2.0 * dim).epsilon(1e-9));
    const double lap_lin = laplacian(centre, pos, lin, nl.of(centre), rl, c.n0_laplacian, c.lambda, dim, dom, all);
    CHECK(std::abs(lap_lin) < 1e-8);
    const double div = divergence(centre, pos, u, nl.of(centre), re, c.n0_density, dim, dom, all);
    CHECK(div == doctest::Approx(dim == 3 ? 5.0 : 1.0).epsilon(1e-9));
    const double nd = number_density(centre, pos, nl.of(centre), re, dom, all);
    CHECK(nd == doctest::Approx(c.n0_density));
  }
}

TEST_CASE("neighbour search equals brute force, with and without periodic axis") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Vec3> pos(800);
  for (auto& p : pos) p = Vec3(U(rng), U(rng) * 0.5, U(rng) * 0.3);
  std::vector<std::uint8_t> query(pos.size()), target(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    query[i] = i % 3 != 0;
    target[i] = i % 5 != 0;
  }
  // 0: no periodic axis; 1: x periodic, many cells long; 2: z periodic and shorter than a tile's
  // reach (5 cells: every cell of that axis is a candidate once).
  for (int periodic : {0, 1, 2}) {
    CAPTURE(periodic);
    Domain dom;
    if (periodic == 1) {
      dom.periodic[0] = true;
      dom.lo = Vec3(0, 0, 0);
      dom.hi = Vec3(1, 0, 0);
    } else if (periodic == 2) {
      dom.periodic[2] = true;
      dom.lo = Vec3(0, 0, 0);
      dom.hi = Vec3(0, 0, 0.3);
    }
    const double r = periodic == 2 ? 0.12 : 0.09, r_near = 0.05;
    NeighbourList nl;
    nl.build(pos, query, target, r, dom, {}, r_near);
    std::size_t total = 0, total_near = 0;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      std::vector<std::int32_t> brute, brute_near;
      if (query[i])
        for (std::size_t j = 0; j < pos.size(); ++j) {
          const double d = dom.delta(pos[i], pos[j]).norm();
          if (j != i && target[j] && d < r) brute.push_back(std::int32_t(j));
          if (j != i && target[j] && d < r_near) brute_near.push_back(std::int32_t(j));
        }
      auto got = nl.of(i);
      std::vector<std::int32_t> g(got.begin(), got.end());
      REQUIRE(g == brute);
      auto got_near = nl.near(i);  // the sub-list within r_near, in the same order
      REQUIRE(std::vector<std::int32_t>(got_near.begin(), got_near.end()) == brute_near);
      total += g.size();
      total_near += brute_near.size();
    }
    CHECK(total > 1000);  // the test actually exercises pairs
    CHECK(total_near > 100);
    CHECK(total_near < total);
    // Dropped targets leave both lists.
    std::vector<std::uint8_t> drop(pos.size(), 0);
    for (std::size_t j = 0; j < pos.size(); j += 3) drop[j] = 1;
    nl.drop_targets(drop);
    for (std::size_t i = 0; i < pos.size(); ++i) {
      for (auto j : nl.of(i)) REQUIRE(!drop[j]);
      for (auto j : nl.near(i)) REQUIRE(!drop[j]);
    }
  }
}

TEST_CASE("cell_order: groups, then cells z-major; lists built after the renumbering are the brute-force ones") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::size_t n = 900;
  std::vector<Vec3> pos(n);
  for (auto& p : pos) p = Vec3(0.3 + U(rng), -0.2 + U(rng) * 0.5, U(rng) * 0.3);
  std::vector<std::uint8_t> group(n);
  for (std::size_t i = 0; i < n; ++i) group[i] = i % 7 == 0 ? NeighbourList::kUnplaced : (i % 3 == 0 ? 0 : 1);
  const double r = 0.09;
  const auto order = NeighbourList::cell_order(pos, group, r, Domain{});
  REQUIRE(order.size() == n);
  std::vector<std::int32_t> seen(n, 0);
  for (auto i : order) seen.at(i) += 1;
  CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));  // a permutation
  // The key the grid gives: cells of r / 2 from the lower corner moved down to a multiple of r / 2.
  const double cs = r / 2;
  Vec3 lo = Vec3::Constant(1e300);
  for (std::size_t i = 0; i < n; ++i)
    if (group[i] != NeighbourList::kUnplaced) lo = lo.cwiseMin(pos[i]);
  for (int k = 0; k < 3; ++k) lo[k] = std::floor(lo[k] / cs) * cs;
  auto key = [&](std::int32_t i) {
    std::array<long, 5> c{group[i], 0, 0, 0, i};
    for (int k = 0; k < 3; ++k) c[3 - k] = static_cast<long>(std::floor((pos[i][k] - lo[k]) / cs));
    if (group[i] == NeighbourList::kUnplaced) c = {1000, 0, 0, 0, i};  // last, in index order
    return c;
  };
  for (std::size_t k = 1; k < n; ++k) REQUIRE(key(order[k - 1]) < key(order[k]));
  // Renumbered, the search still finds exactly the pairs within r (the nearly sorted candidates
  // take the insertion path of the sort), before and after the particles move a little.
  std::vector<Vec3> moved(n);
  std::vector<std::uint8_t> moved_group(n);
  for (std::size_t k = 0; k < n; ++k) {
    moved[k] = pos[order[k]];
    moved_group[k] = group[order[k]];
  }
  // disorder: most of a random numbering is out of cell order, none of the renumbered one
  CHECK(NeighbourList::disorder(pos, group, r, Domain{}) > 0.3);
  CHECK(NeighbourList::disorder(moved, moved_group, r, Domain{}) == 0.0);
  for (int pass = 0; pass < 2; ++pass) {
    CAPTURE(pass);
    if (pass == 1)
      for (auto& p : moved) p += 0.02 * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
    std::vector<std::uint8_t> query(n, 1), target(n, 1);
    NeighbourList nl;
    nl.build(moved, query, target, r, Domain{}, {}, 0.05);
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::int32_t> brute;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && (moved[i] - moved[j]).norm() < r) brute.push_back(std::int32_t(j));
      auto got = nl.of(i);
      REQUIRE(std::vector<std::int32_t>(got.begin(), got.end()) == brute);
      total += brute.size();
    }
    CHECK(total > 5000);
  }
}

TEST_CASE("periodic wrap and minimum image") {
  Domain dom;
  dom.periodic[0] = true;
  dom.lo = Vec3(0, 0, 0);
  dom.hi = Vec3(2, 0, 0);
  Vec3 p(2.5, 1, 1);
  dom.wrap(p);
  CHECK(p.x() == doctest::Approx(0.5));
  Vec3 q(-0.25, 0, 0);
  dom.wrap(q);
  CHECK(q.x() == doctest::Approx(1.75));
  CHECK(dom.delta(Vec3(0.1, 0, 0), Vec3(1.9, 0, 0)).x() == doctest::Approx(-0.2));
}

TEST_CASE("corrected gradient exact on linear fields on a disordered arrangement; plain MPS is not") {
  for (int dim : {2, 3}) {
    const double l0 = 1.0, re = 2.1;
    auto pos = lattice(dim, dim == 2 ? 9 : 7, l0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    for (auto& x : pos) {
      x.x() += jitter(rng);
      x.y() += jitter(rng);
      if (dim == 3) x.z() += jitter(rng);
    }
    const auto c = ideal_lattice(dim, l0, re, re);
    Domain dom;
    std::vector<std::uint8_t> yes(pos.size(), 1);
    NeighbourList nl;
    nl.build(pos, yes, yes, re, dom);
    const Vec3 a(0.7, -1.3, dim == 3 ? 2.1 : 0.0);
    std::vector<double> phi(pos.size());
    std::vector<Vec3> u(pos.size());
    const Mat3 A = (Mat3() << 1, 2, 3, -4, 5, 6, 7, -8, 9).finished();
    for (std::size_t k = 0; k < pos.size(); ++k) {
      phi[k] = 3.0 + a.dot(pos[k]);
      u[k] = A * pos[k];
      if (dim == 2) u[k].z() = 0;
    }
    const std::size_t i = pos.size() / 2;  // the middle particle
    const Vec3 g = corrected_gradient(i, pos, phi, nl.of(i), re, c.n0_density, dim, dom, well_spread_pressure, all);
    CHECK((g - a).norm() < 1e-10);
    const Vec3 plain = gradient(i, pos, phi, phi[i], nl.of(i), re, c.n0_density, dim, dom, all);
    CHECK((plain - a).norm() > 1e-3);  // the disorder shows in the plain operator
    // Velocity gradient from the same moment matrix.
    Mat3 S = Mat3::Zero();
    MomentMatrix M;
    for (auto j : nl.of(i)) {
      const Vec3 r = dom.delta(pos[i], pos[j]);
      const double d2 = r.squaredNorm();
      const double w = weight(std::sqrt(d2), re);
      if (w == 0) continue;
      S += (w / d2) * (u[j] - u[i]) * r.transpose();
      M.add(r, w / d2);
    }
    Mat3 expect = A;
    if (dim == 2) expect.row(2).setZero(), expect.col(2).setZero();
    const Mat3 G = corrected_velocity_gradient(S, M, c.n0_density, dim, well_spread_strain);
    CHECK((G - expect).norm() < 1e-9);
  }
}

// The bar term (scc/mps/bar.hpp) of the exact near field u = A ln(rho / R) of a bar: summed over
// the fluid (rho > R + l0/2) its Laplacian is the field's viscous flux, 2 pi A per unit length
// (the ln field is harmonic there: the fluid-fluid pairs cancel but for the flux); and kappa
// is the Laplacian over ln(rho / R). Checked in 2D and 3D for a bar thinner and thicker than l0.
TEST_CASE("bar kernel: the fluid's Laplacian of the ln field carries the viscous flux 2 pi") {
  const double pi = 3.14159265358979323846;
  for (int dim : {2, 3})
    for (double R : {0.2, 2.0}) {
      CAPTURE(dim);
      CAPTURE(R);
      const double l0 = 1.0, re = 3.1, Rh = R + 0.5 * l0;
      BarKernel b(dim, R, l0, re, 2.1);
      const double lambda_c = dim == 3 ? 0.3 * re * re : re * re / 6.0;
      const int N = 60;
      const double h = re / N;
      double total = 0;
      for (int k = 0; k < N; ++k) {
        const double rho = Rh + (k + 0.5) * h;
        total += 2.0 * dim / lambda_c * b.fluid_moment(rho) * 2.0 * pi * rho * h;
      }
      CHECK(total == doctest::Approx(2.0 * pi).epsilon(0.005));
      // kappa from its table against the quadrature, beyond the clamp at R + l0/4
      const double rho = R + 1.3;
      CHECK(b.kappa(rho) == doctest::Approx(2.0 * dim / lambda_c * b.fluid_moment(rho) / std::log(rho / R)).epsilon(0.01));
      CHECK(b.kappa(R + re) == 0.0);
      CHECK(b.kappa(R + 0.1) == b.kappa(R + 0.25));  // clamped at R + l0/4
    }
}

// The hole a bar leaves in the fluid's lattice (radius R + l0/2) completes the number density: on
// the axis the count is the hole's area less the particle's own disc of l0/2 (2D), and the
// density falls to 0 at R + l0/2 + re_d.
TEST_CASE("bar kernel: the hole's share of the number density and count") {
  const double pi = 3.14159265358979323846;
  BarKernel b(2, 0.2, 1.0, 3.1, 2.1);
  CHECK(b.hole_count(0.0) == doctest::Approx(pi * (0.7 * 0.7 - 0.5 * 0.5)).epsilon(0.002));
  CHECK(b.hole_density(0.7) > b.hole_density(1.5));
  CHECK(b.hole_density(0.7 + 2.1) == 0.0);
  CHECK_THROWS_AS(BarKernel(4, 0.2, 1.0, 3.1, 2.1), ConfigError);
  CHECK_THROWS_AS(BarKernel(3, 0.0, 1.0, 3.1, 2.1), ConfigError);
}
