#pragma once
// Closed regions built on CGAL surfaces (Surface_mesh + AABB tree), behind a pimpl so that no CGAL
// type appears here. A Solid is a cheap handle (shared, immutable).
//
// Every solid carries a closed, outward-oriented CGAL triangle mesh. Boxes, cylinders and frustums
// answer contains/distance/closest_point analytically (exact, and fast in the sampling loops); their
// mesh (64 facets around) is what write() exports. Mesh solids answer through CGAL:
// Side_of_triangle_mesh for inside tests and an AABB tree for distances.
// 2D scenes use a solid as its z = 0 cross-section (see docs/geometry.md: a 2D box spans
// z in [-0.5, 0.5], so volume() is then the area times 1 m).
#include <memory>
#include <string>

#include "scc/core/types.hpp"

namespace scc::geometry {

class Solid {
 public:
  static Solid box(const Vec3& lo, const Vec3& hi);                      // ConfigError if lo >= hi
  static Solid cylinder(const Vec3& a, const Vec3& b, double radius);   // axis a -> b, radius > 0
  // Cone frustum (the slump cone): radius_a at a, radius_b at b, both >= 0, not both 0.
  static Solid frustum(const Vec3& a, const Vec3& b, double radius_a, double radius_b);
  // Closed surface from OFF/OBJ/STL/PLY (polygons are triangulated, orientation fixed outward).
  // IoError if the file cannot be read; ConfigError naming the file if it is empty or not closed.
  static Solid mesh(const std::string& path);

  bool contains(const Vec3& p) const;        // inside or on the surface
  double distance(const Vec3& p) const;      // unsigned distance to the surface, m
  Vec3 closest_point(const Vec3& p) const;
  Aabb bounds() const;
  bool is_box() const;                       // made by box(): bounds() is the box itself
  double volume() const;                     // m^3
  std::string describe() const;              // "box [0,0,0]-[1,1,1]"

  Solid translated(const Vec3& d) const;
  // Writes the surface mesh; format from the extension (.off, .obj, .stl, .ply). IoError on failure.
  void write(const std::string& path) const;

  struct Impl;
  explicit Solid(std::shared_ptr<const Impl> impl);
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace scc::geometry
