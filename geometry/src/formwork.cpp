// Formwork, rebars and the particle lattices sampled from them. Works only through the Solid
// interface (no CGAL here: see solid.cpp).
#include "scc/geometry/formwork.hpp"

#include <algorithm>
#include <limits>
#include <Eigen/Geometry>
#include <cmath>

#include "scc/core/error.hpp"

namespace scc::geometry {

namespace {

constexpr double kTol = 1e-9;  // m, the slack of every distance test
// Most lattice points one sampling box may hold (walls, fill, solids): 2e7 points are 480 MB of
// positions and some 10 GB of engine fields, far beyond a case of the paper (~1e5 particles). A box
// of more points is nearly always a unit error (lengths in mm with a spacing in m) or a spacing
// far too small, which would otherwise take minutes and all memory before failing.
constexpr double kMaxLatticePoints = 2e7;

void check_lattice(const Lattice& lat) {
  if (lat.dim != 2 && lat.dim != 3) throw ConfigError(expected("lattice.dim", "2 or 3", lat.dim));
  if (!(lat.spacing > 0) || !std::isfinite(lat.spacing))
    throw ConfigError(expected("lattice.spacing", "> 0", lat.spacing));
  if (!lat.origin.allFinite()) throw ConfigError("lattice.origin: expected finite coordinates");
}

void check_layers(int layers) {
  if (layers < 1 || layers > 16) throw ConfigError(expected("layers", "in [1, 16]", layers));
}

Aabb merge(const Aabb& a, const Aabb& b) { return {a.lo.cwiseMin(b.lo), a.hi.cwiseMax(b.hi)}; }
Aabb grow(const Aabb& a, double d) { return {a.lo.array() - d, a.hi.array() + d}; }
Aabb intersect(const Aabb& a, const Aabb& b) { return {a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi)}; }

Aabb bounds_of(const std::vector<Solid>& solids) {
  Aabb box{Vec3::Constant(HUGE_VAL), Vec3::Constant(-HUGE_VAL)};
  for (const Solid& s : solids) box = merge(box, s.bounds());
  return box;
}

bool in_any(const std::vector<Solid>& solids, const Vec3& p) {
  return std::any_of(solids.begin(), solids.end(), [&](const Solid& s) { return s.contains(p); });
}

// Depth of p inside a union of solids: the largest distance to the surface of a solid that holds
// p (a lower bound of the distance to the union's boundary, exact where the solids overlap by more
// than the distances asked about). Negative if no solid holds p.
struct Depth {
  double d = -1;
  Vec3 closest{0, 0, 0};
  const Solid* solid = nullptr;  // the solid that gave d
};
Depth depth_in(const std::vector<Solid>& solids, const Vec3& p) {
  Depth best;
  for (const Solid& s : solids) {
    if (!s.contains(p)) continue;
    Vec3 q = s.closest_point(p);
    double d = (q - p).norm();
    if (d > best.d) best = {d, q, &s};
  }
  return best;
}

// Distance from p (outside every solid) to the union, with the closest point.
Depth nearest_of(const std::vector<Solid>& solids, const Vec3& p) {
  Depth best{HUGE_VAL, p, nullptr};
  for (const Solid& s : solids) {
    Vec3 q = s.closest_point(p);
    double d = (q - p).norm();
    if (d < best.d) best = {d, q, &s};
  }
  return best;
}

std::int8_t layer_of(double d, double h) {
  return static_cast<std::int8_t>(std::max(1.0, std::ceil(d / h - 1e-7)));
}

// Unit vector from p to q; for p on the surface (q == p) fall back to `fallback`.
Vec3 unit_toward(const Vec3& p, const Vec3& q, const Vec3& fallback) {
  Vec3 d = q - p;
  double n = d.norm();
  if (n > 1e-12) return d / n;
  double f = fallback.norm();
  return f > 0 ? Vec3(fallback / f) : Vec3(0, 0, 1);
}

Vec3 centre(const Aabb& b) { return 0.5 * (b.lo + b.hi); }

void push(BoundaryParticles& out, const Vec3& p, const Vec3& n, std::int8_t layer) {
  out.position.push_back(p);
  out.normal.push_back(n);
  out.layer.push_back(layer);
}

double segment_distance(const Vec3& a, const Vec3& b, const Vec3& p) {
  Vec3 ab = b - a;
  double len2 = ab.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Some unit vector perpendicular to e (|e| = 1).
Vec3 perpendicular(const Vec3& e) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(e[i]) < std::abs(e[k])) k = i;
  return e.cross(Vec3::Unit(k)).normalized();
}

