// Casting sequences (docs/casting.md): scene:inlet, scene:set_inlet, scene:outlet,
// scene:remove_wall, scene:casting (the totals), scene:unfilled (the void probe), scene:fill_level
// (the level of the concrete, not of the stream falling onto it), scene:spacing and
// scene:dim (for the Lua helpers of scc.casting), and the
// inlet and outlet handles "scc.inlet" / "scc.outlet" (read-only fields name, id).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "lua_util.hpp"
#include "wrap_scene.hpp"

namespace scc::lua {
namespace {

constexpr const char* kInletMeta = "scc.inlet";
constexpr const char* kOutletMeta = "scc.outlet";

struct Handle {
  std::string name;
  int id = -1;
};

template <const char* const* Meta>
int handle_index(lua_State* L) {
  const Handle& h = check_udata<Handle>(L, 1, *Meta);
  const char* k = luaL_checkstring(L, 2);
  if (std::strcmp(k, "name") == 0) lua_pushstring(L, h.name.c_str());
  else if (std::strcmp(k, "id") == 0) lua_pushinteger(L, h.id);
  else lua_pushnil(L);
  return 1;
}
template <const char* const* Meta>
int handle_newindex(lua_State* L) {
  raise(L, *Meta, "a handle is read-only (fields name, id); change an inlet with scene:set_inlet");
}
template <const char* const* Meta>
int handle_tostring(lua_State* L) {
  const Handle& h = check_udata<Handle>(L, 1, *Meta);
  lua_pushfstring(L, "%s(%s)", *Meta, h.name.c_str());
  return 1;
}
template <const char* const* Meta>
int handle_gc(lua_State* L) {
  return destroy_udata<Handle>(L, *Meta);
}
constexpr const char* const kInletMetaRef = kInletMeta;
constexpr const char* const kOutletMetaRef = kOutletMeta;

// An inlet or outlet given as its handle or its name -> id.
int named_arg(lua_State* L, SceneBox& box, int idx, const char* fname, bool inlet) {
  const char* meta = inlet ? kInletMeta : kOutletMeta;
  const char* name = handle_name<Handle>(L, idx, meta);
  if (!name) type_error(L, fname, inlet ? "inlet" : "outlet", inlet ? "an inlet (from scene:inlet) or its name"
                                                                     : "an outlet (from scene:outlet) or its name", idx);
  return id_of(L, fname, inlet ? "inlet" : "outlet", name, inlet ? "an inlet defined with scene:inlet" : "an outlet defined with scene:outlet",
               [&](const char* n) { return inlet ? box.scene->inlet_id(n) : box.scene->outlet_id(n); });
}

// Calls the function in registry slot `ref` with t; its one result as a number or a boolean.
double call_scalar_fn(SceneBox* box, int ref, double t, const char* what, bool boolean) {
  lua_State* L = box->L;
  if (!L) throw Error(std::string(what) + ": called outside a scene method");
  if (!lua_checkstack(L, 4)) throw Error(std::string(what) + ": Lua stack overflow");
  const int top = lua_gettop(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
  lua_pushnumber(L, t);
  if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
    std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error object is not a string";
    lua_settop(L, top);
    throw CallbackError(std::string(what) + ": " + msg);
  }
  double v = 0;
  if (boolean) {
    v = lua_toboolean(L, -1) ? 1 : 0;
  } else if (lua_type(L, -1) == LUA_TNUMBER) {
    v = lua_tonumber(L, -1);
  } else {
    std::string got = luaL_typename(L, -1);
    lua_settop(L, top);
    throw CallbackError(std::string(what) + ": expected the function to return a number, got " + got);
  }
  lua_settop(L, top);
  return v;
}

// Rate units: the factor to m^3/s (m^2/s in 2D: "L/s" is then 1e-3 m^2/s per metre of depth).
double rate_unit(lua_State* L, int opts, const char* fname) {
  const std::string u = get_string(L, opts, fname, "unit", "m^3/s", {"m^3/s", "L/s", "L/min", "m^3/h"});
  if (u == "L/s") return 1e-3;
  if (u == "L/min") return 1e-3 / 60;
  if (u == "m^3/h") return 1.0 / 3600;
  return 1.0;
}

// The keys of scene:inlet / set_inlet into `d`; function values are kept in the registry.
void read_inlet(lua_State* L, int t, const char* fname, SceneBox& box, InletDef& d, bool creating) {
  const int dim = dim_of(box);
  SceneBox* bp = &box;
  auto ref_of = [&](int idx) {
    lua_pushvalue(L, idx);
    const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
    box.refs.push_back(ref);
    return ref;
  };
  if (creating) {
    if (lua_getfield(L, t, "material") == LUA_TNIL) field_error(L, fname, "material", "a material or its name", "nil");
    d.material = material_arg(L, box, lua_gettop(L), fname);
    lua_pop(L, 1);
  } else if (has_field(L, t, "material")) {
    lua_getfield(L, t, "material");
    d.material = material_arg(L, box, lua_gettop(L), fname);
    lua_pop(L, 1);
  }
  if (has_field(L, t, "shape")) {
    const std::string sh = get_string(L, t, fname, "shape", "disc", {"disc", "rectangle"});
    d.shape = sh == "disc" ? InletShape::disc : InletShape::rectangle;
  } else if (creating && (has_field(L, t, "width") || has_field(L, t, "depth"))) {
    d.shape = InletShape::rectangle;
  }
  if (lua_getfield(L, t, "position") != LUA_TNIL) {
    if (lua_isfunction(L, -1)) {
      const int ref = ref_of(lua_gettop(L));
      d.position_fn = [bp, ref](double time) { return call_vector_fn(bp, ref, time, "inlet position"); };
    } else {
      d.position = to_vec3(L, lua_gettop(L), fname, "position");
      d.position_fn = nullptr;
    }
  } else if (creating) {
    field_error(L, fname, "position", "a position {x, y, z} or a function(t) returning x, y, z", "nil");
  }
  lua_pop(L, 1);
  if (has_field(L, t, "direction")) d.direction = need_vec3(L, t, fname, "direction");
  else if (creating) d.direction = dim == 3 ? Vec3(0, 0, -1) : Vec3(0, -1, 0);
  d.radius = get_number(L, t, fname, "radius", d.radius, Range::positive());
  d.width = get_number(L, t, fname, "width", d.width, Range::positive());
  d.depth = get_number(L, t, fname, "depth", d.depth, Range::positive());
  d.width_axis = get_vec3(L, t, fname, "width_axis", d.width_axis);
  d.speed = get_number(L, t, fname, "speed", d.speed, Range::at_least(0));
  d.start = get_number(L, t, fname, "start", d.start);
  d.stop = get_number(L, t, fname, "stop", d.stop);
  const double unit = rate_unit(L, t, fname);
  if (lua_getfield(L, t, "rate") != LUA_TNIL) {
    if (lua_isfunction(L, -1)) {
      const int ref = ref_of(lua_gettop(L));
      d.rate_fn = [bp, ref, unit](double time) { return unit * call_scalar_fn(bp, ref, time, "inlet rate", false); };
      d.rate = 0;
    } else {
      if (lua_type(L, -1) != LUA_TNUMBER) type_error(L, fname, "rate", "a number or a function(t)", -1);
      const double r = lua_tonumber(L, -1);
      if (!(std::isfinite(r) && r >= 0)) value_error(L, fname, "rate", ">= 0", -1);
      d.rate = unit * r;
      d.rate_fn = nullptr;
    }
  } else if (creating) {
    field_error(L, fname, "rate", "a flow rate (a number in `unit`, default m^3/s) or a function(t)", "nil");
  }
  lua_pop(L, 1);
  if (lua_getfield(L, t, "on") != LUA_TNIL) {
    if (lua_isfunction(L, -1)) {
      const int ref = ref_of(lua_gettop(L));
      d.on_fn = [bp, ref](double time) { return call_scalar_fn(bp, ref, time, "inlet on", true) != 0; };
      d.on = true;
    } else {
      if (!lua_isboolean(L, -1)) type_error(L, fname, "on", "a boolean or a function(t)", -1);
      d.on = lua_toboolean(L, -1);
      d.on_fn = nullptr;
    }
  }
  lua_pop(L, 1);
  d.lattice_origin = box.origin;
}

const char* const kInletKeys[] = {"name", "material", "shape", "position", "direction", "radius",
                                                          "width", "depth", "width_axis", "rate", "unit", "speed",
                                                          "on", "start", "stop"};

// scene:inlet{ name =, material =, position = {..} | fn(t), direction =, shape = "disc" | "rectangle",
//              radius =, width =, depth =, width_axis =, rate = n | fn(t), unit =, speed =, on =,
//              start =, stop = } -> inlet handle
int scene_inlet(lua_State* L) {
  const char* fname = "scene:inlet";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  check_def_table(L, 2, fname, std::span<const char* const>(kInletKeys));
  InletDef& d = scratch<InletDef>(L);
  d.name = get_string(L, 2, fname, "name", "inlet" + std::to_string(box.scene->inlet_count() + 1));
  read_inlet(L, 2, fname, box, d, true);
  const int id = protect(L, fname, [&] { return box.scene->add_inlet(d); });
  push_udata(L, kInletMeta, Handle{d.name, id});
  d = InletDef{};
  return 1;
}

// scene:set_inlet(inlet, { the keys of scene:inlet but name }): the keys given change, the others stay.
int scene_set_inlet(lua_State* L) {
  const char* fname = "scene:set_inlet";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  const int id = named_arg(L, box, 2, fname, true);
  check_def_table(L, 3, fname, std::span<const char* const>(kInletKeys).subspan(1));
  InletDef& d = scratch<InletDef>(L);
  d = protect(L, fname, [&] { return box.scene->inlet(id); });
  read_inlet(L, 3, fname, box, d, false);
  protect(L, fname, [&] { box.scene->set_inlet(id, d); });
  d = InletDef{};
  return 0;
}

// scene:outlet{ name =, min =, max =, material = } -> outlet handle
int scene_outlet(lua_State* L) {
  const char* fname = "scene:outlet";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  check_def_table(L, 2, fname, {"name", "min", "max", "material"});
  OutletDef& d = scratch<OutletDef>(L);
  d.name = get_string(L, 2, fname, "name", "outlet" + std::to_string(box.scene->outlet_count() + 1));
  d.region.lo = need_vec3(L, 2, fname, "min");
  d.region.hi = need_vec3(L, 2, fname, "max");
  if (dim_of(box) == 2) {
    d.region.lo[2] = -HUGE_VAL;
    d.region.hi[2] = HUGE_VAL;
  }
  if (lua_getfield(L, 2, "material") != LUA_TNIL) d.material = material_arg(L, box, lua_gettop(L), fname);
  lua_pop(L, 1);
  const int id = protect(L, fname, [&] { return box.scene->add_outlet(d); });
  push_udata(L, kOutletMeta, Handle{d.name, id});
  d = OutletDef{};
  return 1;
}

// scene:remove_wall(wall, { release = false }) -> fluid particles that rested on it
int scene_remove_wall(lua_State* L) {
  const char* fname = "scene:remove_wall";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  const int wall = wall_arg(L, box, 2, fname);
  opt_table(L, 3);
  check_def_table(L, 3, fname, {"release"});
  const bool release = get_bool(L, 3, fname, "release", false);
  const long touching = protect(L, fname, [&] { return box.scene->remove_wall(wall, !release); });
  lua_pushinteger(L, touching);
  return 1;
}

void push_inlet_totals(lua_State* L, const InletTotals& t) {
  lua_createtable(L, 0, 8);
  set_number(L, "poured", t.poured);
  set_number(L, "blocked", t.blocked);
  set_number(L, "owed_max", t.owed_max);
  set_integer(L, "particles", t.particles);
  set_number(L, "owed", t.owed);
  set_number(L, "asked", t.asked);
  if (t.t_first >= 0) set_number(L, "t_first", t.t_first);
  if (t.t_last >= 0) set_number(L, "t_last", t.t_last);
}

// scene:casting() -> { poured =, drained =, splashed =, in_place =, inlets = {name = {...}},
// outlets = {name = {volume =, particles =}} } (m^3; m^2 in 2D)
int scene_casting(lua_State* L) {
  const char* fname = "scene:casting";
  SceneBox& box = check_scene(L, fname);
  Scene& s = *box.scene;
  double poured = 0, drained = 0;
  lua_createtable(L, 0, 6);
  lua_createtable(L, 0, s.inlet_count());
  for (int k = 0; k < s.inlet_count(); ++k) {
    const InletTotals t = protect(L, fname, [&] { return s.inlet_totals(k); });
    poured += t.poured;
    push_inlet_totals(L, t);
    lua_setfield(L, -2, s.inlet(k).name.c_str());
  }
  lua_setfield(L, -2, "inlets");
  lua_createtable(L, 0, s.outlet_count());
  for (int k = 0; k < s.outlet_count(); ++k) {
    const OutletTotals t = protect(L, fname, [&] { return s.outlet_totals(k); });
    drained += t.volume;
    lua_createtable(L, 0, 2);
    set_number(L, "volume", t.volume);
    set_integer(L, "particles", t.particles);
    lua_setfield(L, -2, s.outlet(k).name.c_str());
  }
  lua_setfield(L, -2, "outlets");
  set_number(L, "poured", poured);
  set_number(L, "drained", drained);
  set_number(L, "in_place", s.fluid_volume());
  return 1;
}

// scene:unfilled(points, { radius = 0.75 l0 }) -> count of points with no fluid particle within
// radius (points as from scene:lattice_points: flat or {{x, y, z}, ...})
int scene_unfilled(lua_State* L) {
  const char* fname = "scene:unfilled";
  SceneBox& box = check_scene(L, fname);
  if (!lua_istable(L, 2)) type_error(L, fname, "points", "a table of positions (scene:lattice_points)", 2);
  opt_table(L, 3);
  check_def_table(L, 3, fname, {"radius"});
  const double radius = get_number(L, 3, fname, "radius", 0.75 * box.scene->def().spacing, Range::positive());
  auto& pts = scratch<std::vector<Vec3>>(L);
  read_positions(L, 2, fname, box, pts);
  const long n = protect(L, fname, [&] { return box.scene->unfilled(pts, radius); });
  pts = std::vector<Vec3>{};
  lua_pushinteger(L, n);
  return 1;
}

// scene:fill_level{ x =, y =, radius = 1.5 l0, gap = 1.5 l0 } -> m (NaN where no concrete is)
int scene_fill_level(lua_State* L) {
  const char* fname = "scene:fill_level";
  SceneBox& box = check_scene(L, fname);
  check_def_table(L, 2, fname, {"x", "y", "radius", "gap"});
  const double l0 = box.scene->def().spacing;
  Vec3 where(need_number(L, 2, fname, "x"), 0, 0);
  if (dim_of(box) == 3) where.y() = need_number(L, 2, fname, "y");
  const double radius = get_number(L, 2, fname, "radius", 1.5 * l0, Range::positive());
  const double gap = get_number(L, 2, fname, "gap", 1.5 * l0, Range::positive());
  const double h = protect(L, fname, [&] { return box.scene->fill_level(where, radius, gap); });
  lua_pushnumber(L, h);
  return 1;
}

// scene:spacing() -> l0 (m); scene:dim() -> 2 or 3 (for Lua helpers that size things by the lattice)
int scene_spacing(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:spacing");
  lua_pushnumber(L, box.scene->def().spacing);
  return 1;
}
int scene_dim(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:dim");
  lua_pushinteger(L, dim_of(box));
  return 1;
}

const luaL_Reg kInletMetamethods[] = {
    {"__index", handle_index<&kInletMetaRef>},
    {"__newindex", handle_newindex<&kInletMetaRef>},
    {"__tostring", handle_tostring<&kInletMetaRef>},
    {"__gc", handle_gc<&kInletMetaRef>},
    {nullptr, nullptr},
};
const luaL_Reg kOutletMetamethods[] = {
    {"__index", handle_index<&kOutletMetaRef>},
    {"__newindex", handle_newindex<&kOutletMetaRef>},
    {"__tostring", handle_tostring<&kOutletMetaRef>},
    {"__gc", handle_gc<&kOutletMetaRef>},
    {nullptr, nullptr},
};

const luaL_Reg kCastingMethods[] = {
    {"inlet", scene_inlet},
    {"set_inlet", scene_set_inlet},
    {"outlet", scene_outlet},
    {"remove_wall", scene_remove_wall},
    {"casting", scene_casting},
    {"unfilled", scene_unfilled},
    {"fill_level", scene_fill_level},
    {"spacing", scene_spacing},
    {"dim", scene_dim},
    {nullptr, nullptr},
};

}  // namespace

void add_casting_methods(lua_State* L) {
  add_methods(L, kCastingMethods, kInletMeta, kInletMetamethods);
  if (luaL_newmetatable(L, kOutletMeta)) luaL_setfuncs(L, kOutletMetamethods, 0);
  lua_pop(L, 1);
}

}  // namespace scc::lua
