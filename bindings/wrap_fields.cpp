// The probes that read particle fields: scene:field (one value or vector per particle, or a flat
// array), scene:count, scene:box_stats, scene:surface_height, scene:flow_front and
// scene:kinetic_energy. All but field and count look at fluid particles only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "lua_util.hpp"
#include "wrap_scene.hpp"

namespace scc::lua {
namespace {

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

struct FieldOptions {
  bool fluid_only = false;
  bool flat = false;
};

// Arguments 3 and 4 of scene:field: nothing, "fluid", an options table, or "fluid" and a table.
FieldOptions read_field_options(lua_State* L, const char* fname) {
  FieldOptions o;
  int opts = 0;
  if (lua_istable(L, 3)) {
    opts = 3;
  } else if (!lua_isnoneornil(L, 3)) {
    if (lua_type(L, 3) != LUA_TSTRING || std::strcmp(lua_tostring(L, 3), "fluid") != 0)
      value_error(L, fname, "which", "\"fluid\", a table {fluid =, flat =} or nothing", 3);
    o.fluid_only = true;
    if (!lua_isnoneornil(L, 4)) {
      if (!lua_istable(L, 4)) type_error(L, fname, "options", "a table {fluid =, flat =}", 4);
      opts = 4;
    }
  }
  if (opts) {
    check_def_table(L, opts, fname, {"fluid", "flat"});
    o.fluid_only = get_bool(L, opts, fname, "fluid", o.fluid_only);
    o.flat = get_bool(L, opts, fname, "flat", o.flat);
  }
  return o;
}

// The registry's vector field `name` (not scratch), or nullptr.
const std::vector<Vec3>* vector_field(const Particles& p, const char* name) {
  const std::vector<Vec3>* vf = nullptr;
  p.visit([&](const FieldInfo& f, const auto& a) {
    if constexpr (std::is_same_v<typename std::decay_t<decltype(a)>::value_type, Vec3>)
      if (f.role != FieldRole::scratch && f.name == name) vf = &a;
  });
  return vf;
}

// scene:field(name [, "fluid"] [, {fluid =, flat =}]) -> array, one value per particle. Vectors
// come as one {x, y(, z)} table per particle, or with flat = true as one array {x1, y1, (z1,) x2,
// ...} of dim numbers per particle (no table per particle: the form for large scenes).
int scene_field(lua_State* L) {
  const char* fname = "scene:field";
  SceneBox& box = check_scene(L, fname);
  const char* name = nullptr;
  if (lua_type(L, 2) == LUA_TSTRING) name = lua_tostring(L, 2);
  if (!name) type_error(L, fname, "name", "a field name (string)", 2);
  const FieldOptions o = read_field_options(L, fname);
  const Particles& p = box.scene->particles();
  const std::size_t n = p.size();
  const int dim = dim_of(box);
  const std::vector<Vec3>* vf = vector_field(p, name);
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
    // the message lives in a scratch: value_error long-jumps
    auto& all = scratch<std::string>(L);
    all = "one of " + FieldReader::vector_names() + ", " + FieldReader::names();
    value_error(L, fname, "name", all.c_str(), 2);
  }
  std::size_t count = n;
  if (o.fluid_only) count = static_cast<std::size_t>(std::count(p.kind.begin(), p.kind.end(), ParticleKind::fluid));
  lua_createtable(L, static_cast<int>(vf && o.flat ? count * dim : count), 0);
  lua_Integer out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (o.fluid_only && p.kind[i] != ParticleKind::fluid) continue;
    if (vf && o.flat) {
      for (int c = 0; c < dim; ++c) {
        lua_pushnumber(L, (*vf)[i][c]);
        lua_rawseti(L, -2, ++out);
      }
      continue;
    }
    if (vf) push_vec3(L, (*vf)[i], dim);
    else if (reader->integer()) lua_pushinteger(L, static_cast<lua_Integer>((*reader)(i)));
    else lua_pushnumber(L, (*reader)(i));
    lua_rawseti(L, -2, ++out);
  }
  return 1;
}

const luaL_Reg kFieldMethods[] = {
    {"kinetic_energy", scene_kinetic_energy},
    {"surface_height", scene_surface_height},
    {"box_stats", scene_box_stats},
    {"flow_front", scene_flow_front},
    {"count", scene_count},
    {"field", scene_field},
    {nullptr, nullptr},
};

}  // namespace

void add_field_methods(lua_State* L) { add_methods(L, kFieldMethods); }

}  // namespace scc::lua
