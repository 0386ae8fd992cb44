// Walls: scene:walls, scene:solid_wall, scene:rebars (boundary particles sampled from scc.geometry
// on the scene's lattice), scene:moving_wall, and the wall handle they return: a userdata
// "scc.wall" with the read-only fields name, id and particles (the number of boundary particles).
// Functions that take a wall accept the handle, the wall's name or its id, nothing else.
#include <array>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "lua_util.hpp"
#include "wrap_geometry.hpp"
#include "wrap_scene.hpp"

namespace scc::lua {
namespace {

constexpr const char* kWallMeta = "scc.wall";

struct WallHandle {
  std::string name;
  int id = -1;
  lua_Integer particles = 0;
};

WallHandle& check_wall(lua_State* L) { return check_udata<WallHandle>(L, 1, kWallMeta); }

int wall_index(lua_State* L) {
  const WallHandle& h = check_wall(L);
  const char* k = luaL_checkstring(L, 2);
  if (std::strcmp(k, "name") == 0) lua_pushstring(L, h.name.c_str());
  else if (std::strcmp(k, "id") == 0) lua_pushinteger(L, h.id);
  else if (std::strcmp(k, "particles") == 0) lua_pushinteger(L, h.particles);
  else lua_pushnil(L);
  return 1;
}

int wall_newindex(lua_State* L) { raise(L, "scc.wall", "a wall handle is read-only (fields name, id, particles)"); }

int wall_tostring(lua_State* L) {
  const WallHandle& h = check_wall(L);
  lua_pushfstring(L, "scc.wall(%s, %I particles)", h.name.c_str(), h.particles);
  return 1;
}

int wall_gc(lua_State* L) { return destroy_udata<WallHandle>(L, kWallMeta); }

// slip = "no_slip" | "free_slip" | { tau_sy = Pa, eta_s = Pa s/m } (Eq. 18, Murata and Suzuki)
void read_slip(lua_State* L, int opts, const char* fname, WallDef& wd) {
  int t = lua_getfield(L, opts, "slip");
  int v = lua_gettop(L);
  const char* expectation = "\"no_slip\", \"free_slip\" or a table {tau_sy = Pa, eta_s = Pa s/m}";
  if (t == LUA_TNIL) {
    wd.slip = WallSlip::no_slip;
  } else if (t == LUA_TSTRING) {
    const char* s = lua_tostring(L, v);
    if (std::strcmp(s, "no_slip") == 0) {
      wd.slip = WallSlip::no_slip;
    } else if (std::strcmp(s, "free_slip") == 0) {
      wd.slip = WallSlip::free_slip;
    } else {
      value_error(L, fname, "slip", expectation, v);
    }
  } else if (t == LUA_TTABLE) {
    char where[96];
    std::snprintf(where, sizeof where, "%s: slip", fname);
    check_def_table(L, v, where, {"tau_sy", "eta_s"});
    wd.slip = WallSlip::murata;
    wd.slip_yield = get_number(L, v, where, "tau_sy", 0, Range::at_least(0));
    wd.slip_viscosity = get_number(L, v, where, "eta_s", 0, Range::at_least(0));
  } else {
    value_error(L, fname, "slip", expectation, v);
  }
  lua_pop(L, 1);
}

// What the wall methods build (kept in a scratch userdata).
struct WallArgs {
  WallDef def;
  std::optional<geometry::Formwork> formwork;
  std::optional<geometry::Solid> solid;
  std::vector<geometry::Bar> bars;
  BoundaryParticles particles;
  std::string default_name;
};

void push_wall_handle(lua_State* L, const std::string& name, int id, std::size_t count) {
  push_udata(L, kWallMeta, WallHandle{name, id, static_cast<lua_Integer>(count)});
}

void read_wall_name(lua_State* L, int opts, const char* fname, SceneBox& box, WallArgs& a,
                    const char* stem) {
  a.default_name = stem;
  if (box.unnamed_walls > 0) a.default_name += std::to_string(box.unnamed_walls + 1);
  if (!has_field(L, opts, "name")) ++box.unnamed_walls;
  a.def.name = get_string(L, opts, fname, "name", a.default_name);
}

int add_wall(lua_State* L, SceneBox& box, WallArgs& a, const char* fname, int* wall_id = nullptr) {
  int id = protect(L, fname, [&] { return box.scene->add_wall(a.def, a.particles); });
  if (wall_id) *wall_id = id;
  push_wall_handle(L, a.def.name, id, a.particles.position.size());
  a = WallArgs{};  // free the particle arrays now, not when the collector gets to the scratch
  return 1;
}

// ---- walls -------------------------------------------------------------------------------------------
// The common start of the wall methods: the options (argument 3, nil = {}) checked against `keys`,
// and the scratch that holds what the method builds.
WallArgs& begin_wall(lua_State* L, SceneBox& box, const char* fname, std::initializer_list<const char*> keys) {
  check_idle(L, box, fname);
  opt_table(L, 3);
  check_def_table(L, 3, fname, keys);
  return scratch<WallArgs>(L);
}

// The options every wall has: name (default `stem`, numbered from the second unnamed wall) and
// slip; with `layers`, the number of boundary layers (1..6, default 3), returned.
int read_wall_options(lua_State* L, SceneBox& box, const char* fname, WallArgs& a, const char* stem, bool layers) {
  read_wall_name(L, 3, fname, box, a, stem);
  read_slip(L, 3, fname, a.def);
  return layers ? static_cast<int>(get_integer(L, 3, fname, "layers", 3, Range::closed(1, 6))) : 0;
}

// scene:walls(formwork_or_solid, {name =, slip =, layers =})
int scene_walls(lua_State* L) {
  const char* fname = "scene:walls";
  SceneBox& box = check_scene(L, fname);
  WallArgs& a = begin_wall(L, box, fname, {"name", "slip", "layers"});
  if (!is_formwork(L, 2) && !is_solid(L, 2))
    value_error(L, fname, "formwork", "a formwork or a solid (scc.geometry)", 2);
  a.formwork = check_formwork(L, 2, fname);
  const int layers = read_wall_options(L, box, fname, a, "walls", true);
  geometry::Lattice lat = lattice_of(box);
  a.particles = protect(L, fname, [&] { return geometry::sample_walls(*a.formwork, lat, layers); });
  return add_wall(L, box, a, fname);
}

// scene:solid_wall(solid, {name =, slip =, layers =, hidden_region = {min =, max =}, covered = {"-y", ...}})
int scene_solid_wall(lua_State* L) {
  const char* fname = "scene:solid_wall";
  SceneBox& box = check_scene(L, fname);
  WallArgs& a = begin_wall(L, box, fname, {"name", "slip", "layers", "hidden_region", "covered"});
  if (!is_solid(L, 2)) value_error(L, fname, "solid", "a solid (scc.geometry)", 2);
  a.solid = check_solid(L, 2, fname);
  const int layers = read_wall_options(L, box, fname, a, "solid", true);
  if (lua_getfield(L, 3, "hidden_region") != LUA_TNIL) {
    int h = lua_gettop(L);
    check_def_table(L, h, "scene:solid_wall: hidden_region", {"min", "max"});
    a.def.hidden_region.lo = need_vec3(L, h, "scene:solid_wall: hidden_region", "min");
    a.def.hidden_region.hi = need_vec3(L, h, "scene:solid_wall: hidden_region", "max");
  }
  lua_pop(L, 1);
  // covered = {"-y", "+y", ...}: faces of a box that other walls cover (not surfaces).
  std::array<bool, 6> covered{};
  if (lua_getfield(L, 3, "covered") != LUA_TNIL) {
    const int c = lua_gettop(L);
    if (!lua_istable(L, c)) value_error(L, fname, "covered", "a list of faces (\"-x\", \"+x\", \"-y\", \"+y\", \"-z\", \"+z\")", c);
    const lua_Integer n = luaL_len(L, c);
    for (lua_Integer k = 1; k <= n; ++k) {
      lua_geti(L, c, k);
      const char* f = lua_tostring(L, -1);
      const std::string face = f && lua_type(L, -1) == LUA_TSTRING ? f : "";
      const int axis = face.size() == 2 ? face[1] - 'x' : -1;
      if (axis < 0 || axis > 2 || (face[0] != '-' && face[0] != '+'))
        luaL_error(L, "%s: covered[%d]: expected \"-x\", \"+x\", \"-y\", \"+y\", \"-z\" or \"+z\", got %s", fname,
                   static_cast<int>(k), luaL_tolstring(L, -1, nullptr));
      covered[2 * axis + (face[0] == '+' ? 1 : 0)] = true;
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  geometry::Lattice lat = lattice_of(box);
  a.particles = protect(L, fname, [&] { return geometry::sample_solid(*a.solid, lat, layers, covered); });
  return add_wall(L, box, a, fname);
}

// scene:rebars(bars, {name =, slip =, restraint = {a =, b =, gamma_f =, reach =}})
int scene_rebars(lua_State* L) {
  const char* fname = "scene:rebars";
  SceneBox& box = check_scene(L, fname);
  WallArgs& a = begin_wall(L, box, fname, {"name", "slip", "restraint"});
  a.bars = check_bars(L, 2, fname);
  read_wall_options(L, box, fname, a, "rebars", false);
  a.def.surface_guard = false;  // a bar is one particle thick: no wall surface to measure from
  // The engine meets the fluid through the bars' geometry (axis and radius), not their particles'.
  for (const auto& b : a.bars) a.def.bars.push_back(RebarAxis{b.a, b.b, b.radius});
  {
    // Fluid touches a bar at R + l0/2 from its axis; its particles sit on rings of radius
    // R - l0/2 (l0 from the fluid) or, for R <= l0/2, on the axis (R + l0/2 from the fluid).
    const double l0 = box.scene->def().spacing;
    double contact = l0;
    for (const auto& b : a.bars) contact = std::min(contact, b.radius > l0 / 2 ? l0 : b.radius + l0 / 2);
    a.def.contact = contact;
  }
  auto& r = scratch<std::optional<RebarRestraintDef>>(L);
  if (lua_getfield(L, 3, "restraint") != LUA_TNIL) {
    int t = lua_gettop(L);
    const char* rname = "scene:rebars: restraint";
    check_def_table(L, t, rname, {"a", "b", "gamma_f", "reach"});
    r.emplace();
    double max_radius = 0;
    for (const auto& b : a.bars) {
      r->bars.push_back(RebarAxis{b.a, b.b, b.radius});
      max_radius = std::max(max_radius, b.radius);
    }
    r->law.a = get_number(L, t, rname, "a", r->law.a);
    r->law.b = get_number(L, t, rname, "b", r->law.b);
    r->law.gamma_f = get_number(L, t, rname, "gamma_f", r->law.gamma_f);
    r->reach = get_number(L, t, rname, "reach", max_radius + 2 * box.scene->def().spacing, Range::positive());
  }
  lua_pop(L, 1);
  geometry::Lattice lat = lattice_of(box);
  a.particles = protect(L, fname, [&] { return geometry::sample_bars(a.bars, lat); });
  int wall = -1;
  int n = add_wall(L, box, a, fname, &wall);
  if (r) {
    r->wall = wall;  // the bars' wall: taking it away ends the restraint
    protect(L, fname, [&] { box.scene->add_rebar_restraint(*r); });
  }
  return n;
}

// scene:moving_wall(wall, function(t) return dx, dy, dz end)
// scene:moving_wall(wall, { displacement = fn } | { velocity = fn })
int scene_moving_wall(lua_State* L) {
  const char* fname = "scene:moving_wall";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  int wall = wall_arg(L, box, 2, fname);
  bool velocity = false;
  if (lua_isfunction(L, 3)) {
    lua_pushvalue(L, 3);
  } else if (lua_istable(L, 3)) {
    check_def_table(L, 3, fname, {"displacement", "velocity"});
    bool has_d = has_field(L, 3, "displacement"), has_v = has_field(L, 3, "velocity");
    if (has_d == has_v) raise(L, fname, "motion: expected exactly one of displacement = function(t) or velocity = function(t)");
    velocity = has_v;
    lua_getfield(L, 3, velocity ? "velocity" : "displacement");
    if (!lua_isfunction(L, -1))
      type_error(L, fname, velocity ? "velocity" : "displacement", "a function(t)", -1);
  } else {
    type_error(L, fname, "motion", "a function(t) or a table {displacement = fn} / {velocity = fn}", 3);
  }
  int ref = luaL_ref(L, LUA_REGISTRYINDEX);
  box.refs.push_back(ref);
  SceneBox* bp = &box;
  protect(L, fname, [&] {
    WallMotion motion;
    if (!velocity) {
      motion = [bp, ref](double t) { return call_vector_fn(bp, ref, t, "moving_wall displacement"); };
    } else {
      // Displacement from the velocity by the trapezoidal rule over the times the engine asks for.
      struct Integral {
        double t = 0;
        Vec3 d = Vec3::Zero(), v = Vec3::Zero();
        bool started = false;
      };
      auto state = std::make_shared<Integral>();
      motion = [bp, ref, state](double t) {
        Integral& s = *state;
        if (!s.started || t < s.t) {
          s = Integral{};
          s.v = call_vector_fn(bp, ref, 0.0, "moving_wall velocity");
          s.started = true;
        }
        if (t > s.t) {
          Vec3 v = call_vector_fn(bp, ref, t, "moving_wall velocity");
          s.d += 0.5 * (s.v + v) * (t - s.t);
          s.v = v;
          s.t = t;
        }
        return s.d;
      };
    }
    box.scene->set_wall_motion(wall, std::move(motion));
  });
  return 0;
}

const luaL_Reg kWallMetamethods[] = {
    {"__index", wall_index},
    {"__newindex", wall_newindex},
    {"__tostring", wall_tostring},
    {"__gc", wall_gc},
    {nullptr, nullptr},
};

const luaL_Reg kWallMethods[] = {
    {"walls", scene_walls},
    {"solid_wall", scene_solid_wall},
    {"rebars", scene_rebars},
    {"moving_wall", scene_moving_wall},
    {nullptr, nullptr},
};

}  // namespace

// Calls the function in registry slot `ref` with t on box's thread; returns its 2 or 3 numbers.
Vec3 call_vector_fn(SceneBox* box, int ref, double t, const char* what) {
  lua_State* L = box->L;
  if (!L) throw Error(std::string(what) + ": called outside a scene method");
  if (!lua_checkstack(L, 6)) throw Error(std::string(what) + ": Lua stack overflow");
  int top = lua_gettop(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
  lua_pushnumber(L, t);
  if (lua_pcall(L, 1, 3, 0) != LUA_OK) {
    std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error object is not a string";
    lua_settop(L, top);
    throw CallbackError(msg);
  }
  Vec3 v(0, 0, 0);
  int need = box->scene->def().dim;
  for (int k = 0; k < 3; ++k) {
    int i = top + 1 + k;
    if (lua_type(L, i) == LUA_TNUMBER) {
      v[k] = lua_tonumber(L, i);
    } else if (k < need || !lua_isnil(L, i)) {
      std::string got = luaL_typename(L, i);
      lua_settop(L, top);
      throw CallbackError(std::string(what) + ": expected the function to return " +
                          std::to_string(need) + " numbers (x, y" + (need == 3 ? ", z" : "") +
                          "), got " + got + " as value " + std::to_string(k + 1));
    }
  }
  lua_settop(L, top);
  if (!v.allFinite()) throw CallbackError(std::string(what) + ": the function returned a non-finite value");
  return v;
}

int wall_arg(lua_State* L, SceneBox& box, int idx, const char* fname) {
  idx = lua_absindex(L, idx);
  if (lua_isinteger(L, idx)) return static_cast<int>(lua_tointeger(L, idx));
  const char* name = handle_name<WallHandle>(L, idx, kWallMeta);
  if (!name) type_error(L, fname, "wall", "a wall (from scene:walls / solid_wall / rebars) or its name", idx);
  return id_of(L, fname, "wall", name, "a wall defined with scene:walls, solid_wall or rebars",
               [&](const char* n) { return box.scene->wall_id(n); });
}

void add_wall_methods(lua_State* L) { add_methods(L, kWallMethods, kWallMeta, kWallMetamethods); }

}  // namespace scc::lua