void check_bar(const Bar& bar, std::size_t i) {
  std::string f = "bars[" + std::to_string(i + 1) + "]";
  if (!bar.a.allFinite() || !bar.b.allFinite()) throw ConfigError(f + ": expected finite end points");
  if (!(bar.radius > 0) || !std::isfinite(bar.radius)) throw ConfigError(expected(f + ".radius", "> 0", bar.radius));
  if (!((bar.b - bar.a).norm() > 0)) throw ConfigError(f + ": expected a != b");
}

}  // namespace

bool Formwork::contains(const Vec3& p) const { return in_any(cavity, p) && !in_any(obstacles, p); }

namespace {

// The index range of the lattice points in `box` (false: none); a ConfigError past kMaxLatticePoints.
bool lattice_range(const Lattice& lat, const Aabb& box, long lo[3], long hi[3], double& count) {
  const double h = lat.spacing;
  for (int k = 0; k < 3; ++k) {
    double a = (box.lo[k] - lat.origin[k]) / h - 0.5, b = (box.hi[k] - lat.origin[k]) / h - 0.5;
    if (!std::isfinite(a) || !std::isfinite(b) || b < a) return false;
    lo[k] = static_cast<long>(std::ceil(a - 1e-9));
    hi[k] = static_cast<long>(std::floor(b + 1e-9));
  }
  if (lat.dim == 2) {
    if (box.lo.z() > kTol || box.hi.z() < -kTol) return false;
    lo[2] = hi[2] = 0;
  }
  count = 1;
  for (int k = 0; k < 3; ++k) count *= std::max<long>(0, hi[k] - lo[k] + 1);
  if (count > kMaxLatticePoints) {
    const Vec3 size = box.hi - box.lo;
    throw ConfigError("lattice: the sampled box " + format_vec(box.lo) + "-" + format_vec(box.hi) + " m (size " +
                      format_vec(size) + " m) holds " + format_number(count) + " points of spacing " +
                      format_number(h) + " m, more than " + format_number(kMaxLatticePoints) +
                      "; are the lengths and the spacing in metres?");
  }
  return true;
}

}  // namespace

std::vector<Vec3> lattice_points(const Lattice& lat, const Aabb& box) {
  check_lattice(lat);
  const double h = lat.spacing;
  long lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
  double count = 0;
  if (!lattice_range(lat, box, lo, hi, count)) return {};
  const bool plane = lat.dim == 2;
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>(count));
  for (long k = lo[2]; k <= hi[2]; ++k)
    for (long j = lo[1]; j <= hi[1]; ++j)
      for (long i = lo[0]; i <= hi[0]; ++i) {
        Vec3 p = lat.origin + h * Vec3(i + 0.5, j + 0.5, k + 0.5);
        if (plane) p.z() = 0;
        pts.push_back(p);
      }
  return pts;
}

BoundaryParticles sample_walls(const Formwork& fw, const Lattice& lat, int layers) {
  check_lattice(lat);
  check_layers(layers);
  if (fw.cavity.empty()) throw ConfigError("formwork.cavity: expected at least one solid, got none");
  const double h = lat.spacing, reach = layers * h + kTol;
  Aabb scan = grow(merge(bounds_of(fw.cavity), fw.obstacles.empty() ? bounds_of(fw.cavity) : bounds_of(fw.obstacles)),
                   reach);
  BoundaryParticles out;
  for (const Vec3& p : lattice_points(lat, scan)) {
    if (in_any(fw.cavity, p)) {
      // Inside the cavity: a particle only if it is inside an obstacle near the obstacle's surface.
      Depth d = depth_in(fw.obstacles, p);
      if (d.d < 0 || d.d > reach) continue;
      push(out, p, unit_toward(p, d.closest, p - centre(d.solid->bounds())), layer_of(d.d, h));
      continue;
    }
    if (in_any(fw.openings, p)) continue;
    Depth d = nearest_of(fw.cavity, p);
    if (d.d > reach) continue;
    push(out, p, unit_toward(p, d.closest, Vec3(0, 0, 1)), layer_of(d.d, h));
  }
  return out;
}

