// Casting sequences (docs/casting.md): inlets that pour fluid on the lattice after each accepted
// step, outlets that take it out, walls taken away between stages, and the probes that follow a
// cast. Pouring and draining run after a step has been accepted (Scene::step), never inside the
// step's transaction, so a rejected step has nothing of theirs to undo.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scc/core/error.hpp"
#include "scene_impl.hpp"

namespace scc {
namespace {

// An exit point is free when no particle is closer than this (l0): a new layer follows the last
// one once that has moved about a spacing away, so the poured fluid keeps the lattice's density.
constexpr double kFree = 0.95;

std::string named(const InletDef& d) { return "inlet '" + d.name + "'"; }

void check_finite_positive(const std::string& what, double v) {
  if (!(std::isfinite(v) && v > 0)) throw ConfigError(expected(what, "> 0", v));
}

// 1D lattice coordinates origin + (i + 1/2) l0 in [lo, hi], or in [lo, hi) when half_open: a
// rectangle's side of n l0 then holds n points wherever it lies (with both ends in, a side whose
// ends fall on lattice points holds n + 1, and an exit 3 l0 deep poured 4 l0 wide).
std::vector<double> lattice_range(double lo, double hi, double origin, double l0, bool half_open) {
  std::vector<double> out;
  const double eps = 1e-9 * l0;
  for (long i = static_cast<long>(std::floor((lo - origin) / l0 - 0.5)) - 1;; ++i) {
    const double x = origin + (double(i) + 0.5) * l0;
    if (half_open ? x >= hi - eps : x > hi + eps) break;
    if (x >= lo - eps) out.push_back(x);
  }
  return out;
}

// n offsets l0 apart centred on 0, n = the number of spacings that fit in `length` (at least 1).
std::vector<double> centred(double length, double l0) {
  const long n = std::max(1L, static_cast<long>(std::floor(length / l0 + 1e-9)));
  std::vector<double> out(static_cast<std::size_t>(n));
  for (long j = 0; j < n; ++j) out[static_cast<std::size_t>(j)] = (double(j) - 0.5 * double(n - 1)) * l0;
  return out;
}

}  // namespace

// ---- definitions ---------------------------------------------------------------------------------
int Scene::add_inlet(const InletDef& d0) {
  Impl& s = *impl_;
  s.check_not_running("inlet");
  InletDef d = d0;
  const std::string w = d.name.empty() ? std::string("inlet") : named(d);
  if (d.name.empty()) throw ConfigError("inlet.name: expected a non-empty string");
  if (inlet_id(d.name) >= 0) throw ConfigError("inlet.name: '" + d.name + "' is already defined");
  if (d.material < 0 || d.material >= static_cast<int>(s.materials.size()))
    throw ConfigError(expected(w + ": material id", "an existing material", d.material));
  if (!d.position.allFinite()) throw ConfigError(w + ": position: expected finite numbers");
  if (s.def.dim == 2) {
    d.position.z() = 0;
    d.direction.z() = 0;
  }
  if (!d.direction.allFinite() || d.direction.norm() == 0)
    throw ConfigError(w + ": direction: expected a non-zero vector" + (s.def.dim == 2 ? " in the x-y plane" : "") +
                      ", got " + format_vec(d0.direction));
  d.direction.normalize();
  if (d.shape == InletShape::disc) {
    check_finite_positive(w + ": radius", d.radius);
    if (d.radius < 0.5 * s.def.spacing)
      throw ConfigError(expected(w + ": radius", ">= l0/2 = " + format_number(0.5 * s.def.spacing) + " m", d.radius));
  } else {
    check_finite_positive(w + ": width", d.width);
    if (d.width < s.def.spacing)
      throw ConfigError(expected(w + ": width", ">= l0 = " + format_number(s.def.spacing) + " m", d.width));
    if (s.def.dim == 3) {
      check_finite_positive(w + ": depth", d.depth);
      if (d.depth < s.def.spacing)
        throw ConfigError(expected(w + ": depth", ">= l0 = " + format_number(s.def.spacing) + " m", d.depth));
      if (!d.width_axis.allFinite()) throw ConfigError(w + ": width_axis: expected finite numbers");
      if (d.width_axis.norm() > 0) {
        const Vec3 across = d.width_axis - d.width_axis.dot(d.direction) * d.direction;
        if (across.norm() < 1e-6 * d.width_axis.norm())
          throw ConfigError(w + ": width_axis: expected a direction across the flow direction, got " + format_vec(d.width_axis));
      }
    }
  }
  if (!(std::isfinite(d.rate) && d.rate >= 0)) throw ConfigError(expected(w + ": rate", ">= 0 (m^3/s)", d.rate));
  if (!(std::isfinite(d.speed) && d.speed >= 0)) throw ConfigError(expected(w + ": speed", ">= 0 (m/s)", d.speed));
  if (!std::isfinite(d.start)) throw ConfigError(expected(w + ": start", "a finite time (s)", d.start));
  if (!(d.stop > d.start)) throw ConfigError(expected(w + ": stop", "> start = " + format_number(d.start) + " s", d.stop));
  s.inlet_defs.push_back(std::move(d));
  const int id = static_cast<int>(s.inlet_defs.size()) - 1;
  if (s.initialized) {
    try {
      s.check_inlets(s.def.dt_max, id);  // now, at the script's line, not at the next run
    } catch (...) {
      s.inlet_defs.pop_back();
      throw;
    }
  }
  s.inlet_state(id);
  return id;
}

int Scene::inlet_id(const std::string& name) const {
  for (std::size_t k = 0; k < impl_->inlet_defs.size(); ++k)
    if (impl_->inlet_defs[k].name == name) return static_cast<int>(k);
  return -1;
}

int Scene::inlet_count() const { return static_cast<int>(impl_->inlet_defs.size()); }

const InletDef& Scene::inlet(int id) const {
  if (id < 0 || id >= inlet_count()) throw ConfigError(expected("inlet id", "an existing inlet", id));
  return impl_->inlet_defs[id];
}

void Scene::set_inlet(int id, const InletDef& d) {
  Impl& s = *impl_;
  s.check_not_running("set_inlet");
  const InletDef old = inlet(id);
  if (d.name != old.name) throw ConfigError("set_inlet: the name cannot change ('" + old.name + "' -> '" + d.name + "')");
  // Checked as a new inlet would be, then put in the old one's place (its totals are kept).
  s.inlet_defs.erase(s.inlet_defs.begin() + id);
  try {
    add_inlet(d);
  } catch (...) {
    s.inlet_defs.insert(s.inlet_defs.begin() + id, old);
    throw;
  }
  InletDef added = std::move(s.inlet_defs.back());
  s.inlet_defs.pop_back();
  s.inlet_defs.insert(s.inlet_defs.begin() + id, std::move(added));
}

InletTotals Scene::inlet_totals(int id) const {
  inlet(id);
  const InletState* st = impl_->find_inlet_state(id);
  return st ? st->totals : InletTotals{};
}

int Scene::add_outlet(const OutletDef& d) {
  Impl& s = *impl_;
  s.check_not_running("outlet");
  if (d.name.empty()) throw ConfigError("outlet.name: expected a non-empty string");
  if (outlet_id(d.name) >= 0) throw ConfigError("outlet.name: '" + d.name + "' is already defined");
  const std::string w = "outlet '" + d.name + "'";
  if (d.material < -1 || d.material >= static_cast<int>(s.materials.size()))
    throw ConfigError(expected(w + ": material id", "an existing material", d.material));
  for (int k = 0; k < s.def.dim; ++k)  // (a 2D region spans z freely)
    if (!std::isfinite(d.region.lo[k]) || !std::isfinite(d.region.hi[k]))
      throw ConfigError(w + ": region: expected finite corners, got " + format_vec(d.region.lo) + " .. " + format_vec(d.region.hi));
  for (int k = 0; k < s.def.dim; ++k)
    if (!(d.region.hi[k] > d.region.lo[k]))
      throw ConfigError(w + ": region: expected min < max on every axis, got " + format_vec(d.region.lo) + " .. " +
                        format_vec(d.region.hi));
  s.outlet_defs.push_back(d);
  const int id = static_cast<int>(s.outlet_defs.size()) - 1;
  s.outlet_state(id);
  return id;
}

int Scene::outlet_id(const std::string& name) const {
  for (std::size_t k = 0; k < impl_->outlet_defs.size(); ++k)
    if (impl_->outlet_defs[k].name == name) return static_cast<int>(k);
  return -1;
}

int Scene::outlet_count() const { return static_cast<int>(impl_->outlet_defs.size()); }

const OutletDef& Scene::outlet(int id) const {
  if (id < 0 || id >= outlet_count()) throw ConfigError(expected("outlet id", "an existing outlet", id));
  return impl_->outlet_defs[id];
}

OutletTotals Scene::outlet_totals(int id) const {
  outlet(id);
  const OutletState* st = impl_->find_outlet_state(id);
  return st ? st->totals : OutletTotals{};
}

InletState& Scene::Impl::inlet_state(int k) {
  for (auto& st : inlets)
    if (st.name == inlet_defs[k].name) return st;
  inlets.push_back(InletState{inlet_defs[k].name, {}});
  return inlets.back();
}

OutletState& Scene::Impl::outlet_state(int k) {
  for (auto& st : outlets)
    if (st.name == outlet_defs[k].name) return st;
  outlets.push_back(OutletState{outlet_defs[k].name, {}});
  return outlets.back();
}

const InletState* Scene::Impl::find_inlet_state(int k) const {
  for (const auto& st : inlets)
    if (st.name == inlet_defs[k].name) return &st;
  return nullptr;
}

const OutletState* Scene::Impl::find_outlet_state(int k) const {
  for (const auto& st : outlets)
    if (st.name == outlet_defs[k].name) return &st;
  return nullptr;
}

// ---- the exit ------------------------------------------------------------------------------------
Vec3 Scene::Impl::inlet_centre(int k, double t) const {
  const InletDef& d = inlet_defs[k];
  if (!d.position_fn) return d.position;
  Vec3 c = d.position_fn(t);
  if (!c.allFinite())
    throw ConfigError(named(d) + ": the position function gave " + format_vec(c) + " at t = " + format_number(t) + " s");
  if (def.dim == 2) c.z() = 0;
  return c;
}

std::vector<Vec3> Scene::Impl::exit_points(int k, const Vec3& c) const {
  const InletDef& d = inlet_defs[k];
  const double l0 = def.spacing;
  const int dim = def.dim;
  const Vec3& dir = d.direction;
  int axis = -1;
  for (int a = 0; a < dim; ++a)
    if (std::abs(dir[a]) > 1 - 1e-9) axis = a;
  std::vector<Vec3> pts;
  const bool disc = d.shape == InletShape::disc;
  // Half extents across: (u, v) = (width, depth) of a rectangle, (R, R) of a disc.
  const double hu = disc ? d.radius : 0.5 * d.width, hv = disc ? d.radius : 0.5 * d.depth;
  auto keep = [&](double a, double b) {
    return !disc || a * a + b * b <= d.radius * d.radius * (1 + 1e-9);
  };
  if (axis >= 0) {
    // Across an axis-aligned direction the exit points are the scene's lattice points.
    int u = -1, v = -1;
    if (dim == 2) {
      u = 1 - axis;
    } else {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      u = std::min(a1, a2);
      v = std::max(a1, a2);
      if (!disc && d.width_axis.norm() > 0) {
        const Vec3 wa = d.width_axis.normalized();
        if (std::abs(wa[v]) > 1 - 1e-9) std::swap(u, v);
        else if (!(std::abs(wa[u]) > 1 - 1e-9))
          throw ConfigError(named(d) + ": width_axis: expected a scene axis across the axis-aligned direction " +
                            format_vec(dir) + ", got " + format_vec(d.width_axis));
      }
    }
    // A rectangle takes the points in [c - w/2, c + w/2) along each side, so that its exit area is
    // its own (sides that are whole multiples of l0); a disc the points within its radius.
    const auto us = lattice_range(c[u] - hu, c[u] + hu, d.lattice_origin[u], l0, !disc);
    const auto vs = v >= 0 ? lattice_range(c[v] - hv, c[v] + hv, d.lattice_origin[v], l0, !disc) : std::vector<double>{0.0};
    for (double xu : us)
      for (double xv : vs) {
        if (!keep(xu - c[u], v >= 0 ? xv - c[v] : 0.0)) continue;
        Vec3 x = c;
        x[u] = xu;
        if (v >= 0) x[v] = xv;
        pts.push_back(x);
      }
    if (pts.empty()) {  // a disc whose centre sits between lattice points: the nearest one
      Vec3 x = c;
      x[u] = d.lattice_origin[u] + (std::floor((c[u] - d.lattice_origin[u]) / l0) + 0.5) * l0;
      if (v >= 0) x[v] = d.lattice_origin[v] + (std::floor((c[v] - d.lattice_origin[v]) / l0) + 0.5) * l0;
      pts.push_back(x);
    }
  } else {
    // Any other direction: the exit's own square lattice, centred on the exit.
    Vec3 e1, e2 = Vec3::Zero();
    if (dim == 2) {
      e1 = Vec3(-dir.y(), dir.x(), 0);
    } else {
      Vec3 w = !disc && d.width_axis.norm() > 0 ? d.width_axis : Vec3(1, 0, 0);
      if (std::abs(w.normalized().dot(dir)) > 0.9) w = Vec3(0, 1, 0);
      e1 = (w - w.dot(dir) * dir).normalized();
      e2 = dir.cross(e1);
    }
    const auto us = centred(2 * hu, l0);
    const auto vs = dim == 3 ? centred(2 * hv, l0) : std::vector<double>{0.0};
    for (double a : us)
      for (double b : vs)
        if (keep(a, b)) pts.push_back(c + a * e1 + b * e2);
    if (pts.empty()) pts.push_back(c);
  }
  if (dim == 2)
    for (auto& x : pts) x.z() = 0;
  return pts;
}

// At a run's start (and when an inlet is added to a running scene): every inlet that may pour is
// inside the formwork, does not point into a wall, and can pass its rate.
void Scene::Impl::check_inlets(double dt, int only) {
  const double l0 = def.spacing;
  const double area = std::pow(l0, def.dim - 1), vol = std::pow(l0, def.dim);
  const double t = clock.time;
  for (int k = 0; k < static_cast<int>(inlet_defs.size()); ++k) {
    const InletDef& d = inlet_defs[k];
    if ((only >= 0 && k != only) || !d.on || t >= d.stop) continue;
    const double tc = std::max(t, d.start);
    const Vec3 c = inlet_centre(k, tc);
    const std::vector<Vec3> pts = exit_points(k, c);
    for (const Vec3& x : pts) {
      bool below = false;
      if (const int a = outside_bounds(x, 0.0, below); a >= 0)
        throw ConfigError(named(d) + ": its exit point at " + format_vec(x) + " lies outside the formwork (" + "xyz"[a] +
                          " beyond the boundary particles, which span " + format_number(bounds.lo[a]) + " .. " +
                          format_number(bounds.hi[a]) + " m)");
    }
    // Probes at the exit and up to 2 l0 ahead of it, against the boundary particles.
    constexpr int kAhead = 4;
    std::vector<Vec3> all;
    std::vector<std::uint8_t> query, target;
    for (std::size_t i = 0; i < p.size(); ++i) {
      all.push_back(p.position[i]);
      query.push_back(0);
      target.push_back(p.kind[i] != ParticleKind::fluid && p.active[i]);
    }
    const std::size_t n0 = all.size();
    for (const Vec3& x : pts)
      for (int a = 0; a <= kAhead; ++a) {
        all.push_back(x + (0.5 * a * l0) * d.direction);
        query.push_back(1);
        target.push_back(0);
      }
    mps::NeighbourList close;
    close.build(all, query, target, kFree * l0, domain);
    for (std::size_t q = n0; q < all.size(); ++q) {
      const int a = static_cast<int>((q - n0) % (kAhead + 1));
      const double reach = a == 0 ? kFree * l0 : 0.5 * l0;
      for (auto j : close.of(q)) {
        if (domain.delta(all[q], all[j]).norm() >= reach) continue;
        const Vec3& x = pts[(q - n0) / (kAhead + 1)];
        const std::string wall = "wall '" + walls[p.wall[j]].def.name + "'";
        if (a == 0)
          throw ConfigError(named(d) + ": its exit point at " + format_vec(x) + " lies inside or against " + wall +
                            " (its particle at " + format_vec(all[j]) + " is closer than " + format_number(kFree) + " l0)");
        throw ConfigError(named(d) + ": points into " + wall + ": its particle at " + format_vec(all[j]) + " lies " +
                          format_number(0.5 * a) + " l0 ahead of the exit point " + format_vec(x) + " along the direction " +
                          format_vec(d.direction));
      }
    }
    const double r = d.rate_fn ? d.rate_fn(tc) : d.rate;
    if (!(std::isfinite(r) && r >= 0))
      throw ConfigError(named(d) + ": rate: expected >= 0 (m^3/s), got " + format_number(r) + " at t = " + format_number(tc) + " s");
    const double layer = double(pts.size()) * vol;
    const double cap = d.speed * double(pts.size()) * area;
    if (d.speed > 0 && r > cap * (1 + 1e-9))
      throw ConfigError(named(d) + ": rate " + format_number(r) + " m^3/s needs an exit speed of at least " +
                        format_number(r / (double(pts.size()) * area)) + " m/s through its " + std::to_string(pts.size()) +
                        " lattice points (" + format_number(double(pts.size()) * area) + " m^2); speed is " +
                        format_number(d.speed) + " m/s, which passes at most " + format_number(cap) + " m^3/s");
    if (r * dt > layer * (1 + 1e-9))
      throw ConfigError(named(d) + ": rate " + format_number(r) + " m^3/s needs " + format_number(r * dt / layer) +
                        " layers of particles per step at dt = " + format_number(dt) + " s (a layer: " +
                        std::to_string(pts.size()) + " particles, " + format_number(layer) + " m^3); lower dt_max to " +
                        format_number(layer / r) + " s or the rate to " + format_number(layer / dt) +
                        " m^3/s, or widen the exit");
  }
}

// ---- pouring and draining (after an accepted step) -----------------------------------------------
void Scene::Impl::emit_layer(int k, const std::vector<Vec3>& points, const Vec3& velocity) {
  append_fluid(inlet_defs[k].material, points, velocity);
}

void Scene::Impl::pour_inlets(double t, double dt, StepReport& rep) {
  const double l0 = def.spacing;
  const double area = std::pow(l0, def.dim - 1), vol = std::pow(l0, def.dim);
  for (int k = 0; k < static_cast<int>(inlet_defs.size()); ++k) {
    const InletDef& d = inlet_defs[k];
    if (!d.on) continue;
    const double t0 = std::max(t - dt, d.start), t1 = std::min(t, d.stop);
    if (!(t1 > t0)) continue;
    if (d.on_fn && !d.on_fn(t)) continue;
    const double r = d.rate_fn ? d.rate_fn(t) : d.rate;
    if (!(std::isfinite(r) && r >= 0))
      throw ConfigError(named(d) + ": rate: expected >= 0 (m^3/s), got " + format_number(r) + " at t = " + format_number(t) + " s");
    if (r == 0) continue;
    InletState& st = inlet_state(k);
    st.totals.asked += r * (t1 - t0);
    st.totals.owed += r * (t1 - t0);
    const Vec3 c = inlet_centre(k, t);
    {
      bool below = false;
      if (const int a = outside_bounds(c, 0.0, below); a >= 0)
        throw ConfigError(named(d) + ": at t = " + format_number(t) + " s its exit centre at " + format_vec(c) +
                          " lies outside the formwork (" + "xyz"[a] + " beyond the boundary particles, which span " +
                          format_number(bounds.lo[a]) + " .. " + format_number(bounds.hi[a]) + " m)");
    }
    const std::vector<Vec3> pts = exit_points(k, c);
    const double layer = double(pts.size()) * vol;
    if (r * dt > layer * (1 + 1e-9))
      throw ConfigError(named(d) + ": rate " + format_number(r) + " m^3/s needs " + format_number(r * dt / layer) +
                        " layers of particles per step at dt = " + format_number(dt) + " s, t = " + format_number(t) +
                        " s (a layer: " + std::to_string(pts.size()) + " particles); lower dt_max to " +
                        format_number(layer / r) + " s or the rate to " + format_number(layer / dt) + " m^3/s");
    const double speed = d.speed > 0 ? d.speed : r / (double(pts.size()) * area);
    if (r > speed * double(pts.size()) * area * (1 + 1e-9))
      throw ConfigError(named(d) + ": rate " + format_number(r) + " m^3/s at t = " + format_number(t) +
                        " s needs an exit speed of at least " + format_number(r / (double(pts.size()) * area)) +
                        " m/s; speed is " + format_number(d.speed) + " m/s");
    if (st.totals.owed < layer * (1 - 1e-9)) continue;  // whole layers only: the exit's lattice stays whole
    for (const Vec3& x : pts) {
      bool below = false;
      if (const int a = outside_bounds(x, 0.0, below); a >= 0)
        throw ConfigError(named(d) + ": at t = " + format_number(t) + " s its exit point at " + format_vec(x) +
                          " lies outside the formwork (" + "xyz"[a] + " beyond the boundary particles, which span " +
                          format_number(bounds.lo[a]) + " .. " + format_number(bounds.hi[a]) + " m)");
    }
    // Free points: no active particle closer than kFree l0.
    const std::size_t n0 = p.size();
    std::vector<Vec3> all(p.position.begin(), p.position.end());
    all.insert(all.end(), pts.begin(), pts.end());
    std::vector<std::uint8_t> query(all.size(), 0), target(all.size(), 0);
    for (std::size_t i = 0; i < n0; ++i) target[i] = p.active[i];
    for (std::size_t q = n0; q < all.size(); ++q) query[q] = 1;
    mps::NeighbourList close;
    close.build(all, query, target, kFree * l0, domain);
    std::vector<Vec3> free;
    for (std::size_t q = 0; q < pts.size(); ++q) {
      bool ok = true;
      for (auto j : close.of(n0 + q)) {
        if (domain.delta(all[n0 + q], all[j]).norm() >= kFree * l0) continue;
        if (p.kind[j] != ParticleKind::fluid)
          throw ConfigError(named(d) + ": at t = " + format_number(t) +
                            " s its exit point at " + format_vec(pts[q]) + " lies inside or against wall '" +
                            walls[p.wall[j]].def.name + "' (its particle at " + format_vec(all[j]) +
                            "): the exit moved into a wall");
        ok = false;  // fluid in front of the exit: no break, a wall behind it is still an error
      }
      if (ok) free.push_back(pts[q]);
    }
    const long can = static_cast<long>(std::floor(st.totals.owed / vol + 1e-9));
    if (static_cast<long>(free.size()) > can) free.resize(static_cast<std::size_t>(std::max(0L, can)));
    // Behind by a whole layer or more after the step: the exit is (partly) blocked.
    auto account = [&] {
      st.totals.owed_max = std::max(st.totals.owed_max, st.totals.owed);
      if (st.totals.owed >= layer * (1 - 1e-9)) st.totals.blocked += t1 - t0;
    };
    if (free.empty()) {
      account();
      if (st.totals.owed > 3 * layer && inlet_warned.size() <= std::size_t(k)) inlet_warned.resize(std::size_t(k) + 1, 0);
      if (st.totals.owed > 3 * layer && !inlet_warned[k] && progress_warnings) {
        inlet_warned[k] = 1;
        if (progress_line_open) std::fputc('\n', stderr);
        progress_line_open = false;
        std::fprintf(stderr, "note: %s at t = %.6g s: its exit is blocked by the fluid in front of it (%.3g layers owed); "
                     "it pours again when that moves away (said once)\n", named(d).c_str(), t, st.totals.owed / layer);
      }
      continue;
    }
    emit_layer(k, free, speed * d.direction);
    const long n = static_cast<long>(free.size());
    st.totals.owed -= double(n) * vol;
    st.totals.poured += double(n) * vol;
    st.totals.particles += n;
    if (st.totals.t_first < 0) st.totals.t_first = t;
    st.totals.t_last = t;
    rep.poured += static_cast<int>(n);
    account();
  }
}

void Scene::Impl::drain_outlets(StepReport& rep) {
  if (outlet_defs.empty()) return;
  const double vol = std::pow(def.spacing, def.dim);
  std::vector<std::uint8_t> mask(p.size(), 0);
  long n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid || p.body[i] >= 0) continue;
    for (int k = 0; k < static_cast<int>(outlet_defs.size()); ++k) {
      const OutletDef& o = outlet_defs[k];
      if (o.material >= 0 && p.material[i] != o.material) continue;
      bool in = true;
      for (int a = 0; a < def.dim; ++a) in = in && p.position[i][a] >= o.region.lo[a] && p.position[i][a] <= o.region.hi[a];
      if (!in) continue;
      mask[i] = 1;
      OutletState& st = outlet_state(k);
      st.totals.particles += 1;
      st.totals.volume += vol;
      ++n;
      break;
    }
  }
  if (n == 0) return;
  erase_particles(mask);
  fluid_count -= n;
  rep.drained = static_cast<int>(n);
}

