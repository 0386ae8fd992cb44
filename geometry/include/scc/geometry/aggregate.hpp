#pragma once
// Shape metrics of a numerical coarse-aggregate (CA) particle: a rigid cluster of elementary
// particles (EP) on the l0 lattice (reference paper, section 2.2: "the surface area, volume, mass,
// and length of the short axis of each numerical CA particle were calculated"), and its shape
// index by Eq. 1, SI = 6 / (SS d), with SS = surface / volume and d the short axis.
//
// The body measured is the union of the EP cubes of side l0 (each EP stands for one l0^3 cell of
// the fill lattice, the volume the particle carries in the scene): volume = N l0^3, surface =
// (exposed cube faces) l0^2, both exact. The short axis is the breadth: the middle extent of the
// minimum-volume oriented bounding box (CGAL Optimal_bounding_box) of the cube corners, the
// dimension that decides which square sieve opening the particle passes. The convex hull of the
// cube corners (CGAL convex_hull_3) is measured too, for comparison. docs/aggregates.md says why.
#include <array>
#include <span>

namespace scc::geometry {

struct AggregateMetrics {
  long particles = 0;            // EP count N, >= 1
  double volume = 0;             // m^3, N l0^3 (union of EP cubes)
  double surface = 0;            // m^2, exposed faces of the union times l0^2
  double length = 0;             // m, largest extent of the minimum-volume oriented bounding box
  double breadth = 0;            // m, middle extent: the short axis d of Eq. 1 and the sieve size
  double thickness = 0;          // m, smallest extent
  double specific_surface = 0;   // 1/m, SS = surface / volume
  double shape_index = 0;        // -, Eq. 1 with d = breadth: 6 volume / (surface breadth), > 0
  double hull_volume = 0;        // m^3, convex hull of the cube corners
  double hull_surface = 0;       // m^2
};

// offsets: EP positions in lattice steps (integers; any origin). l0 > 0 (m).
// ConfigError if offsets is empty, l0 <= 0, or an offset appears twice (names the offset).
AggregateMetrics aggregate_metrics(std::span<const std::array<int, 3>> offsets, double l0);

}  // namespace scc::geometry
