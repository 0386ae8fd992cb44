#pragma once
// Formwork, rebars and the particle lattices sampled from them. Results are plain arrays
// (scc::BoundaryParticles, std::vector<Vec3>) that the engine takes as they are.
#include <array>
#include <string>
#include <vector>

#include "scc/geometry/solid.hpp"
#include "scc/sim/scene.hpp"

namespace scc::geometry {

// The particle lattice: points at origin + (i + 1/2) * spacing along each axis (z = 0 in 2D), so a
// wall on a lattice plane lies half a spacing from the first fluid and the first wall particle.
struct Lattice {
  int dim = 3;
  double spacing = 0.01;  // l0, m
  Vec3 origin{0, 0, 0};
};

// Where the concrete may be: the union of the cavity solids, less the obstacles. Walls are
// sampled outside the cavity (layers * l0 deep) except inside an opening (an open top), and inside
// each obstacle.
struct Formwork {
  std::vector<Solid> cavity;
  std::vector<Solid> openings;
  std::vector<Solid> obstacles;
  bool contains(const Vec3& p) const;  // in the cavity, not in an obstacle
};

// A round bar: axis segment a -> b and radius (the paper's round rebars).
struct Bar {
  Vec3 a, b;
  double radius = 0.005;  // m
};

BoundaryParticles sample_walls(const Formwork& fw, const Lattice& lat, int layers = 3);
// Boundary particles inside a solid plate or body (a gate): lattice points inside within
// layers * l0 of its surface; normals point out of the solid. `covered` (a box only): faces that
// are not surfaces because other walls cover them (a gate's side faces against the side walls),
// indexed 2 axis + (0 for the lo face, 1 for the hi face); depth and normal then come from the
// nearest face that is not covered (ConfigError for a solid that is not a box, or all faces
// covered).
BoundaryParticles sample_solid(const Solid& solid, const Lattice& lat, int layers = 3,
                               std::array<bool, 6> covered = {});
// Bars thinner than the lattice get rings (or a line on the axis) of wall particles at spacing
// about l0; fluid must then be kept 0.5 l0 off their surface (see fill()).
BoundaryParticles sample_bars(const std::vector<Bar>& bars, const Lattice& lat);
// Rows of parallel round bars. Axes are 0 = x, 1 = y, 2 = z. Each bar runs along `axis` from `from`
// to `to`; the `count` bars of a row sit side by side along `along`, centred on `center`, with the
// CLEAR gap `clear_spacing` between neighbours (centre spacing = clear_spacing + diameter); each
// row sits at one of `rows` on the third axis. Defaults: the paper's L-box (3 rows x 3 vertical
// bars of 10 mm, 42.5 mm clear, across the 0.2 m width, rows 0.2 m apart in the horizontal room).
struct RebarRowsDef {
  int axis = 2;                  // bar direction, 0..2, != along
  int along = 1;                 // direction in which the bars of a row are spaced, 0..2
  int count = 3;                 // bars per row, >= 1
  double diameter = 0.010;       // m, > 0
  double clear_spacing = 0.0425; // m, clear gap between neighbouring bars of a row, >= 0
  double center = 0.1;           // m, coordinate on `along` of the middle of the row
  double from = 0.0;             // m, start of each bar on `axis`
  double to = 0.15;              // m, end of each bar on `axis`, > from
  std::vector<double> rows{0.4, 0.6, 0.8};  // m, row positions on the third axis, at least one
};
std::vector<Bar> rebar_rows(const RebarRowsDef& def);  // ConfigError on a bad field

// A fill holds the volume asked: a lattice point is taken when it lies in the fillable space (in
// `region` and the formwork's cavity, outside every obstacle and excluded solid), so each particle
// stands for its lattice cell and the cells of the points taken add up to the space's volume within
// the cells its surface cuts (no margin to those surfaces: walls, obstacles and a gate are sampled
// on the same lattice, outside the space, so a fluid point is still l0 from any of them). Bars are
// sampled off the lattice: fluid keeps R + 0.5 l0 (less 1e-9 m) from each bar axis.
struct FillResult {
  std::vector<Vec3> points;  // the lattice points taken, in lattice order (x fastest)
  double requested = 0;      // m^3 (2D: m^2 times the 1 m slab), the fillable space's volume
  double filled = 0;         // m^3, points.size() * l0^dim (2D: times 1 m)
};
// The fillable space's volume is measured on the lattice cells: a cell its surfaces do not come
// within half a cell diagonal of counts whole or not at all, the others by the fraction of 128
// sub-sample points (a low-discrepancy set) inside; the bars' own cylinders (radius R) are not
// fillable.
FillResult fill_region(const Solid& region, const Formwork& fw, const Lattice& lat,
                       const std::vector<Solid>& exclude = {}, const std::vector<Bar>& bars = {});
// fill_region(...).points.
std::vector<Vec3> fill(const Solid& region, const Formwork& fw, const Lattice& lat,
                       const std::vector<Solid>& exclude = {}, const std::vector<Bar>& bars = {});

// The L-box: vertical room, horizontal room, the gate as a separate movable plate. Floor at up = 0,
// "up" is z in 3D and y in 2D; the rooms run along +x; the width is y in 3D (2D: the z slab).
// Vertical room x in [0, vertical_length], up to vertical_height, open on top. Horizontal room
// x in [vertical_length, vertical_length + horizontal_length], up to h_room, closed at its far end.
// The gate is a plate layers * spacing thick at x in [vertical_length, vertical_length + layers l0],
// from the floor to h_room: it closes the passage, and lifted it slides into the fixed wall above
// the passage (the wall the vertical room has there, also layers * l0 thick), where gate_slot hides
// it. Lengths should be multiples of `spacing` so that walls lie on lattice planes.
struct LboxDef {
  int dim = 3;                     // 2 (x-y plane, y up) or 3 (z up)
  double spacing = 0.01;           // l0, m, > 0: gate and wall thickness are layers * l0
  int layers = 3;                  // boundary layers the walls are sampled with, >= 1
  double width = 0.2;              // m, > 0, both rooms (3D only)
  double vertical_length = 0.2;    // m, > 0, x extent of the vertical room
  double vertical_height = 0.6;    // m, > h_room
  double horizontal_length = 0.8;  // m, > layers * l0, beyond the vertical room
  double h_room = 0.15;            // m, height of the horizontal room, in (0, vertical_height)
  bool horizontal_top = false;     // true: a top wall at h_room over the horizontal room; false: open
};
struct Lbox {
  LboxDef def;             // as given, checked
  Formwork formwork;
  Solid vertical_room;     // the fill region
  Solid horizontal_room;   // x beyond vertical_length, up to h_room (zones, probes)
  Solid gate;              // sample with sample_solid(), move with Scene::set_wall_motion
  Aabb gate_slot;          // where the lifted gate hides (WallDef::hidden_region)
};
Lbox lbox(const LboxDef& def);  // ConfigError on a bad field

// Lattice points inside the box [lo, hi] in a deterministic order (x fastest, then y, then z);
// in 2D only the z = 0 plane. Exposed for tests and for callers that sample their own shapes.
// A box of more than 2e7 points is a ConfigError (a unit error, or a spacing far too small).
std::vector<Vec3> lattice_points(const Lattice& lat, const Aabb& box);

}  // namespace scc::geometry
