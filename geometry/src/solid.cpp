// Solids on CGAL Surface_mesh. The only translation unit of the geometry library that includes
// CGAL (a CGAL unit takes about 40 s to compile); formwork.cpp works through the Solid interface.
#include "scc/geometry/solid.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "scc/core/error.hpp"

namespace scc::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;
namespace PMP = CGAL::Polygon_mesh_processing;

constexpr int kFacets = 64;  // facets around a cylinder or frustum mesh
constexpr double kMaxCoordinate = 1e9;  // m: beyond this a mesh file's vertex is junk (volumes overflow)

Point to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

std::string fmt(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%g,%g,%g]", v.x(), v.y(), v.z());
  return buf;
}

// Some unit vector perpendicular to e (|e| = 1): e x (the coordinate axis least aligned with e).
Vec3 perpendicular(const Vec3& e) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(e[i]) < std::abs(e[k])) k = i;
  return e.cross(Vec3::Unit(k)).normalized();
}

// Closest point on segment p0-p1 (2D, profile plane) to q.
Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q) {
  Eigen::Vector2d d = p1 - p0;
  double len2 = d.squaredNorm();
  double t = len2 > 0 ? std::clamp((q - p0).dot(d) / len2, 0.0, 1.0) : 0.0;
  return p0 + t * d;
}

}  // namespace

struct Solid::Impl {
  enum class Kind { box, frustum, mesh };
  Kind kind = Kind::box;
  std::string description;
  // box
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  // frustum (and cylinder): axis a -> b
  Vec3 a{0, 0, 0}, b{0, 0, 0};
  double ra = 0, rb = 0;
  // every kind
  Mesh mesh;
  Aabb box_bounds;
  double vol = 0;
  // mesh kind only: built after `mesh` is final (the tree points into it; Impl never moves)
  std::unique_ptr<Tree> tree;
  std::unique_ptr<Side> side;

  bool contains(const Vec3& p) const;
  Vec3 closest(const Vec3& p) const;
  double distance(const Vec3& p) const;
};

namespace {

// --- analytic box -----------------------------------------------------------------------------
bool box_contains(const Vec3& lo, const Vec3& hi, const Vec3& p) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

Vec3 box_closest(const Vec3& lo, const Vec3& hi, const Vec3& p) {
  if (!box_contains(lo, hi, p)) return p.cwiseMax(lo).cwiseMin(hi);
  // Inside: project onto the nearest face.
  Vec3 q = p;
  double best = HUGE_VAL;
  int axis = 0;
  bool upper = false;
  for (int i = 0; i < 3; ++i) {
    if (p[i] - lo[i] < best) best = p[i] - lo[i], axis = i, upper = false;
    if (hi[i] - p[i] < best) best = hi[i] - p[i], axis = i, upper = true;
  }
  q[axis] = upper ? hi[axis] : lo[axis];
  return q;
}

// --- analytic frustum: work in the meridian half-plane (s along the axis, rho radial) ----------
struct Meridian {
  double s, rho;
  Vec3 e, u;  // axis and radial unit vectors
};

Meridian meridian(const Solid::Impl& f, const Vec3& p) {
  Vec3 ab = f.b - f.a;
  Meridian m;
  m.e = ab.normalized();
  Vec3 ap = p - f.a;
  m.s = ap.dot(m.e);
  Vec3 w = ap - m.s * m.e;
  m.rho = w.norm();
  m.u = m.rho > 1e-300 ? Vec3(w / m.rho) : perpendicular(m.e);
  return m;
}

bool frustum_contains(const Solid::Impl& f, const Vec3& p) {
  Meridian m = meridian(f, p);
  double h = (f.b - f.a).norm();
  if (m.s < 0 || m.s > h) return false;
  return m.rho <= f.ra + (f.rb - f.ra) * (m.s / h);
}

Vec3 frustum_closest(const Solid::Impl& f, const Vec3& p) {
  Meridian m = meridian(f, p);
  double h = (f.b - f.a).norm();
  Eigen::Vector2d q(m.s, m.rho);
  const Eigen::Vector2d c0(0, 0), c1(0, f.ra), c2(h, f.rb), c3(h, 0);
  Eigen::Vector2d best = closest_on_segment(c0, c1, q);  // disc at a
  for (const auto& cand : {closest_on_segment(c1, c2, q), closest_on_segment(c2, c3, q)})
    if ((cand - q).squaredNorm() < (best - q).squaredNorm()) best = cand;
  return f.a + best.x() * m.e + best.y() * m.u;
}

// --- meshes of the primitives (outward oriented) ------------------------------------------------
void add_box_mesh(Mesh& mesh, const Vec3& lo, const Vec3& hi) {
  Mesh::Vertex_index v[8];
  for (int i = 0; i < 8; ++i)
    v[i] = mesh.add_vertex(Point(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()));
  // Quads as (outward CCW) vertex index lists; vertex index bits: 1 = x, 2 = y, 4 = z.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.add_face(v[q[0]], v[q[1]], v[q[2]]);
    mesh.add_face(v[q[0]], v[q[2]], v[q[3]]);
  }
}

