// scc.scene and its methods: Lua definition tables read into SceneDef / MaterialDef / WallDef /
// RunDef, then one engine call each; probes return plain Lua values and tables.
//
// Long jumps: Lua errors here are C long jumps. Every C++ value a method builds (definition
// structs, geometry handles, particle arrays) lives in a "scratch" userdata on the Lua stack whose
// __gc destroys it, so a Lua error raised while reading a table skips no destructor. Engine calls
// run inside protect() (lua_util.hpp), which turns a C++ exception into a Lua error after its
// catch block. Lua callbacks called by the engine (wall motion, on_step, probe columns) go through
// lua_pcall and come back as scc::Error exceptions, so they unwind through the engine normally.
#include "wrap_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "lua_util.hpp"
#include "scc/core/error.hpp"
#include "scc/geometry/formwork.hpp"
#include "scc/io/run_writer.hpp"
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

namespace {

constexpr const char* kSceneMeta = "scc.scene";
constexpr const char* kMaterialMeta = "scc.material";
constexpr const char* kWallMeta = "scc.wall";

// An error from a Lua callback run by the engine: the Lua message as it is.
struct CallbackError : Error {
  using Error::Error;
};

// ---- the scene userdata ----------------------------------------------------------------------------
struct SceneBox {
  std::unique_ptr<Scene> scene;
  Vec3 origin{0, 0, 0};       // lattice origin for walls and fills
  lua_State* L = nullptr;     // thread of the method now running (Lua callbacks run on it)
  std::vector<int> refs;      // registry references of wall-motion functions
  bool busy = false;          // inside step/run: callbacks may only read
  int unnamed_walls = 0;
};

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

int dim_of(const SceneBox& box) { return box.scene->def().dim; }

// Argument idx as a definition table: nil/none becomes an empty table in that slot.
void opt_table(lua_State* L, int idx) {
  if (lua_isnoneornil(L, idx)) {
    lua_settop(L, idx > lua_gettop(L) ? idx : lua_gettop(L));
    lua_newtable(L);
    lua_replace(L, idx);
  }
}

// A material given as its name or as the handle scene:material returned -> material id.
int material_arg(lua_State* L, SceneBox& box, int idx, const char* fname) {
  idx = lua_absindex(L, idx);
  const char* name = nullptr;
  if (lua_type(L, idx) == LUA_TSTRING) {
    name = lua_tostring(L, idx);
  } else if (luaL_testudata(L, idx, kMaterialMeta) || lua_istable(L, idx)) {
    if (lua_getfield(L, idx, "name") == LUA_TSTRING) name = lua_tostring(L, -1);
    lua_pop(L, 1);  // the string stays alive: it is held by the table
  }
  if (!name) type_error(L, fname, "material", "a material (from scene:material) or its name", idx);
  int id = protect(L, fname, [&] { return box.scene->material_id(name); });
  if (id < 0) {
    char got[160];
    std::snprintf(got, sizeof got, "'%s'", name);
    field_error(L, fname, "material", "a material defined with scene:material", got);
  }
  return id;
}

// A wall given as its name, its handle or its id -> wall id.
int wall_arg(lua_State* L, SceneBox& box, int idx, const char* fname) {
  idx = lua_absindex(L, idx);
  if (lua_isinteger(L, idx)) return static_cast<int>(lua_tointeger(L, idx));
  const char* name = nullptr;
  if (lua_type(L, idx) == LUA_TSTRING) {
    name = lua_tostring(L, idx);
  } else if (lua_istable(L, idx)) {
    if (lua_getfield(L, idx, "name") == LUA_TSTRING) name = lua_tostring(L, -1);
    lua_pop(L, 1);
  }
  if (!name) type_error(L, fname, "wall", "a wall (from scene:walls / solid_wall / rebars) or its name", idx);
  int id = protect(L, fname, [&] { return box.scene->wall_id(name); });
  if (id < 0) {
    char got[160];
    std::snprintf(got, sizeof got, "'%s'", name);
    field_error(L, fname, "wall", "a wall defined with scene:walls, solid_wall or rebars", got);
  }
  return id;
}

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

void push_wall_handle(lua_State* L, const char* name, int id, std::size_t count) {
  lua_createtable(L, 0, 3);
  lua_pushstring(L, name);
  lua_setfield(L, -2, "name");
  lua_pushinteger(L, id);
  lua_setfield(L, -2, "id");
  lua_pushinteger(L, static_cast<lua_Integer>(count));
  lua_setfield(L, -2, "particles");
  luaL_setmetatable(L, kWallMeta);
}

void read_wall_name(lua_State* L, int opts, const char* fname, SceneBox& box, WallArgs& a,
                    const char* stem) {
  a.default_name = stem;
  if (box.unnamed_walls > 0) a.default_name += std::to_string(box.unnamed_walls + 1);
  if (!has_field(L, opts, "name")) ++box.unnamed_walls;
  a.def.name = get_string(L, opts, fname, "name", a.default_name);
}

int add_wall(lua_State* L, SceneBox& box, WallArgs& a, const char* fname) {
  int id = protect(L, fname, [&] { return box.scene->add_wall(a.def, a.particles); });
  push_wall_handle(L, a.def.name.c_str(), id, a.particles.position.size());
  a = WallArgs{};  // free the particle arrays now, not when the collector gets to the scratch
  return 1;
}

// ---- scc.scene{...} --------------------------------------------------------------------------------
int l_scene(lua_State* L) {
  const char* fname = "scc.scene";
  opt_table(L, 1);
  check_def_table(L, 1, fname,
                  {"dim", "spacing", "origin", "gravity", "re_density", "re_laplacian", "surface_beta",
                   "surface_count", "courant", "dt_max", "dt_min", "collision_distance",
                   "collision_restitution", "density_weight", "compressibility", "pressure_solver",
                   "viscosity_solver", "preconditioner", "tolerance", "solver_tolerance",
                   "max_iterations", "solver_max_iterations", "periodic", "body_force", "max_speed",
                   "threads", "incremental_pressure", "max_retries", "dt_growth", "neighbour_skin"});
  SceneDef& d = scratch<SceneDef>(L);
  d.dim = static_cast<int>(get_integer(L, 1, fname, "dim", d.dim, Range::closed(2, 3)));
  d.spacing = get_number(L, 1, fname, "spacing", d.spacing, Range::positive());
  if (d.dim == 2) d.gravity = Vec3(0, -9.81, 0);
  d.gravity = get_vec3(L, 1, fname, "gravity", d.gravity);
  d.re_density = get_number(L, 1, fname, "re_density", d.re_density);
  d.re_laplacian = get_number(L, 1, fname, "re_laplacian", d.re_laplacian);
  d.surface_beta = get_number(L, 1, fname, "surface_beta", d.surface_beta);
  d.surface_count = get_number(L, 1, fname, "surface_count", d.surface_count);
  d.courant = get_number(L, 1, fname, "courant", d.courant);
  d.dt_max = get_number(L, 1, fname, "dt_max", d.dt_max);
  d.dt_min = get_number(L, 1, fname, "dt_min", d.dt_min);
  d.neighbour_skin = get_number(L, 1, fname, "neighbour_skin", d.neighbour_skin);
  d.max_retries = static_cast<int>(get_integer(L, 1, fname, "max_retries", d.max_retries));
  d.dt_growth = get_number(L, 1, fname, "dt_growth", d.dt_growth);
  d.collision_distance = get_number(L, 1, fname, "collision_distance", d.collision_distance);
  d.collision_restitution = get_number(L, 1, fname, "collision_restitution", d.collision_restitution);
  d.density_weight = get_number(L, 1, fname, "density_weight", d.density_weight);
  d.compressibility = get_number(L, 1, fname, "compressibility", d.compressibility);
  d.pressure_solver = get_string(L, 1, fname, "pressure_solver", d.pressure_solver, {"cg", "cholmod"});
  d.viscosity_solver = get_string(L, 1, fname, "viscosity_solver", d.viscosity_solver, {"cg", "cholmod"});
  d.preconditioner = get_string(L, 1, fname, "preconditioner", d.preconditioner, {"jacobi", "ichol"});
  d.solver_tolerance = get_number(L, 1, fname, "solver_tolerance", d.solver_tolerance);
  d.solver_tolerance = get_number(L, 1, fname, "tolerance", d.solver_tolerance);
  d.solver_max_iterations =
      static_cast<int>(get_integer(L, 1, fname, "solver_max_iterations", d.solver_max_iterations));
  d.solver_max_iterations =
      static_cast<int>(get_integer(L, 1, fname, "max_iterations", d.solver_max_iterations));
  d.body_force = get_vec3(L, 1, fname, "body_force", d.body_force);
  d.max_speed = get_number(L, 1, fname, "max_speed", d.max_speed);
  d.incremental_pressure = get_bool(L, 1, fname, "incremental_pressure", d.incremental_pressure);
  d.threads = static_cast<int>(get_integer(L, 1, fname, "threads", d.threads, Range::at_least(0)));
  if (run_settings().threads > 0) d.threads = run_settings().threads;
  Vec3 origin = get_vec3(L, 1, fname, "origin", Vec3::Zero());
  // periodic = { x = {lo, hi}, y = {lo, hi}, z = {lo, hi} }
  if (lua_getfield(L, 1, "periodic") != LUA_TNIL) {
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

  auto* box = static_cast<SceneBox*>(lua_newuserdatauv(L, sizeof(SceneBox), 0));
  new (box) SceneBox();
  luaL_setmetatable(L, kSceneMeta);
  box->origin = origin;
  box->scene = protect(L, fname, [&] { return std::make_unique<Scene>(d); });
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

// ---- scene:material{...} ---------------------------------------------------------------------------
int scene_material(lua_State* L) {
  const char* fname = "scene:material";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  MaterialDef& m = scratch<MaterialDef>(L);
  read_material(L, 2, fname, m);
  int id = protect(L, fname, [&] { return box.scene->add_material(m); });
  lua_createtable(L, 0, 4);
  lua_pushstring(L, m.name.c_str());
  lua_setfield(L, -2, "name");
  lua_pushinteger(L, id);
  lua_setfield(L, -2, "id");
  lua_pushnumber(L, m.density);
  lua_setfield(L, -2, "density");
  auto& model = scratch<std::string>(L);
  model = rheology::name(m.law);
  lua_pushvalue(L, -2);  // the handle (the scratch string is now on top)
  lua_pushstring(L, model.c_str());
  lua_setfield(L, -2, "model");
  luaL_setmetatable(L, kMaterialMeta);
  return 1;
}

int material_tostring(lua_State* L) {
  lua_getfield(L, 1, "name");
  lua_getfield(L, 1, "model");
  lua_pushfstring(L, "scc.material(%s, %s)", luaL_optstring(L, -2, "?"), luaL_optstring(L, -1, "?"));
  return 1;
}

int wall_tostring(lua_State* L) {
  lua_getfield(L, 1, "name");
  lua_getfield(L, 1, "particles");
  lua_pushfstring(L, "scc.wall(%s, %d particles)", luaL_optstring(L, -2, "?"),
                  static_cast<int>(luaL_optinteger(L, -1, 0)));
  return 1;
}

// ---- walls -------------------------------------------------------------------------------------------
// scene:walls(formwork_or_solid, {name =, slip =, layers =})
int scene_walls(lua_State* L) {
  const char* fname = "scene:walls";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  opt_table(L, 3);
  check_def_table(L, 3, fname, {"name", "slip", "layers"});
  WallArgs& a = scratch<WallArgs>(L);
  if (!is_formwork(L, 2) && !is_solid(L, 2))
    value_error(L, fname, "formwork", "a formwork or a solid (scc.geometry)", 2);
  a.formwork = check_formwork(L, 2, fname);
  read_wall_name(L, 3, fname, box, a, "walls");
  read_slip(L, 3, fname, a.def);
  int layers = static_cast<int>(get_integer(L, 3, fname, "layers", 3, Range::closed(1, 6)));
  geometry::Lattice lat = lattice_of(box);
  a.particles = protect(L, fname, [&] { return geometry::sample_walls(*a.formwork, lat, layers); });
  return add_wall(L, box, a, fname);
}

// scene:solid_wall(solid, {name =, slip =, layers =, hidden_region = {min =, max =}})
int scene_solid_wall(lua_State* L) {
  const char* fname = "scene:solid_wall";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  opt_table(L, 3);
  check_def_table(L, 3, fname, {"name", "slip", "layers", "hidden_region"});
  WallArgs& a = scratch<WallArgs>(L);
  if (!is_solid(L, 2)) value_error(L, fname, "solid", "a solid (scc.geometry)", 2);
  a.solid = check_solid(L, 2, fname);
  read_wall_name(L, 3, fname, box, a, "solid");
  read_slip(L, 3, fname, a.def);
  int layers = static_cast<int>(get_integer(L, 3, fname, "layers", 3, Range::closed(1, 6)));
  if (lua_getfield(L, 3, "hidden_region") != LUA_TNIL) {
    int h = lua_gettop(L);
    check_def_table(L, h, "scene:solid_wall: hidden_region", {"min", "max"});
    a.def.hidden_region.lo = need_vec3(L, h, "scene:solid_wall: hidden_region", "min");
    a.def.hidden_region.hi = need_vec3(L, h, "scene:solid_wall: hidden_region", "max");
  }
  lua_pop(L, 1);
  geometry::Lattice lat = lattice_of(box);
  a.particles = protect(L, fname, [&] { return geometry::sample_solid(*a.solid, lat, layers); });
  return add_wall(L, box, a, fname);
}

// scene:rebars(bars, {name =, slip =, restraint = {a =, b =, gamma_f =, reach =}})
int scene_rebars(lua_State* L) {
  const char* fname = "scene:rebars";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  opt_table(L, 3);
  check_def_table(L, 3, fname, {"name", "slip", "restraint"});
  WallArgs& a = scratch<WallArgs>(L);
  a.bars = check_bars(L, 2, fname);
  read_wall_name(L, 3, fname, box, a, "rebars");
  read_slip(L, 3, fname, a.def);
  a.def.surface_guard = false;  // a bar is one particle thick: no wall surface to measure from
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
  int n = add_wall(L, box, a, fname);
  if (r) protect(L, fname, [&] { box.scene->add_rebar_restraint(*r); });
  return n;
}

// ---- moving walls ---------------------------------------------------------------------------------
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

// ---- fluid -------------------------------------------------------------------------------------------
struct FillArgs {
  std::optional<geometry::Solid> region;
  std::optional<geometry::Formwork> formwork;
  std::vector<geometry::Solid> exclude;
  std::vector<geometry::Bar> bars;
  std::vector<Vec3> points;
};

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
    a.points = geometry::fill(*a.region, *a.formwork, lat, a.exclude, a.bars);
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
  a = FillArgs{};
  return 1;
}

// scene:fill(region, material, {formwork =, velocity =, exclude =, bars =}) -> count
int scene_fill(lua_State* L) { return fill_points(L, "scene:fill", true); }
// scene:lattice_points(region, {formwork =, exclude =, bars =}) -> {x1, y1, (z1,) x2, ...}: the
// points scene:fill would fill, not added (to split them between mortar and CA particles in Lua).
int scene_lattice_points(lua_State* L) { return fill_points(L, "scene:lattice_points", false); }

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

// ---- stepping ------------------------------------------------------------------------------------------
void set_number(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}
void set_integer(lua_State* L, const char* key, lua_Integer v) {
  lua_pushinteger(L, v);
  lua_setfield(L, -2, key);
}

void push_step_report(lua_State* L, const StepReport& r) {
  lua_createtable(L, 0, 18);
  set_integer(L, "step", r.step);
  set_number(L, "time", r.time);
  set_number(L, "dt", r.dt);
  set_integer(L, "viscosity_iterations", r.viscosity_iterations);
  set_number(L, "viscosity_residual", r.viscosity_residual);
  set_integer(L, "pressure_iterations", r.pressure_iterations);
  set_number(L, "pressure_residual", r.pressure_residual);
  set_integer(L, "collisions", r.collisions);
  set_integer(L, "surface_particles", r.surface_particles);
  set_integer(L, "rejected", r.rejected);
  set_integer(L, "removed", r.removed);
  set_number(L, "max_speed", r.max_speed);
  set_number(L, "kinetic_energy", r.kinetic_energy);
  set_number(L, "t_neighbours", r.t_neighbours);
  set_number(L, "t_rheology", r.t_rheology);
  set_number(L, "t_viscosity", r.t_viscosity);
  set_number(L, "t_pressure", r.t_pressure);
  set_number(L, "t_other", r.t_other);
}

// Marks the scene busy for the lifetime of a step/run (also on the error path: destroyed by protect's
// unwinding, before the Lua error is raised).
struct BusyGuard {
  SceneBox& box;
  explicit BusyGuard(SceneBox& b) : box(b) { box.busy = true; }
  ~BusyGuard() { box.busy = false; }
};

int scene_step(lua_State* L) {
  const char* fname = "scene:step";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  auto& rep = scratch<StepReport>(L);
  protect(L, fname, [&] {
    BusyGuard guard(box);
    rep = box.scene->step();
  });
  push_step_report(L, rep);
  return 1;
}

int scene_initialize(lua_State* L) {
  const char* fname = "scene:initialize";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  protect(L, fname, [&] { box.scene->initialize(); });
  return 0;
}

struct RunArgs {
  RunDef def;
  std::string default_case;
  // Probe series: column names ("t" first), one vector per column.
  double probe_every = 0;
  double next_probe = 0;
  double last_probe = -HUGE_VAL;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> series;
  std::string csv_path;
  std::unique_ptr<io::CsvSeries> csv;
  RunReport report;
};

// Calls every probe column function (array table at `cols`) with the scene (stack index 1).
void sample_probes(lua_State* L, RunArgs& a, int cols, double t) {
  std::vector<double> row;
  row.reserve(a.columns.size());
  row.push_back(t);
  int top = lua_gettop(L);
  for (std::size_t c = 1; c < a.columns.size(); ++c) {
    lua_geti(L, cols, static_cast<lua_Integer>(c));
    lua_pushvalue(L, 1);
    if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
      std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error object is not a string";
      lua_settop(L, top);
      throw CallbackError("probe '" + a.columns[c] + "': " + msg);
    }
    double v = NAN;
    if (lua_type(L, -1) == LUA_TNUMBER) {
      v = lua_tonumber(L, -1);
    } else if (lua_type(L, -1) == LUA_TBOOLEAN) {
      v = lua_toboolean(L, -1) ? 1 : 0;
    } else if (!lua_isnil(L, -1)) {
      std::string got = luaL_typename(L, -1);
      lua_settop(L, top);
      throw CallbackError("probe '" + a.columns[c] + "': expected the function to return a number, got " + got);
    }
    lua_settop(L, top);
    row.push_back(v);
  }
  for (std::size_t c = 0; c < row.size(); ++c) a.series[c].push_back(row[c]);
  if (a.csv) a.csv->row(row);
  a.last_probe = t;
}

// probes = { every = s, csv = path, columns = { name = fn, ... } or { {"name", fn}, ... } }
// Leaves an array table of the column functions at the top of the stack; returns its index.
int read_probes(lua_State* L, int p, const char* fname, RunArgs& a) {
  const char* pname = "scene:run: probes";
  check_def_table(L, p, pname, {"every", "csv", "columns"});
  a.probe_every = need_number(L, p, pname, "every", Range::positive());
  a.csv_path = get_string(L, p, pname, "csv", a.csv_path);
  lua_newtable(L);
  int cols = lua_gettop(L);
  a.columns.assign(1, "t");
  if (lua_getfield(L, p, "columns") != LUA_TTABLE) type_error(L, pname, "columns", "a table of functions", -1);
  int c = lua_gettop(L);
  lua_Integer n = luaL_len(L, c);
  if (n > 0) {
    // { {"name", fn}, ... }: in the given order
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_geti(L, c, i);
      int e = lua_gettop(L);
      if (!lua_istable(L, e) || lua_geti(L, e, 1) != LUA_TSTRING || lua_geti(L, e, 2) != LUA_TFUNCTION)
        field_error(L, pname, "columns", "{name = function} or a list of {\"name\", function}",
                    "a list with a bad entry");
      a.columns.push_back(lua_tostring(L, e + 1));
      lua_rawseti(L, cols, static_cast<lua_Integer>(a.columns.size() - 1));
      lua_settop(L, e - 1);
    }
  } else {
    // { name = fn, ... }: columns sorted by name (a Lua table has no order)
    std::vector<std::string>& names = scratch<std::vector<std::string>>(L);
    lua_pushnil(L);
    while (lua_next(L, c) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING || !lua_isfunction(L, -1))
        field_error(L, pname, "columns", "{name = function} or a list of {\"name\", function}",
                    "a non-function entry");
      names.push_back(lua_tostring(L, -2));
      lua_pop(L, 1);
    }
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      lua_getfield(L, c, name.c_str());
      a.columns.push_back(name);
      lua_rawseti(L, cols, static_cast<lua_Integer>(a.columns.size() - 1));
    }
    lua_pop(L, 1);  // names
  }
  lua_pop(L, 1);  // columns
  a.series.assign(a.columns.size(), {});
  return cols;
}