void Scene::Impl::erase_particles(const std::vector<std::uint8_t>& mask) {
  renumber_members(p.erase(mask));
}

// What holds particle indices across steps -- the walls' and the bodies' member lists -- follows
// a renumbering map (old index -> new, -1: taken out); the neighbour lists are rebuilt.
void Scene::Impl::renumber_members(const std::vector<std::int32_t>& map) {
  for (auto& w : walls) {
    std::size_t keep = 0;
    for (std::size_t m = 0; m < w.members.size(); ++m)
      if (map[w.members[m]] >= 0) {
        w.members[keep] = map[w.members[m]];
        if (keep < w.initial.size() && m < w.initial.size()) w.initial[keep] = w.initial[m];
        ++keep;
      }
    w.members.resize(keep);
    if (w.initial.size() > keep) w.initial.resize(keep);
  }
  for (auto& b : bodies)
    for (auto& m : b.members) m = map[m];
  lists_valid = false;
}

// ---- walls taken away ----------------------------------------------------------------------------
long Scene::remove_wall(int wall, bool warn) {
  Impl& s = *impl_;
  s.check_not_running("remove_wall");
  if (wall < 0 || wall >= static_cast<int>(s.walls.size()))
    throw ConfigError(expected("remove_wall: wall id", "an existing wall", wall));
  WallState& w = s.walls[wall];
  if (w.removed) {
    if (s.replaying()) return 0;  // a restart passes again through the removal; it is in the checkpoint
    throw ConfigError("remove_wall: wall '" + w.def.name + "' has been removed already");
  }
  long others = 0;
  for (std::size_t k = 0; k < s.walls.size(); ++k) others += int(k) != wall && !s.walls[k].removed;
  if (others == 0) throw ConfigError("remove_wall: wall '" + w.def.name + "' is the scene's last wall; a scene needs one");
  // What rests on it: fluid within 1.5 l0 of its first layer.
  long touching = 0;
  {
    std::vector<std::uint8_t> query(s.p.size(), 0), target(s.p.size(), 0);
    for (std::size_t i = 0; i < s.p.size(); ++i) query[i] = s.p.kind[i] == ParticleKind::fluid;
    for (auto m : w.members) target[m] = s.p.kind[m] == ParticleKind::wall;
    mps::NeighbourList close;
    close.build(s.p.position, query, target, 1.5 * s.def.spacing, s.domain);
    for (std::size_t i = 0; i < s.p.size(); ++i) touching += query[i] && !close.of(i).empty();
  }
  if (touching > 0 && warn) {
    if (s.progress_line_open) std::fputc('\n', stderr);
    s.progress_line_open = false;
    std::fprintf(stderr, "warning: remove_wall '%s' at t = %.6g s: %ld fluid particles rest on it (within 1.5 l0) and lose "
                 "that support (say release = true when that is meant)\n", w.def.name.c_str(), s.clock.time, touching);
  }
  std::vector<std::uint8_t> mask(s.p.size(), 0);
  for (auto m : w.members) mask[m] = 1;
  w.members.clear();
  w.initial.clear();
  w.removed = true;
  s.erase_particles(mask);
  if (s.initialized) s.compute_bounds();
  s.lists_hidden = false;
  return touching;
}

