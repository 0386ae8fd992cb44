// Shape metrics of a numerical CA particle (scc/geometry/aggregate.hpp). A CGAL translation unit
// of its own (the optimal bounding box and the convex hull compile slowly; solid.cpp stays apart).
//
// The union of the EP cubes is measured by counting on the lattice, not through a CGAL mesh of
// the union: two cubes that share only an edge or a corner make the union non-manifold, which a
// Surface_mesh cannot hold, while the count is exact for every cluster. CGAL measures what needs
// geometry: the minimum-volume oriented bounding box (the short axis) and the convex hull.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED  // the optimal bounding box needs CGAL's Eigen traits (Eigen is linked)
#endif
#include "scc/geometry/aggregate.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/optimal_bounding_box.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "scc/core/error.hpp"

namespace scc::geometry {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

std::string cell_name(const std::array<int, 3>& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}
}  // namespace

AggregateMetrics aggregate_metrics(std::span<const std::array<int, 3>> offsets, double l0) {
  if (offsets.empty()) throw ConfigError("aggregate_metrics: offsets: expected at least one EP offset, got none");
  if (!(l0 > 0)) throw ConfigError(expected("aggregate_metrics: l0", "> 0", l0));
  std::set<std::array<int, 3>> cells;
  for (const auto& c : offsets)
    if (!cells.insert(c).second)
      throw ConfigError("aggregate_metrics: offsets: EP offset " + cell_name(c) + " given twice");

  AggregateMetrics m;
  m.particles = static_cast<long>(cells.size());
  // Union of cubes: a face is on the surface when the neighbouring cell across it is empty.
  long faces = 0;
  for (const auto& c : cells)
    for (int axis = 0; axis < 3; ++axis)
      for (int s : {-1, 1}) {
        auto n = c;
        n[axis] += s;
        if (!cells.count(n)) ++faces;
      }
  m.volume = static_cast<double>(m.particles) * l0 * l0 * l0;
  m.surface = static_cast<double>(faces) * l0 * l0;
  m.specific_surface = m.surface / m.volume;

  // Cube corners (each cube's 8, shared corners once), in metres, centred near the origin so that
  // the lattice origin does not cost digits.
  std::set<std::array<int, 3>> corner_set;
  for (const auto& c : cells)
    for (int k = 0; k < 8; ++k) corner_set.insert({c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + ((k >> 2) & 1)});
  const auto& c0 = *cells.begin();
  std::vector<Point> corners;
  corners.reserve(corner_set.size());
  for (const auto& c : corner_set)
    corners.emplace_back((c[0] - c0[0]) * l0, (c[1] - c0[1]) * l0, (c[2] - c0[2]) * l0);

  // Minimum-volume oriented bounding box. A fixed seed: CGAL's optimiser is randomised, and the
  // same cluster must always give the same short axis.
  std::array<Point, 8> obb;
  CGAL::oriented_bounding_box(corners, obb, CGAL::parameters::random_seed(1));
  // CGAL's box order: obb[0] is a corner, obb[1], obb[3] and obb[5] its three neighbours.
  std::array<double, 3> ext = {std::sqrt(CGAL::squared_distance(obb[0], obb[1])),
                               std::sqrt(CGAL::squared_distance(obb[0], obb[3])),
                               std::sqrt(CGAL::squared_distance(obb[0], obb[5]))};
  // The optimiser may return a box a hair larger than the lattice-aligned one; the extents of a
  // lattice cluster's box are multiples of l0 when it is aligned: snap within 1e-6 l0.
  for (auto& e : ext) {
    const double k = std::round(e / l0);
    if (std::abs(e - k * l0) < 1e-6 * l0) e = k * l0;
  }
  std::sort(ext.begin(), ext.end());
  m.thickness = ext[0];
  m.breadth = ext[1];
  m.length = ext[2];
  m.shape_index = 6.0 * m.volume / (m.surface * m.breadth);

  Mesh hull;
  CGAL::convex_hull_3(corners.begin(), corners.end(), hull);
  m.hull_volume = PMP::volume(hull);
  m.hull_surface = PMP::area(hull);
  return m;
}

}  // namespace scc::geometry