void ensure_parent_dir(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

// scene:run{ t_end =, stop =, ..., on_step = fn, probes = {...} } -> result table
int scene_run(lua_State* L) {
  const char* fname = "scene:run";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  opt_table(L, 2);
  lua_settop(L, 2);
  check_def_table(L, 2, fname,
                  {"t_end", "stop", "rest_energy", "rest_min_time", "max_steps", "output", "every",
                   "output_every", "case_name", "parameters", "progress", "progress_every", "on_step",
                   "probes"});
  RunArgs& a = scratch<RunArgs>(L);  // index 3
  RunDef& d = a.def;
  const RunSettings& cli = run_settings();
  d.t_end = get_number(L, 2, fname, "t_end", d.t_end, Range::positive());
  d.stop = get_string(L, 2, fname, "stop", d.stop, {"time", "rest"});
  d.rest_energy = get_number(L, 2, fname, "rest_energy", d.rest_energy, Range::positive());
  d.rest_min_time = get_number(L, 2, fname, "rest_min_time", d.rest_min_time, Range::at_least(0));
  d.max_steps = get_integer(L, 2, fname, "max_steps", d.max_steps);
  if (cli.max_steps >= 0) d.max_steps = d.max_steps < 0 ? cli.max_steps : std::min(d.max_steps, cli.max_steps);
  d.output = get_string(L, 2, fname, "output", d.output);
  d.output_every = get_number(L, 2, fname, "output_every", d.output_every, Range::positive());
  d.output_every = get_number(L, 2, fname, "every", d.output_every, Range::positive());
  a.default_case = cli.case_name.empty() ? d.case_name : cli.case_name;
  d.case_name = get_string(L, 2, fname, "case_name", a.default_case);
  d.progress = get_bool(L, 2, fname, "progress", d.progress) && !cli.quiet;
  d.progress_every = get_number(L, 2, fname, "progress_every", d.progress_every, Range::positive());
  d.parameters = cli.parameters;
  if (lua_getfield(L, 2, "parameters") != LUA_TNIL) {
    int p = lua_gettop(L);
    if (!lua_istable(L, p)) type_error(L, fname, "parameters", "a table {name = value}", p);
    lua_pushnil(L);
    while (lua_next(L, p) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING) field_error(L, fname, "parameters", "string keys", luaL_typename(L, -2));
      luaL_tolstring(L, -1, nullptr);
      d.parameters.emplace_back(lua_tostring(L, -3), lua_tostring(L, -1));
      lua_pop(L, 2);
    }
  }
  lua_pop(L, 1);
  int on_step = 0;
  if (lua_getfield(L, 2, "on_step") != LUA_TNIL) {
    if (!lua_isfunction(L, -1)) type_error(L, fname, "on_step", "a function(info)", -1);
    on_step = lua_gettop(L);
  } else {
    lua_pop(L, 1);
  }
  int cols = 0;
  if (lua_getfield(L, 2, "probes") != LUA_TNIL) {
    int p = lua_gettop(L);
    if (!lua_istable(L, p)) type_error(L, fname, "probes", "a table {every =, csv =, columns =}", p);
    cols = read_probes(L, p, fname, a);
  } else {
    lua_pop(L, 1);
  }

  protect(L, fname, [&] {
    BusyGuard guard(box);
    if (!d.output.empty()) ensure_parent_dir(d.output);
    if (cols) {
      if (!a.csv_path.empty()) {
        ensure_parent_dir(a.csv_path);
        a.csv = std::make_unique<io::CsvSeries>(a.csv_path, a.columns);
      }
      double t0 = box.scene->time();
      sample_probes(L, a, cols, t0);
      a.next_probe = t0 + a.probe_every;
    }
    StepCallback cb = [&](const StepReport& r) {
      if (cols && r.time >= a.next_probe - 1e-9 * a.probe_every) {
        sample_probes(L, a, cols, r.time);
        box.L = L;
        while (a.next_probe <= r.time + 1e-9 * a.probe_every) a.next_probe += a.probe_every;
      }
      if (!on_step) return true;
      int top = lua_gettop(L);
      lua_pushvalue(L, on_step);
      push_step_report(L, r);
      if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
        std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error object is not a string";
        lua_settop(L, top);
        throw CallbackError("on_step: " + msg);
      }
      bool go = lua_isnil(L, -1) || lua_toboolean(L, -1);
      lua_settop(L, top);
      box.L = L;  // a scene method called from the callback (maybe in a coroutine) moved it
      return go;
    };
    a.report = box.scene->run(d, cb);
    if (cols && a.last_probe < box.scene->time()) sample_probes(L, a, cols, box.scene->time());
  });

  const RunReport& r = a.report;
  lua_createtable(L, 0, 16);
  set_integer(L, "steps", r.steps);
  set_number(L, "time", r.time);
  set_number(L, "wall_time", r.wall_time);
  lua_pushstring(L, r.stop_reason.c_str());
  lua_setfield(L, -2, "stop_reason");
  set_integer(L, "frames", r.frames);
  if (!r.output.empty()) {
    lua_pushstring(L, r.output.c_str());
    lua_setfield(L, -2, "output");
  }
  set_integer(L, "viscosity_iterations", r.viscosity_iterations);
  set_integer(L, "pressure_iterations", r.pressure_iterations);
  set_integer(L, "rejected", r.rejected);
  set_integer(L, "removed", r.removed);
  set_integer(L, "neighbour_builds", r.neighbour_builds);
  set_number(L, "t_neighbours", r.t_neighbours);
  set_number(L, "t_rheology", r.t_rheology);
  set_number(L, "t_viscosity", r.t_viscosity);
  set_number(L, "t_pressure", r.t_pressure);
  set_number(L, "t_other", r.t_other);
  if (cols) {
    lua_createtable(L, 0, static_cast<int>(a.columns.size()));
    for (std::size_t c = 0; c < a.columns.size(); ++c) {
      const std::vector<double>& s = a.series[c];
      lua_createtable(L, static_cast<int>(s.size()), 0);
      for (std::size_t i = 0; i < s.size(); ++i) {
        lua_pushnumber(L, s[i]);
        lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
      }
      lua_setfield(L, -2, a.columns[c].c_str());
    }
    lua_setfield(L, -2, "probes");
    if (!a.csv_path.empty()) {
      lua_pushstring(L, a.csv_path.c_str());
      lua_setfield(L, -2, "probes_csv");
    }
  }
  a.series.clear();
  a.csv.reset();  // closes the CSV file now
  return 1;
}