bool Scene::wall_removed(int wall) const {
  if (wall < 0 || wall >= static_cast<int>(impl_->walls.size()))
    throw ConfigError(expected("wall id", "an existing wall", wall));
  return impl_->walls[wall].removed;
}

// ---- probes --------------------------------------------------------------------------------------
long Scene::unfilled(std::span<const Vec3> points, double radius) const {
  const Impl& s = *impl_;
  if (!(std::isfinite(radius) && radius > 0)) throw ConfigError(expected("unfilled: radius", "> 0 (m)", radius));
  std::vector<Vec3> all;
  for (std::size_t i = 0; i < s.p.size(); ++i)
    if (s.p.kind[i] == ParticleKind::fluid) all.push_back(s.p.position[i]);
  const std::size_t n0 = all.size();
  for (Vec3 x : points) {
    if (!x.allFinite()) throw ConfigError("unfilled: a point is not finite");
    if (s.def.dim == 2) x.z() = 0;
    all.push_back(x);
  }
  std::vector<std::uint8_t> query(all.size(), 0), target(all.size(), 0);
  for (std::size_t i = 0; i < n0; ++i) target[i] = 1;
  for (std::size_t q = n0; q < all.size(); ++q) query[q] = 1;
  mps::NeighbourList close;
  close.build(all, query, target, radius, s.domain);
  long empty = 0;
  for (std::size_t q = n0; q < all.size(); ++q) {
    bool hit = false;
    for (auto j : close.of(q))
      if (s.domain.delta(all[q], all[j]).norm() < radius) { hit = true; break; }
    empty += !hit;
  }
  return empty;
}

double Scene::fill_level(const Vec3& where, double radius, double gap) const {
  const Impl& s = *impl_;
  if (!(std::isfinite(radius) && radius > 0)) throw ConfigError(expected("fill_level: radius", "> 0 (m)", radius));
  if (!(std::isfinite(gap) && gap > 0)) throw ConfigError(expected("fill_level: gap", "> 0 (m)", gap));
  const int up = s.def.dim - 1;
  std::vector<double> z;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (s.p.kind[i] != ParticleKind::fluid) continue;
    Vec3 d = s.domain.delta(where, s.p.position[i]);
    d[up] = 0;
    if (s.def.dim == 2) d.z() = 0;
    if (d.norm() <= radius) z.push_back(s.p.position[i][up]);
  }
  if (z.empty()) return NAN;
  std::sort(z.begin(), z.end());
  std::size_t k = 0;
  while (k + 1 < z.size() && z[k + 1] - z[k] <= gap) ++k;
  return z[k] + 0.5 * s.def.spacing;
}

double Scene::fluid_volume() const { return double(impl_->fluid_count) * std::pow(impl_->def.spacing, impl_->def.dim); }

}  // namespace scc