BoundaryParticles sample_solid(const Solid& solid, const Lattice& lat, int layers, std::array<bool, 6> covered) {
  check_lattice(lat);
  check_layers(layers);
  const double h = lat.spacing, reach = layers * h + kTol;
  const Aabb bb = solid.bounds();
  // A box with covered faces: depth and normal from the nearest face that is not covered (in 2D
  // the z faces are never surfaces).
  const bool by_faces = std::any_of(covered.begin(), covered.end(), [](bool c) { return c; });
  std::vector<int> faces;
  if (by_faces) {
    if (!solid.is_box()) throw ConfigError("covered faces: only a box has faces to cover, got " + solid.describe());
    for (int f = 0; f < (lat.dim == 2 ? 4 : 6); ++f)
      if (!covered[f]) faces.push_back(f);
    if (faces.empty()) throw ConfigError("covered faces: every face of " + solid.describe() + " is covered");
  }
  BoundaryParticles out;
  for (const Vec3& p : lattice_points(lat, bb)) {
    if (!solid.contains(p)) continue;
    Vec3 q = solid.closest_point(p);
    double d = (q - p).norm();
    if (by_faces) {
      d = std::numeric_limits<double>::infinity();
      for (int f : faces) {
        const int axis = f / 2;
        const double df = f % 2 == 0 ? p[axis] - bb.lo[axis] : bb.hi[axis] - p[axis];
        if (df < d) {
          d = df;
          q = p;
          q[axis] += f % 2 == 0 ? -df : df;
        }
      }
    }
    if (d > reach) continue;
    push(out, p, unit_toward(p, q, p - centre(bb)), layer_of(d, h));
  }
  return out;
}

BoundaryParticles sample_bars(const std::vector<Bar>& bars, const Lattice& lat) {
  check_lattice(lat);
  const double h = lat.spacing;
  BoundaryParticles out;
  for (std::size_t ib = 0; ib < bars.size(); ++ib) {
    const Bar& bar = bars[ib];
    check_bar(bar, ib);
    const double rs = std::max(bar.radius - 0.5 * h, 0.0);  // ring radius
    const int around = rs > 0 ? std::max(3, static_cast<int>(std::lround(2 * M_PI * rs / h))) : 1;
    Vec3 axis = bar.b - bar.a;
    const double len = axis.norm();
    const Vec3 e = axis / len;
    if (lat.dim == 2) {
      const bool across = std::hypot(axis.x(), axis.y()) <= 1e-9 * len;
      const bool in_plane = std::abs(bar.a.z()) <= kTol && std::abs(bar.b.z()) <= kTol;
      if (across) {
        // Disc cross-section: a circle of particles (or one on the axis, normal +y).
        const Vec3 c(bar.a.x(), bar.a.y(), 0);
        if (rs == 0) {
          push(out, c, Vec3(0, 1, 0), 1);
          continue;
        }
        for (int j = 0; j < around; ++j) {
          double t = 2 * M_PI * j / around;
          Vec3 n(std::cos(t), std::sin(t), 0);
          push(out, c + rs * n, n, 1);
        }
        continue;
      }
      if (!in_plane)
        throw ConfigError("bars[" + std::to_string(ib + 1) +
                          "]: expected (in 2D) a bar perpendicular to the x-y plane or lying in z = 0");
      // A strip in the plane: two lines at +-rs (or one on the axis).
      const int n_ax = std::max(1, static_cast<int>(std::lround(len / h)));
      const Vec3 side(-e.y(), e.x(), 0);
      for (int i = 0; i < n_ax; ++i) {
        Vec3 c = bar.a + (i + 0.5) / n_ax * axis;
        c.z() = 0;
        if (rs == 0) {
          push(out, c, side, 1);
        } else {
          push(out, c + rs * side, side, 1);
          push(out, c - rs * side, -side, 1);
        }
      }
      continue;
    }
    const int n_ax = std::max(1, static_cast<int>(std::lround(len / h)));
    const Vec3 u = perpendicular(e), w = e.cross(u);
    for (int i = 0; i < n_ax; ++i) {
      const Vec3 c = bar.a + (i + 0.5) / n_ax * axis;
      if (rs == 0) {
        push(out, c, u, 1);
        continue;
      }
      // Rings staggered by half a step, so neighbouring rings do not line up.
      const double shift = (i % 2) * M_PI / around;
      for (int j = 0; j < around; ++j) {
        double t = 2 * M_PI * j / around + shift;
        Vec3 n = std::cos(t) * u + std::sin(t) * w;
        push(out, c + rs * n, n, 1);
      }
    }
  }
  return out;
}