// ---- probes ----------------------------------------------------------------------------------------
int scene_time(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:time");
  lua_pushnumber(L, box.scene->time());
  return 1;
}

int scene_steps(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:steps");
  lua_pushinteger(L, box.scene->steps());
  return 1;
}

int scene_kinetic_energy(lua_State* L) {
  const char* fname = "scene:kinetic_energy";
  SceneBox& box = check_scene(L, fname);
  double e = protect(L, fname, [&] { return box.scene->kinetic_energy(); });
  lua_pushnumber(L, e);
  return 1;
}

// scene:surface_height{x =, y =, radius =} (3D: x and y; 2D: x) -> m, NaN where no fluid
int scene_surface_height(lua_State* L) {
  const char* fname = "scene:surface_height";
  SceneBox& box = check_scene(L, fname);
  check_def_table(L, 2, fname, {"x", "y", "radius"});
  int dim = dim_of(box);
  Vec3 where(0, 0, 0);
  where[0] = need_number(L, 2, fname, "x");
  if (dim == 3) {
    where[1] = need_number(L, 2, fname, "y");
  }
  double radius = get_number(L, 2, fname, "radius", box.scene->def().spacing, Range::positive());
  double h = protect(L, fname, [&] { return box.scene->surface_height(where, radius); });
  lua_pushnumber(L, h);
  return 1;
}