void add_frustum_mesh(Mesh& mesh, const Vec3& a, const Vec3& b, double ra, double rb) {
  Vec3 e = (b - a).normalized();
  Vec3 u = perpendicular(e), w = e.cross(u);
  auto ring = [&](const Vec3& c, double r) {
    std::vector<Mesh::Vertex_index> out;
    if (r <= 0) {
      out.push_back(mesh.add_vertex(to_point(c)));
      return out;
    }
    for (int i = 0; i < kFacets; ++i) {
      double t = 2 * M_PI * i / kFacets;
      out.push_back(mesh.add_vertex(to_point(c + r * (std::cos(t) * u + std::sin(t) * w))));
    }
    return out;
  };
  auto ra_ring = ring(a, ra), rb_ring = ring(b, rb);
  Mesh::Vertex_index ca = ra > 0 ? mesh.add_vertex(to_point(a)) : ra_ring[0];
  Mesh::Vertex_index cb = rb > 0 ? mesh.add_vertex(to_point(b)) : rb_ring[0];
  auto at = [](const std::vector<Mesh::Vertex_index>& r, int i) { return r.size() == 1 ? r[0] : r[i % kFacets]; };
  for (int i = 0; i < kFacets; ++i) {
    // (u, w, e) is right-handed, so increasing t runs counter-clockwise seen from b.
    if (ra > 0) mesh.add_face(ca, at(ra_ring, i + 1), at(ra_ring, i));  // disc at a faces -e
    if (rb > 0) mesh.add_face(cb, at(rb_ring, i), at(rb_ring, i + 1));  // disc at b faces +e
    if (ra > 0) mesh.add_face(at(ra_ring, i), at(ra_ring, i + 1), at(rb_ring, i));
    if (rb > 0) mesh.add_face(at(ra_ring, i + 1), at(rb_ring, i + 1), at(rb_ring, i));
  }
}

