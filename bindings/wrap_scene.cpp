// scc.scene{...}: the scene userdata, its set-up (origin, periodic axes), the fluid (fill,
// add_particles, lattice_points) and rigid bodies. The other methods live in one file per Lua type
// (see wrap_scene.hpp); register_scene puts them all into the scene's method table.
#include "wrap_scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "lua_util.hpp"
#include "wrap_geometry.hpp"

namespace scc::lua {

RunSettings& run_settings() {
  static RunSettings s;
  return s;
}

void value_error(lua_State* L, const char* fname, const char* key, const char* expectation, int idx) {
  char got[96];
  int t = lua_type(L, idx);
  if (t == LUA_TSTRING) std::snprintf(got, sizeof got, "\"%.60s\"", lua_tostring(L, idx));
  else if (t == LUA_TNUMBER) std::snprintf(got, sizeof got, "%.6g", lua_tonumber(L, idx));
  else std::snprintf(got, sizeof got, "%s", luaL_typename(L, idx));
  field_error(L, fname, key, expectation, got);
}

SceneBox& check_scene(lua_State* L, const char* fname) {
  auto* box = static_cast<SceneBox*>(luaL_testudata(L, 1, kSceneMeta));
  if (!box) {
    char got[64];
    std::snprintf(got, sizeof got, "%s (call it as scene:method(...))", luaL_typename(L, 1));
    field_error(L, fname, "self", "a scene", got);
  }
  if (!box->scene) raise(L, fname, "the scene has been closed");
  box->L = L;
  return *box;
}

void check_idle(lua_State* L, const SceneBox& box, const char* fname) {
  if (box.busy) raise(L, fname, "not allowed while the scene is running (inside a callback of scene:run)");
}

geometry::Lattice lattice_of(const SceneBox& box) {
  geometry::Lattice lat;
  lat.dim = box.scene->def().dim;
  lat.spacing = box.scene->def().spacing;
  lat.origin = box.origin;
  return lat;
}

// Argument idx as a definition table: nil/none becomes an empty table in that slot.
void opt_table(lua_State* L, int idx) {
  if (lua_isnoneornil(L, idx)) {
    lua_settop(L, idx > lua_gettop(L) ? idx : lua_gettop(L));
    lua_newtable(L);
    lua_replace(L, idx);
  }
}

// Keys of scc.scene{} that are not SceneDef parameters; read by l_scene.
const LuaKey kSceneLuaKeys[2] = {
    {"origin", "vector", "{0, 0, 0}", "m", "lattice origin of walls and fills: points at origin + (i + 1/2) l0"},
    {"periodic", "table", "none", "m",
     "{ x = {lo, hi}, y = ..., z = ... }: periodic axes and their bounds (longer than 3 re_laplacian l0)"},
};

// Positions at stack index idx: {{x,y,z}, ...} or the flat {x1,y1,z1, x2,...}, into pts.
void read_positions(lua_State* L, int idx, const char* fname, SceneBox& box, std::vector<Vec3>& pts) {
  if (!lua_istable(L, idx)) type_error(L, fname, "positions", "a table of positions", idx);
  int dim = dim_of(box);
  lua_Integer n = luaL_len(L, idx);
  if (n <= 0) return;
  lua_geti(L, idx, 1);
  bool flat = lua_type(L, -1) == LUA_TNUMBER;
  lua_pop(L, 1);
  if (flat) {
    if (n % dim != 0) {
      char got[96];
      std::snprintf(got, sizeof got, "%lld numbers", static_cast<long long>(n));
      field_error(L, fname, "positions", dim == 3 ? "a flat array of 3 n numbers" : "a flat array of 2 n numbers",
                  got);
    }
    pts.resize(static_cast<std::size_t>(n / dim), Vec3::Zero());
    for (lua_Integer i = 0; i < n; ++i) {
      lua_geti(L, idx, i + 1);
      if (lua_type(L, -1) != LUA_TNUMBER) {
        char key[64];
        std::snprintf(key, sizeof key, "positions[%lld]", static_cast<long long>(i + 1));
        type_error(L, fname, key, "a number", -1);
      }
      pts[static_cast<std::size_t>(i / dim)][static_cast<int>(i % dim)] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
  } else {
    pts.reserve(static_cast<std::size_t>(n));
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_geti(L, idx, i);
      char key[64];
      std::snprintf(key, sizeof key, "positions[%lld]", static_cast<long long>(i));
      pts.push_back(to_vec3(L, -1, fname, key));
      lua_pop(L, 1);
    }
  }
}

namespace {

// periodic = { x = {lo, hi}, y = {lo, hi}, z = {lo, hi} }
void read_periodic(lua_State* L, int idx, const char* fname, SceneDef& d) {
  if (lua_getfield(L, idx, "periodic") != LUA_TNIL) {
    int p = lua_gettop(L);
    check_def_table(L, p, "scc.scene: periodic", {"x", "y", "z"});
    const char* axes[3] = {"x", "y", "z"};
    const char* keys[3] = {"periodic.x", "periodic.y", "periodic.z"};
    for (int k = 0; k < 3; ++k) {
      if (lua_getfield(L, p, axes[k]) != LUA_TNIL) {
        int c = 0;
        Vec3 b = to_vec3(L, -1, fname, keys[k], &c);
        if (c != 2) field_error(L, fname, keys[k], "a table {lo, hi}", "3 numbers");
        d.periodic[k] = true;
        d.periodic_lo[k] = b[0];
        d.periodic_hi[k] = b[1];
      }
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
}

// The --scene key=value options over the script's table at idx: a copy of it with them set
// (numbers and true/false converted, as --set does), so that they are checked like the script's.
void apply_scene_overrides(lua_State* L, int idx) {
  const auto& over = run_settings().scene;
  if (over.empty()) return;
  lua_newtable(L);
  const int copy = lua_gettop(L);
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    lua_pushvalue(L, -2);
    lua_insert(L, -2);
    lua_settable(L, copy);
  }
  for (const auto& [key, text] : over) {
    char* end = nullptr;
    const long long iv = std::strtoll(text.c_str(), &end, 10);
    const bool integer = !text.empty() && *end == '\0';
    const double v = std::strtod(text.c_str(), &end);
    if (integer) lua_pushinteger(L, iv);
    else if (!text.empty() && *end == '\0') lua_pushnumber(L, v);
    else if (text == "true" || text == "false") lua_pushboolean(L, text == "true");
    else lua_pushstring(L, text.c_str());
    lua_setfield(L, copy, key.c_str());
  }
  lua_replace(L, idx);
}

// ---- scc.scene{...} --------------------------------------------------------------------------------
int l_scene(lua_State* L) {
  const char* fname = "scc.scene";
  opt_table(L, 1);
  apply_scene_overrides(L, 1);
  SceneDef& d = scratch<SceneDef>(L);
  read_parameters(L, 1, fname, d);
  if (d.dim == 2 && !has_field(L, 1, "gravity")) d.gravity = Vec3(0, -9.81, 0);
  if (run_settings().threads > 0) d.threads = run_settings().threads;
  Vec3 origin = get_vec3(L, 1, fname, "origin", Vec3::Zero());
  read_periodic(L, 1, fname, d);
  auto* box = static_cast<SceneBox*>(lua_newuserdatauv(L, sizeof(SceneBox), 0));
  new (box) SceneBox();
  luaL_setmetatable(L, kSceneMeta);
  box->origin = origin;
  box->scene = protect(L, fname, [&] { return std::make_unique<Scene>(d); });  // checks the ranges
  return 1;
}

int scene_gc(lua_State* L) {
  auto* box = static_cast<SceneBox*>(luaL_checkudata(L, 1, kSceneMeta));
  for (int r : box->refs) luaL_unref(L, LUA_REGISTRYINDEX, r);
  box->~SceneBox();
  return 0;
}

int scene_tostring(lua_State* L) {
  auto* box = static_cast<SceneBox*>(luaL_checkudata(L, 1, kSceneMeta));
  if (!box->scene) {
    lua_pushliteral(L, "scc.scene(closed)");
    return 1;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "scc.scene(dim=%d, particles=%zu, t=%g)", box->scene->def().dim,
                box->scene->particles().size(), box->scene->time());
  lua_pushstring(L, buf);
  return 1;
}

// ---- fluid -------------------------------------------------------------------------------------------
struct FillArgs {
  std::optional<geometry::Solid> region;
  std::optional<geometry::Formwork> formwork;
  std::vector<geometry::Solid> exclude;
  std::vector<geometry::Bar> bars;
  std::vector<Vec3> points;
  double requested = 0, filled = 0;  // m^3 (geometry::FillResult)
};

// "scene:fill: 700 particles of 20 mm: 5.600 L filled, 5.498 L requested (+1.9 %)"; in 2D the
// area (the 1 m slab's volume) in cm^2.
std::string fill_line(const char* fname, std::size_t n, const geometry::Lattice& lat, double requested,
                      double filled) {
  const bool plane = lat.dim == 2;
  const double unit = plane ? 1e4 : 1e3;  // m^2 -> cm^2, m^3 -> L
  const char* name = plane ? "cm^2" : "L";
  const int digits = plane ? 1 : 3;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %zu particles of %.4g mm: %.*f %s filled, %.*f %s requested (%+.1f %%)\n", fname,
                n, lat.spacing * 1e3, digits, filled * unit, name, digits, requested * unit, name,
                requested > 0 ? 100 * (filled / requested - 1) : 0.0);
  return buf;
}

// The lattice points of a fill: region at index 2, options at oi (formwork, exclude, bars; and
// velocity when `add`). Adds them as fluid of the material at index 3 when `add`, else returns
// them as a flat array {x1, y1, (z1,) x2, ...}.
int fill_points(lua_State* L, const char* fname, bool add) {
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  const int oi = add ? 4 : 3;
  opt_table(L, oi);
  if (add) check_def_table(L, oi, fname, {"formwork", "velocity", "exclude", "bars"});
  else check_def_table(L, oi, fname, {"formwork", "exclude", "bars"});
  FillArgs& a = scratch<FillArgs>(L);
  if (!is_solid(L, 2)) type_error(L, fname, "region", "a solid (scc.geometry)", 2);
  a.region = check_solid(L, 2, fname);
  int material = add ? material_arg(L, box, 3, fname) : -1;
  Vec3 velocity = add ? get_vec3(L, oi, fname, "velocity", Vec3::Zero()) : Vec3::Zero();
  if (lua_getfield(L, oi, "formwork") != LUA_TNIL) {
    int f = lua_gettop(L);
    if (!is_formwork(L, f) && !is_solid(L, f))
      type_error(L, fname, "formwork", "a formwork or a solid (scc.geometry)", f);
    a.formwork = check_formwork(L, f, fname);
  }
  lua_pop(L, 1);
  if (lua_getfield(L, oi, "exclude") != LUA_TNIL) {
    int e = lua_gettop(L);
    if (is_solid(L, e)) {
      a.exclude.push_back(check_solid(L, e, fname));
    } else {
      if (!lua_istable(L, e)) type_error(L, fname, "exclude", "a solid or a list of solids", e);
      lua_Integer n = luaL_len(L, e);
      for (lua_Integer i = 1; i <= n; ++i) {
        lua_geti(L, e, i);
        if (!is_solid(L, -1)) type_error(L, fname, "exclude", "a list of solids (scc.geometry)", -1);
        a.exclude.push_back(check_solid(L, lua_gettop(L), fname));
        lua_pop(L, 1);
      }
    }
  }
  lua_pop(L, 1);
  if (lua_getfield(L, oi, "bars") != LUA_TNIL) a.bars = check_bars(L, lua_gettop(L), fname);
  lua_pop(L, 1);
  geometry::Lattice lat = lattice_of(box);
  protect(L, fname, [&] {
    if (!a.formwork) a.formwork = geometry::Formwork{{*a.region}, {}, {}};
    geometry::FillResult r = geometry::fill_region(*a.region, *a.formwork, lat, a.exclude, a.bars);
    a.points = std::move(r.points);
    a.requested = r.requested;
    a.filled = r.filled;
    if (a.points.empty()) {
      const Aabb b = a.region->bounds();
      const Vec3 size = b.hi - b.lo;
      throw ConfigError("no lattice point of spacing " + format_number(lat.spacing) + " m lies in the region " +
                        a.region->describe() + " (size " + format_vec(size) +
                        " m) inside the formwork; lengths are in metres");
    }
    if (add) box.scene->add_fluid(material, a.points, velocity);
  });
  if (add) {
    std::fputs(fill_line(fname, a.points.size(), lat, a.requested, a.filled).c_str(), stdout);
    std::fflush(stdout);
    lua_pushinteger(L, static_cast<lua_Integer>(a.points.size()));
  } else {
    const int dim = dim_of(box);
    lua_createtable(L, static_cast<int>(a.points.size()) * dim, 0);
    lua_Integer k = 0;
    for (const auto& x : a.points)
      for (int c = 0; c < dim; ++c) {
        lua_pushnumber(L, x[c]);
        lua_rawseti(L, -2, ++k);
      }
  }
  int results = 1;
  if (!add) {  // the volumes, for the caller that fills the points (concrete.place) to report
    lua_createtable(L, 0, 3);
    lua_pushnumber(L, a.requested);
    lua_setfield(L, -2, "requested");
    lua_pushnumber(L, a.filled);
    lua_setfield(L, -2, "filled");
    lua_pushinteger(L, static_cast<lua_Integer>(a.points.size()));
    lua_setfield(L, -2, "count");
    results = 2;
  }
  a = FillArgs{};
  return results;
}

// scene:fill(region, material, {formwork =, velocity =, exclude =, bars =}) -> count
int scene_fill(lua_State* L) { return fill_points(L, "scene:fill", true); }
// scene:lattice_points(region, {formwork =, exclude =, bars =}) -> {x1, y1, (z1,) x2, ...}: the
// points scene:fill would fill, not added (to split them between mortar and CA particles in Lua).
int scene_lattice_points(lua_State* L) { return fill_points(L, "scene:lattice_points", false); }

// The arguments of scene:add_particles and scene:add_body, (material, positions, {velocity =});
// `add(material, points, velocity)` adds them and returns the integer the method returns.
template <class Add>
int add_points(lua_State* L, const char* fname, Add&& add) {
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  int material = material_arg(L, box, 2, fname);
  if (!lua_istable(L, 3)) type_error(L, fname, "positions", "a table of positions", 3);
  opt_table(L, 4);
  check_def_table(L, 4, fname, {"velocity"});
  Vec3 velocity = get_vec3(L, 4, fname, "velocity", Vec3::Zero());
  auto& pts = scratch<std::vector<Vec3>>(L);
  read_positions(L, 3, fname, box, pts);
  const lua_Integer result = protect(L, fname, [&] { return add(*box.scene, material, pts, velocity); });
  pts = std::vector<Vec3>{};
  lua_pushinteger(L, result);
  return 1;
}

// scene:add_particles(material, {{x,y,z}, ...} or {x1,y1,z1, x2,...}, {velocity =}) -> count
int scene_add_particles(lua_State* L) {
  return add_points(L, "scene:add_particles", [](Scene& s, int m, const std::vector<Vec3>& pts, const Vec3& v) {
    s.add_fluid(m, pts, v);
    return static_cast<lua_Integer>(pts.size());
  });
}

// scene:add_body(material, positions, {velocity =}) -> body number (1, 2, ...): the particles move
// as one rigid cluster (a coarse-aggregate particle; PMS, engine/src/sim/bodies.cpp).
int scene_add_body(lua_State* L) {
  return add_points(L, "scene:add_body", [](Scene& s, int m, const std::vector<Vec3>& pts, const Vec3& v) {
    return static_cast<lua_Integer>(s.add_body(m, pts, v)) + 1;
  });
}

// scene:body(k) -> {centre =, velocity =, angular_velocity =}; scene:bodies() -> count
int scene_body(lua_State* L) {
  const char* fname = "scene:body";
  SceneBox& box = check_scene(L, fname);
  const lua_Integer k = luaL_checkinteger(L, 2);
  const long count = box.scene->body_count();
  if (k < 1 || k > count) {
    char want[64], got[32];
    if (count > 0) std::snprintf(want, sizeof want, "a body number in [1, %ld]", count);
    else std::snprintf(want, sizeof want, "a body number (the scene has none)");
    std::snprintf(got, sizeof got, "%lld", static_cast<long long>(k));
    field_error(L, fname, "body", want, got);
  }
  const int dim = dim_of(box);
  Vec3 c, v, w;
  protect(L, fname, [&] {
    c = box.scene->body_centre(static_cast<int>(k - 1));
    v = box.scene->body_velocity(static_cast<int>(k - 1));
    w = box.scene->body_angular_velocity(static_cast<int>(k - 1));
  });
  lua_createtable(L, 0, 3);
  push_vec3(L, c, dim);
  lua_setfield(L, -2, "centre");
  push_vec3(L, v, dim);
  lua_setfield(L, -2, "velocity");
  push_vec3(L, w, 3);
  lua_setfield(L, -2, "angular_velocity");
  return 1;
}

int scene_bodies(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:bodies");
  lua_pushinteger(L, box.scene->body_count());
  return 1;
}

int scene_close(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:close");
  check_idle(L, box, "scene:close");
  box.scene.reset();
  return 0;
}

const luaL_Reg kSceneMethods[] = {
    {"fill", scene_fill},
    {"add_particles", scene_add_particles},
    {"add_body", scene_add_body},
    {"lattice_points", scene_lattice_points},
    {"body", scene_body},
    {"bodies", scene_bodies},
    {"close", scene_close},
    {nullptr, nullptr},
};

const luaL_Reg kSceneMetamethods[] = {
    {"__gc", scene_gc},
    {"__tostring", scene_tostring},
    {nullptr, nullptr},
};

}  // namespace

void register_scene(lua_State* L) {
  if (luaL_newmetatable(L, kSceneMeta)) {
    luaL_setfuncs(L, kSceneMetamethods, 0);
    luaL_newlib(L, kSceneMethods);
    add_material_methods(L);
    add_wall_methods(L);
    add_run_methods(L);
    add_field_methods(L);
    add_casting_methods(L);
    lua_setfield(L, -2, "__index");
  }
  lua_pop(L, 1);
  lua_pushcfunction(L, l_scene);
  lua_setfield(L, -2, "scene");
  lua_pushcfunction(L, l_parameters);
  lua_setfield(L, -2, "parameters");
}

}  // namespace scc::lua