// scene:box_stats{min =, max =, field = "pressure", material = m} -> {count =, mean =}
int scene_box_stats(lua_State* L) {
  const char* fname = "scene:box_stats";
  SceneBox& box = check_scene(L, fname);
  check_def_table(L, 2, fname, {"min", "max", "field", "material"});
  Aabb b;
  b.lo = need_vec3(L, 2, fname, "min");
  b.hi = need_vec3(L, 2, fname, "max");
  if (dim_of(box) == 2) {  // a 2D box spans z freely
    b.lo[2] = -HUGE_VAL;
    b.hi[2] = HUGE_VAL;
  }
  auto& field = scratch<std::string>(L);
  field = get_string(L, 2, fname, "field", "pressure");
  int material = -1;
  if (lua_getfield(L, 2, "material") != LUA_TNIL) material = material_arg(L, box, lua_gettop(L), fname);
  lua_pop(L, 1);
  Scene::BoxStats s = protect(L, fname, [&] { return box.scene->box_stats(b, field, material); });
  lua_createtable(L, 0, 2);
  set_integer(L, "count", s.count);
  set_number(L, "mean", s.mean);
  return 1;
}

// scene:flow_front{axis = "x", sign = 1} -> m
int scene_flow_front(lua_State* L) {
  const char* fname = "scene:flow_front";
  SceneBox& box = check_scene(L, fname);
  opt_table(L, 2);
  check_def_table(L, 2, fname, {"axis", "sign"});
  int axis = 0;
  if (lua_getfield(L, 2, "axis") != LUA_TNIL) {
    const char* s = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : nullptr;
    if (s && std::strcmp(s, "x") == 0) axis = 0;
    else if (s && std::strcmp(s, "y") == 0) axis = 1;
    else if (s && std::strcmp(s, "z") == 0 && dim_of(box) == 3) axis = 2;
    else value_error(L, fname, "axis", dim_of(box) == 3 ? "\"x\", \"y\" or \"z\"" : "\"x\" or \"y\"", -1);
  }
  lua_pop(L, 1);
  long sign = get_integer(L, 2, fname, "sign", 1);
  if (sign != 1 && sign != -1) {
    char got[32];
    std::snprintf(got, sizeof got, "%ld", sign);
    field_error(L, fname, "sign", "1 or -1", got);
  }
  double f = protect(L, fname, [&] { return box.scene->flow_front(axis, static_cast<int>(sign)); });
  lua_pushnumber(L, f);
  return 1;
}