std::vector<Bar> rebar_rows(const RebarRowsDef& def) {
  if (def.axis < 0 || def.axis > 2) throw ConfigError(expected("axis", "0, 1 or 2", def.axis));
  if (def.along < 0 || def.along > 2) throw ConfigError(expected("along", "0, 1 or 2", def.along));
  if (def.along == def.axis) throw ConfigError(expected("along", "an axis other than `axis`", def.along));
  if (def.count < 1) throw ConfigError(expected("count", ">= 1", def.count));
  if (!(def.diameter > 0) || !std::isfinite(def.diameter)) throw ConfigError(expected("diameter", "> 0", def.diameter));
  if (!(def.clear_spacing >= 0) || !std::isfinite(def.clear_spacing))
    throw ConfigError(expected("clear_spacing", ">= 0", def.clear_spacing));
  if (!std::isfinite(def.center)) throw ConfigError(expected("center", "a finite number", def.center));
  if (!std::isfinite(def.from)) throw ConfigError(expected("from", "a finite number", def.from));
  if (!(def.to > def.from) || !std::isfinite(def.to)) throw ConfigError(expected("to", "> from", def.to));
  if (def.rows.empty()) throw ConfigError("rows: expected at least one row position, got none");
  const int third = 3 - def.axis - def.along;
  const double pitch = def.clear_spacing + def.diameter;
  std::vector<Bar> bars;
  for (double row : def.rows) {
    if (!std::isfinite(row)) throw ConfigError(expected("rows", "finite positions", row));
    for (int j = 0; j < def.count; ++j) {
      Bar bar;
      bar.radius = 0.5 * def.diameter;
      double offset = def.center + (j - 0.5 * (def.count - 1)) * pitch;
      bar.a[def.axis] = def.from;
      bar.b[def.axis] = def.to;
      bar.a[def.along] = bar.b[def.along] = offset;
      bar.a[third] = bar.b[third] = row;
      bars.push_back(bar);
    }
  }
  return bars;
}

namespace {

// Sub-sample points of a lattice cell (offsets from its centre in units of l0): the first
// kCellSamples points of the R_d low-discrepancy sequence (Roberts 2018: x_n = frac(1/2 + n alpha),
// alpha_i = phi_d^-i with phi_d the real root of x^(d+1) = x + 1). Unlike a regular sub-grid, whose
// error for a plane parallel to a cell face repeats in every cell the plane cuts (up to half a
// sub-step of the whole face), its projections on every axis are spread evenly, so the error of
// a cut cell is about 1/kCellSamples whatever the offset of the plane.
constexpr int kCellSamples = 128;
const std::vector<Vec3>& cell_samples(int dim) {
  static const std::vector<Vec3> sets[2] = {
      [] {
        const double phi = 1.32471795724474602596;  // x^3 = x + 1
        std::vector<Vec3> u;
        for (int n = 1; n <= kCellSamples; ++n) {
          double a = 0.5 + n / phi, b = 0.5 + n / (phi * phi);
          u.emplace_back(a - std::floor(a) - 0.5, b - std::floor(b) - 0.5, 0.0);
        }
        return u;
      }(),
      [] {
        const double phi = 1.22074408460575947536;  // x^4 = x + 1
        std::vector<Vec3> u;
        for (int n = 1; n <= kCellSamples; ++n) {
          Vec3 v;
          for (int k = 0; k < 3; ++k) {
            double a = 0.5 + n * std::pow(phi, -(k + 1));
            v[k] = a - std::floor(a) - 0.5;
          }
          u.push_back(v);
        }
        return u;
      }()};
  return sets[dim == 2 ? 0 : 1];
}

}  // namespace