Aabb mesh_bounds(const Mesh& mesh) {
  Aabb box{Vec3::Constant(HUGE_VAL), Vec3::Constant(-HUGE_VAL)};
  for (auto v : mesh.vertices()) {
    Vec3 p = to_vec(mesh.point(v));
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

void build_tree(Solid::Impl& impl) {
  impl.tree = std::make_unique<Tree>(faces(impl.mesh).first, faces(impl.mesh).second, impl.mesh);
  impl.tree->build();
  impl.tree->accelerate_distance_queries();
  impl.side = std::make_unique<Side>(*impl.tree);
}

std::shared_ptr<Solid::Impl> make_frustum(const Vec3& a, const Vec3& b, double ra, double rb, std::string what) {
  auto impl = std::make_shared<Solid::Impl>();
  impl->kind = Solid::Impl::Kind::frustum;
  impl->a = a, impl->b = b, impl->ra = ra, impl->rb = rb;
  double h = (b - a).norm();
  impl->vol = M_PI * h * (ra * ra + ra * rb + rb * rb) / 3;
  Vec3 e = (b - a) / h;
  Vec3 ext = (Vec3::Ones() - e.cwiseProduct(e)).cwiseMax(0.0).cwiseSqrt();  // disc extent per unit radius
  impl->box_bounds.lo = (a - ra * ext).cwiseMin(b - rb * ext);
  impl->box_bounds.hi = (a + ra * ext).cwiseMax(b + rb * ext);
  add_frustum_mesh(impl->mesh, a, b, ra, rb);
  impl->description = std::move(what);
  return impl;
}

void check_finite(const Vec3& v, const char* field) {
  if (!v.allFinite()) throw ConfigError(std::string(field) + ": expected finite coordinates, got " + fmt(v));
}

}  // namespace

// --- Impl queries ---------------------------------------------------------------------------------
bool Solid::Impl::contains(const Vec3& p) const {
  switch (kind) {
    case Kind::box: return box_contains(lo, hi, p);
    case Kind::frustum: return frustum_contains(*this, p);
    case Kind::mesh: return (*side)(to_point(p)) != CGAL::ON_UNBOUNDED_SIDE;
  }
  return false;
}

Vec3 Solid::Impl::closest(const Vec3& p) const {
  switch (kind) {
    case Kind::box: return box_closest(lo, hi, p);
    case Kind::frustum: return frustum_closest(*this, p);
    case Kind::mesh: return to_vec(tree->closest_point(to_point(p)));
  }
  return p;
}

double Solid::Impl::distance(const Vec3& p) const { return (closest(p) - p).norm(); }

// --- Solid ----------------------------------------------------------------------------------------
Solid::Solid(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

Solid Solid::box(const Vec3& lo, const Vec3& hi) {
  check_finite(lo, "box.min");
  check_finite(hi, "box.max");
  for (int i = 0; i < 3; ++i)
    if (!(lo[i] < hi[i]))
      throw ConfigError("box: expected min < max in every coordinate, got min " + fmt(lo) + " max " + fmt(hi));
  auto impl = std::make_shared<Impl>();
  impl->kind = Impl::Kind::box;
  impl->lo = lo, impl->hi = hi;
  impl->box_bounds = {lo, hi};
  impl->vol = (hi - lo).prod();
  add_box_mesh(impl->mesh, lo, hi);
  impl->description = "box " + fmt(lo) + "-" + fmt(hi);
  return Solid(std::move(impl));
}

Solid Solid::cylinder(const Vec3& a, const Vec3& b, double radius) {
  check_finite(a, "cylinder.a");
  check_finite(b, "cylinder.b");
  if (!(radius > 0) || !std::isfinite(radius)) throw ConfigError(expected("radius", "> 0", radius));
  if (!((b - a).norm() > 0)) throw ConfigError("cylinder: expected a != b, got a = b = " + fmt(a));
  char r[32];
  std::snprintf(r, sizeof r, "%g", radius);
  return Solid(make_frustum(a, b, radius, radius, "cylinder " + fmt(a) + "-" + fmt(b) + " r " + r));
}

Solid Solid::frustum(const Vec3& a, const Vec3& b, double radius_a, double radius_b) {
  check_finite(a, "frustum.a");
  check_finite(b, "frustum.b");
  if (!(radius_a >= 0) || !std::isfinite(radius_a)) throw ConfigError(expected("radius_a", ">= 0", radius_a));
  if (!(radius_b >= 0) || !std::isfinite(radius_b)) throw ConfigError(expected("radius_b", ">= 0", radius_b));
  if (radius_a == 0 && radius_b == 0) throw ConfigError("frustum: expected radius_a > 0 or radius_b > 0, got both 0");
  if (!((b - a).norm() > 0)) throw ConfigError("frustum: expected a != b, got a = b = " + fmt(a));
  char r[64];
  std::snprintf(r, sizeof r, "%g/%g", radius_a, radius_b);
  return Solid(make_frustum(a, b, radius_a, radius_b, "frustum " + fmt(a) + "-" + fmt(b) + " r " + r));
}

namespace {

// The file as a polygon soup, checked before CGAL touches it: its repair and orientation steps
// index the points without bounds checks, and NaN coordinates trap in its exact predicates.
// Throws IoError (unreadable) or ConfigError naming the file and the first bad element.
void read_soup(const std::string& path, std::vector<Point>& points, std::vector<std::vector<std::size_t>>& faces) {
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, faces);
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) throw IoError("mesh: cannot read a polygon mesh (OFF, OBJ, STL or PLY) from", path);
  if (faces.empty()) throw ConfigError("mesh: " + path + ": expected a closed surface, got no faces");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 v = to_vec(points[i]);
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxCoordinate)
      throw ConfigError("mesh: " + path + ": vertex " + std::to_string(i + 1) +
                        ": expected finite coordinates within 1e9 m, got " + fmt(v));
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (faces[f].size() < 3)
      throw ConfigError("mesh: " + path + ": face " + std::to_string(f + 1) + ": expected at least 3 vertices, got " +
                        std::to_string(faces[f].size()));
    for (std::size_t v : faces[f])
      if (v >= points.size())
        throw ConfigError("mesh: " + path + ": face " + std::to_string(f + 1) + ": vertex index out of range (" +
                          std::to_string(points.size()) + " vertices)");
  }
}

}  // namespace