// scene:count() -> {fluid =, wall =, dummy =, boundary =, total =}
int scene_count(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:count");
  const Particles& p = box.scene->particles();
  lua_Integer n[3] = {0, 0, 0};
  for (ParticleKind k : p.kind) ++n[static_cast<int>(k)];
  lua_createtable(L, 0, 5);
  set_integer(L, "fluid", n[0]);
  set_integer(L, "wall", n[1]);
  set_integer(L, "dummy", n[2]);
  set_integer(L, "boundary", n[1] + n[2]);
  set_integer(L, "total", n[0] + n[1] + n[2]);
  return 1;
}

// scene:field(name [, "fluid"]) -> array, one value per particle (vectors as {x, y, z} tables)
int scene_field(lua_State* L) {
  const char* fname = "scene:field";
  SceneBox& box = check_scene(L, fname);
  const char* name = nullptr;
  if (lua_type(L, 2) == LUA_TSTRING) name = lua_tostring(L, 2);
  if (!name) type_error(L, fname, "name", "a field name (string)", 2);
  bool fluid_only = false;
  if (!lua_isnoneornil(L, 3)) {
    if (lua_type(L, 3) != LUA_TSTRING || std::strcmp(lua_tostring(L, 3), "fluid") != 0)
      value_error(L, fname, "which", "\"fluid\" or nothing", 3);
    fluid_only = true;
  }
  const Particles& p = box.scene->particles();
  const std::size_t n = p.size();
  const int dim = dim_of(box);
  // A vector field of the registry: one {x, y(, z)} table per particle.
  const std::vector<Vec3>* vf = nullptr;
  p.visit([&](const FieldInfo& f, const auto& a) {
    if constexpr (std::is_same_v<typename std::decay_t<decltype(a)>::value_type, Vec3>)
      if (f.role != FieldRole::scratch && f.name == name) vf = &a;
  });
  std::optional<FieldReader> reader;
  bool unknown = false;
  if (!vf) {
    try {
      reader.emplace(p, name, fname);
    } catch (const ConfigError&) {
      unknown = true;  // the Lua error is raised after the catch block (longjmp)
    }
  }
  if (unknown) {
    const std::string all = "one of " + FieldReader::vector_names() + ", " + FieldReader::names();
    value_error(L, fname, "name", all.c_str(), 2);
  }
  lua_createtable(L, static_cast<int>(fluid_only ? 0 : n), 0);
  lua_Integer out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (fluid_only && p.kind[i] != ParticleKind::fluid) continue;
    if (vf) push_vec3(L, (*vf)[i], dim);
    else if (reader->integer()) lua_pushinteger(L, static_cast<lua_Integer>((*reader)(i)));
    else lua_pushnumber(L, (*reader)(i));
    lua_rawseti(L, -2, ++out);
  }
  return 1;
}