FillResult fill_region(const Solid& region, const Formwork& fw, const Lattice& lat,
                       const std::vector<Solid>& exclude, const std::vector<Bar>& bars) {
  check_lattice(lat);
  if (fw.cavity.empty()) throw ConfigError("formwork.cavity: expected at least one solid, got none");
  for (std::size_t i = 0; i < bars.size(); ++i) check_bar(bars[i], i);
  const double h = lat.spacing, gap = 0.5 * h - kTol;
  const bool plane = lat.dim == 2;
  std::vector<Solid> keep_off = fw.obstacles;
  keep_off.insert(keep_off.end(), exclude.begin(), exclude.end());
  // In the fillable space (bars: their own cylinder).
  auto fillable = [&](const Vec3& q) {
    if (!region.contains(q) || !in_any(fw.cavity, q) || in_any(keep_off, q)) return false;
    for (const Bar& b : bars)
      if (segment_distance(b.a, b.b, q) < b.radius) return false;
    return true;
  };
  // Distance from q to the nearest surface that bounds the space (a lower bound is enough: it only
  // decides whether the cell needs sub-samples).
  auto clearance = [&](const Vec3& q) {
    double d = region.distance(q);
    for (const Solid& s : fw.cavity) d = std::min(d, s.distance(q));
    for (const Solid& s : keep_off) d = std::min(d, s.distance(q));
    for (const Bar& b : bars) d = std::min(d, std::abs(segment_distance(b.a, b.b, q) - b.radius));
    return d;
  };
  const double half_diagonal = 0.5 * h * std::sqrt(plane ? 2.0 : 3.0) + kTol;
  const std::vector<Vec3>& samples = cell_samples(lat.dim);
  const double cell = plane ? h * h : h * h * h;  // 2D: times the 1 m slab
  FillResult out;
  double inside_cells = 0;
  // Cells whose centre is outside the region's box may still reach into it: scan half an l0 wider
  // (the size guard as for the box itself, whose message the user can relate to the region).
  const Aabb box = intersect(region.bounds(), bounds_of(fw.cavity));
  long lo[3], hi[3];
  double count = 0;
  if (!lattice_range(lat, box, lo, hi, count)) return out;
  for (const Vec3& p : lattice_points(lat, grow(box, 0.5 * h + kTol))) {
    const bool centre_in = fillable(p);
    bool take = centre_in;
    for (std::size_t i = 0; take && i < bars.size(); ++i)
      if (segment_distance(bars[i].a, bars[i].b, p) < bars[i].radius + gap) take = false;
    if (take) out.points.push_back(p);
    if (clearance(p) > half_diagonal) {
      inside_cells += centre_in ? 1.0 : 0.0;
      continue;
    }
    int hits = 0;
    for (const Vec3& u : samples) hits += fillable(p + h * u);
    inside_cells += hits / double(samples.size());
  }
  out.requested = inside_cells * cell;
  out.filled = static_cast<double>(out.points.size()) * cell;
  return out;
}

std::vector<Vec3> fill(const Solid& region, const Formwork& fw, const Lattice& lat, const std::vector<Solid>& exclude,
                       const std::vector<Bar>& bars) {
  return fill_region(region, fw, lat, exclude, bars).points;
}

Lbox lbox(const LboxDef& def) {
  if (def.dim != 2 && def.dim != 3) throw ConfigError(expected("dim", "2 or 3", def.dim));
  auto positive = [](const char* f, double v) {
    if (!(v > 0) || !std::isfinite(v)) throw ConfigError(expected(f, "> 0", v));
  };
  positive("spacing", def.spacing);
  check_layers(def.layers);
  positive("width", def.width);
  positive("vertical_length", def.vertical_length);
  positive("vertical_height", def.vertical_height);
  if (!(def.h_room > 0 && def.h_room < def.vertical_height))
    throw ConfigError(expected("h_room", "in (0, vertical_height)", def.h_room));
  const double t = def.layers * def.spacing;  // gate and wall thickness
  if (!(def.horizontal_length > t) || !std::isfinite(def.horizontal_length))
    throw ConfigError(expected("horizontal_length", "> layers * spacing", def.horizontal_length));

  const bool plane = def.dim == 2;
  const double w = def.width, x1 = def.vertical_length, x2 = x1 + def.horizontal_length;
  const double top = def.vertical_height, hr = def.h_room;
  const double far = top + x2 + w + 1.0;  // margin for openings: beyond everything
  // A room from x, width and up ranges; in 2D up is y and the width is the z slab [-0.5, 0.5].
  auto room = [&](double xa, double xb, double wa, double wb, double ua, double ub) {
    return plane ? Solid::box({xa, ua, -0.5}, {xb, ub, 0.5}) : Solid::box({xa, wa, ua}, {xb, wb, ub});
  };
  auto aabb = [&](double xa, double xb, double wa, double wb, double ua, double ub) {
    return plane ? Aabb{{xa, ua, -0.5}, {xb, ub, 0.5}} : Aabb{{xa, wa, ua}, {xb, wb, ub}};
  };

  Formwork fw;
  Solid vertical = room(0, x1, 0, w, 0, top);
  // The cavity's horizontal part reaches under the vertical room: the union is the same L, and the
  // overlap keeps depth tests exact at the seam x = vertical_length.
  fw.cavity = {vertical, room(0, x2, 0, w, 0, hr)};
  fw.openings.push_back(room(-far, x2 + far, -far, w + far, top, top + far));
  if (!def.horizontal_top)  // starts beyond the fixed wall above the passage, which stays
    fw.openings.push_back(room(x1 + t, x2 + far, -far, w + far, hr, hr + far));
  return Lbox{def,
              std::move(fw),
              vertical,
              room(x1, x2, 0, w, 0, hr),
              room(x1, x1 + t, 0, w, 0, hr),
              aabb(x1, x1 + t, -t, w + t, hr, top + hr + t)};
}

}  // namespace scc::geometry