Solid Solid::mesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw IoError("mesh: cannot open file", path);
  auto impl = std::make_shared<Impl>();
  impl->kind = Impl::Kind::mesh;
  Mesh& m = impl->mesh;
  {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> faces;
    read_soup(path, points, faces);
    // Merges duplicated vertices (STL stores each triangle's own), drops degenerate and duplicated faces.
    PMP::repair_polygon_soup(points, faces);
    if (faces.empty()) throw ConfigError("mesh: " + path + ": expected a closed surface, got only degenerate faces");
    const bool manifold = PMP::orient_polygon_soup(points, faces);
    if (!manifold || !PMP::is_polygon_soup_a_polygon_mesh(faces))
      throw ConfigError("mesh: " + path +
                        ": expected a closed manifold surface, got edges or vertices shared by more than one sheet");
    PMP::polygon_soup_to_polygon_mesh(points, faces, m);
  }
  if (m.number_of_faces() == 0) throw ConfigError("mesh: " + path + ": expected a closed surface, got no faces");
  if (!CGAL::is_closed(m)) {
    std::size_t border = 0;
    for (auto h : m.halfedges())
      if (m.is_border(h)) ++border;
    throw ConfigError("mesh: " + path + ": expected a closed surface, got " + std::to_string(border) +
                      " border edges");
  }
  if (!CGAL::is_triangle_mesh(m) && !PMP::triangulate_faces(m))
    throw ConfigError("mesh: " + path + ": expected faces that can be triangulated");
  if (!PMP::is_outward_oriented(m)) PMP::reverse_face_orientations(m);
  impl->vol = std::abs(PMP::volume(m));
  impl->box_bounds = mesh_bounds(m);
  if (!std::isfinite(impl->vol) || !impl->box_bounds.lo.allFinite() || !impl->box_bounds.hi.allFinite())
    throw ConfigError("mesh: " + path + ": expected coordinates of a finite size, got a volume of " +
                      format_number(impl->vol) + " m^3");
  if (!(impl->vol > 0)) throw ConfigError("mesh: " + path + ": expected a surface that encloses a volume, got 0 m^3");
  build_tree(*impl);
  impl->description = "mesh " + std::filesystem::path(path).filename().string() + " (" +
                      std::to_string(m.number_of_faces()) + " triangles)";
  return Solid(std::move(impl));
}

bool Solid::contains(const Vec3& p) const { return impl_->contains(p); }
double Solid::distance(const Vec3& p) const { return impl_->distance(p); }
Vec3 Solid::closest_point(const Vec3& p) const { return impl_->closest(p); }
Aabb Solid::bounds() const { return impl_->box_bounds; }
bool Solid::is_box() const { return impl_->kind == Impl::Kind::box; }
double Solid::volume() const { return impl_->vol; }
std::string Solid::describe() const { return impl_->description; }

Solid Solid::translated(const Vec3& d) const {
  check_finite(d, "translate");
  const Impl& s = *impl_;
  switch (s.kind) {
    case Impl::Kind::box: return box(s.lo + d, s.hi + d);
    case Impl::Kind::frustum:
      return s.ra == s.rb ? cylinder(s.a + d, s.b + d, s.ra) : frustum(s.a + d, s.b + d, s.ra, s.rb);
    case Impl::Kind::mesh: break;
  }
  auto impl = std::make_shared<Impl>();
  impl->kind = Impl::Kind::mesh;
  impl->mesh = s.mesh;
  for (auto v : impl->mesh.vertices()) impl->mesh.point(v) = to_point(to_vec(impl->mesh.point(v)) + d);
  impl->vol = s.vol;
  impl->box_bounds = {s.box_bounds.lo + d, s.box_bounds.hi + d};
  build_tree(*impl);
  impl->description = s.description + " moved by " + fmt(d);
  return Solid(std::move(impl));
}

void Solid::write(const std::string& path) const {
  // Checked here: CGAL writes "Could not create file." to std::cerr (a stray line in sccflow's
  // output, found by tests/fuzz) for a file it cannot create, and guesses nothing for other names.
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".off" && ext != ".obj" && ext != ".stl" && ext != ".ply")
    throw IoError("solid: cannot write the surface mesh (expected a file name ending in .off, .obj, .stl or .ply) to",
                  path);
  if (!std::ofstream(path, std::ios::binary | std::ios::app)) throw IoError("solid: cannot write the surface mesh to", path);
  bool ok = false;
  try {
    ok = CGAL::IO::write_polygon_mesh(path, impl_->mesh, CGAL::parameters::stream_precision(17));
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) throw IoError("solid: cannot write the surface mesh to", path);
}

}  // namespace scc::geometry