// scene:n0() -> n0 (number density radius), n0 (Laplacian radius); initializes the scene
int scene_n0(lua_State* L) {
  const char* fname = "scene:n0";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  double v[2];
  protect(L, fname, [&] {
    box.scene->initialize();
    v[0] = box.scene->n0_density();
    v[1] = box.scene->n0_laplacian();
  });
  lua_pushnumber(L, v[0]);
  lua_pushnumber(L, v[1]);
  return 2;
}

int scene_lambda(lua_State* L) {
  const char* fname = "scene:lambda";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  double v = protect(L, fname, [&] {
    box.scene->initialize();
    return box.scene->lambda();
  });
  lua_pushnumber(L, v);
  return 1;
}

// scene:close(): frees the engine scene now (the garbage collector does it otherwise).
int scene_close(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:close");
  check_idle(L, box, "scene:close");
  box.scene.reset();
  return 0;
}

const luaL_Reg kSceneMethods[] = {
    {"material", scene_material},
    {"walls", scene_walls},
    {"solid_wall", scene_solid_wall},
    {"rebars", scene_rebars},
    {"moving_wall", scene_moving_wall},
    {"fill", scene_fill},
    {"add_particles", scene_add_particles},
    {"add_body", scene_add_body},
    {"lattice_points", scene_lattice_points},
    {"body", scene_body},
    {"bodies", scene_bodies},
    {"initialize", scene_initialize},
    {"step", scene_step},
    {"run", scene_run},
    {"time", scene_time},
    {"steps", scene_steps},
    {"kinetic_energy", scene_kinetic_energy},
    {"surface_height", scene_surface_height},
    {"box_stats", scene_box_stats},
    {"flow_front", scene_flow_front},
    {"count", scene_count},
    {"field", scene_field},
    {"n0", scene_n0},
    {"lambda", scene_lambda},
    {"close", scene_close},
    {nullptr, nullptr},
};

}  // namespace

void register_scene(lua_State* L) {
  if (luaL_newmetatable(L, kMaterialMeta)) {
    lua_pushcfunction(L, material_tostring);
    lua_setfield(L, -2, "__tostring");
  }
  lua_pop(L, 1);
  if (luaL_newmetatable(L, kWallMeta)) {
    lua_pushcfunction(L, wall_tostring);
    lua_setfield(L, -2, "__tostring");
  }
  lua_pop(L, 1);
  if (luaL_newmetatable(L, kSceneMeta)) {
    luaL_newlib(L, kSceneMethods);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, scene_gc);
    lua_setfield(L, -2, "__gc");
    lua_pushcfunction(L, scene_tostring);
    lua_setfield(L, -2, "__tostring");
  }
  lua_pop(L, 1);
  lua_pushcfunction(L, l_scene);
  lua_setfield(L, -2, "scene");
}

}  // namespace scc::lua
