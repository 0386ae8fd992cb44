// scc.geometry: solids, formworks, bars and the L-box as Lua userdata (see docs/geometry.md).
// Userdata types: scc.Solid (a geometry::Solid), scc.Formwork (a geometry::Formwork), scc.Bars (a
// std::vector<geometry::Bar>). Every reader validates the whole Lua value before it builds a C++
// container, so a Lua error (a long jump) never skips a destructor that owns memory.
#include "wrap_geometry.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lua_util.hpp"

namespace scc::lua {

using geometry::Bar;
using geometry::Formwork;
using geometry::Solid;
using Bars = std::vector<Bar>;

namespace {

constexpr const char* kSolid = "scc.Solid";
constexpr const char* kFormwork = "scc.Formwork";
constexpr const char* kBars = "scc.Bars";
constexpr double kSlab = 0.5;  // 2D solids span z in [-kSlab, kSlab]: 1 m of depth

int push_solid(lua_State* L, Solid s) {
  push_udata(L, kSolid, std::move(s));
  return 1;
}

// ---- readers -------------------------------------------------------------------------------------

// A vector pair min/max of 2 or 3 components each (the same count); 2D gets the z slab.
void read_box_corners(lua_State* L, const char* fname, Vec3& lo, Vec3& hi, int& n) {
  int n2 = 0;
  lo = need_vec3(L, 1, fname, "min", &n, -kSlab);
  hi = need_vec3(L, 1, fname, "max", &n2, kSlab);
  if (n != n2) {
    char want[64], got[64];
    std::snprintf(want, sizeof want, "%d numbers like min", n);
    std::snprintf(got, sizeof got, "%d", n2);
    field_error(L, fname, "max", want, got);
  }
  for (int i = 0; i < 3; ++i)
    if (!(lo[i] < hi[i])) {
      char got[128];
      std::snprintf(got, sizeof got, "min[%d] = %g, max[%d] = %g", i + 1, lo[i], i + 1, hi[i]);
      field_error(L, fname, "max", "max > min in every coordinate", got);
    }
}

int axis_of(lua_State* L, const char* fname, const char* key, const char* def) {
  std::string s = get_string(L, 1, fname, key, def, {"x", "y", "z"});
  return s[0] - 'x';  // no Lua call while s lives
}

bool is_type(lua_State* L, int idx, const char* mt) { return luaL_testudata(L, idx, mt) != nullptr; }

// t[key] (at idx) must be a solid or an array of solids (or nil); raises otherwise. Returns the count.
int check_solid_list(lua_State* L, int idx, const char* fname, const char* key) {
  idx = lua_absindex(L, idx);
  int t = lua_getfield(L, idx, key);
  int n = 0;
  if (t == LUA_TNIL) {
    n = 0;
  } else if (is_type(L, -1, kSolid)) {
    n = 1;
  } else if (t == LUA_TTABLE) {
    n = static_cast<int>(lua_rawlen(L, -1));
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      if (!is_type(L, -1, kSolid)) {
        char got[96];
        std::snprintf(got, sizeof got, "%s at [%d]", luaL_typename(L, -1), i);
        field_error(L, fname, key, "a solid or an array of solids", got);
      }
      lua_pop(L, 1);
    }
  } else {
    type_error(L, fname, key, "a solid or an array of solids", -1);
  }
  lua_pop(L, 1);
  return n;
}

// Collects what check_solid_list accepted (no call here raises).
void collect_solids(lua_State* L, int idx, const char* key, std::vector<Solid>& out) {
  idx = lua_absindex(L, idx);
  lua_getfield(L, idx, key);
  if (Solid* s = test_udata<Solid>(L, -1, kSolid)) {
    out.push_back(*s);
  } else if (lua_istable(L, -1)) {
    int n = static_cast<int>(lua_rawlen(L, -1));
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      out.push_back(*test_udata<Solid>(L, -1, kSolid));
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
}

// ---- scc.geometry functions --------------------------------------------------------------------

int l_box(lua_State* L) {
  const char* fname = "scc.geometry.box";
  check_def_table(L, 1, fname, {"min", "max"});
  Vec3 lo, hi;
  int n = 0;
  read_box_corners(L, fname, lo, hi, n);
  return push_solid(L, protect(L, fname, [&] { return Solid::box(lo, hi); }));
}

int l_open_box(lua_State* L) {
  const char* fname = "scc.geometry.open_box";
  check_def_table(L, 1, fname, {"min", "max"});
  Vec3 lo, hi;
  int n = 0;
  read_box_corners(L, fname, lo, hi, n);
  const int up = n == 2 ? 1 : 2;  // open side: +y in 2D, +z in 3D
  Formwork fw = protect(L, fname, [&] {
    Formwork f;
    f.cavity.push_back(Solid::box(lo, hi));
    // The opening covers the walls around the top too, so nothing is sampled above it.
    double margin = (hi - lo).maxCoeff() + 1.0;
    Vec3 olo = lo.array() - margin, ohi = hi.array() + margin;
    olo[up] = hi[up];
    if (n == 2) olo.z() = -kSlab - margin, ohi.z() = kSlab + margin;
    f.openings.push_back(Solid::box(olo, ohi));
    return f;
  });
  push_udata(L, kFormwork, std::move(fw));
  return 1;
}

int l_cylinder(lua_State* L) {
  const char* fname = "scc.geometry.cylinder";
  check_def_table(L, 1, fname, {"a", "b", "radius", "center"});
  double r = need_number(L, 1, fname, "radius", Range::positive());
  Vec3 a, b;
  if (has_field(L, 1, "center")) {  // 2D disc: axis along z through the slab
    if (has_field(L, 1, "a") || has_field(L, 1, "b"))
      raise(L, fname, "center: expected either center (a 2D disc) or a and b, got both");
    int n = 0;
    Vec3 c = need_vec3(L, 1, fname, "center", &n);
    if (n != 2) field_error(L, fname, "center", "a table of 2 numbers (a 2D disc)", "3 numbers");
    a = {c.x(), c.y(), -kSlab};
    b = {c.x(), c.y(), kSlab};
  } else {
    a = need_vec3(L, 1, fname, "a");
    b = need_vec3(L, 1, fname, "b");
    if ((b - a).norm() == 0) field_error(L, fname, "b", "a point other than a", "b = a");
  }
  return push_solid(L, protect(L, fname, [&] { return Solid::cylinder(a, b, r); }));
}

int l_frustum(lua_State* L) {
  const char* fname = "scc.geometry.frustum";
  check_def_table(L, 1, fname, {"a", "b", "radius_a", "radius_b"});
  Vec3 a = need_vec3(L, 1, fname, "a");
  Vec3 b = need_vec3(L, 1, fname, "b");
  if ((b - a).norm() == 0) field_error(L, fname, "b", "a point other than a", "b = a");
  double ra = need_number(L, 1, fname, "radius_a", Range::at_least(0));
  double rb = need_number(L, 1, fname, "radius_b", Range::at_least(0));
  if (ra == 0 && rb == 0) field_error(L, fname, "radius_b", "> 0 when radius_a = 0", "0");
  return push_solid(L, protect(L, fname, [&] { return Solid::frustum(a, b, ra, rb); }));
}

int l_mesh(lua_State* L) {
  const char* fname = "scc.geometry.mesh";
  check_def_table(L, 1, fname, {"file", "translate"});
  Vec3 d = get_vec3(L, 1, fname, "translate", Vec3::Zero());
  if (lua_getfield(L, 1, "file") != LUA_TSTRING) type_error(L, fname, "file", "a file name (string)", -1);
  const char* file = lua_tostring(L, -1);  // stays valid: the string is on the stack
  Solid s = protect(L, fname, [&] {
    Solid m = Solid::mesh(file);
    return d.isZero() ? m : m.translated(d);
  });
  lua_pop(L, 1);
  return push_solid(L, std::move(s));
}

int l_formwork(lua_State* L) {
  const char* fname = "scc.geometry.formwork";
  check_def_table(L, 1, fname, {"cavity", "openings", "obstacles"});
  if (check_solid_list(L, 1, fname, "cavity") == 0)
    field_error(L, fname, "cavity", "a solid or an array of at least one solid", "none");
  check_solid_list(L, 1, fname, "openings");
  check_solid_list(L, 1, fname, "obstacles");
  Formwork fw;
  collect_solids(L, 1, "cavity", fw.cavity);
  collect_solids(L, 1, "openings", fw.openings);
  collect_solids(L, 1, "obstacles", fw.obstacles);
  push_udata(L, kFormwork, std::move(fw));
  return 1;
}

int l_lbox(lua_State* L) {
  const char* fname = "scc.geometry.lbox";
  if (lua_isnoneornil(L, 1)) lua_settop(L, 0), lua_newtable(L);  // all defaults
  check_def_table(L, 1, fname,
                  {"dim", "spacing", "layers", "width", "vertical_length", "vertical_height", "horizontal_length",
                   "h_room", "horizontal_top"});
  geometry::LboxDef def;
  def.dim = static_cast<int>(get_integer(L, 1, fname, "dim", def.dim, Range::closed(2, 3)));
  def.spacing = get_number(L, 1, fname, "spacing", def.spacing, Range::positive());
  def.layers = static_cast<int>(get_integer(L, 1, fname, "layers", def.layers, Range::closed(1, 16)));
  def.width = get_number(L, 1, fname, "width", def.width, Range::positive());
  def.vertical_length = get_number(L, 1, fname, "vertical_length", def.vertical_length, Range::positive());
  def.vertical_height = get_number(L, 1, fname, "vertical_height", def.vertical_height, Range::positive());
  def.horizontal_length = get_number(L, 1, fname, "horizontal_length", def.horizontal_length, Range::positive());
  def.h_room = get_number(L, 1, fname, "h_room", def.h_room, Range::positive());
  def.horizontal_top = get_bool(L, 1, fname, "horizontal_top", def.horizontal_top);
  geometry::Lbox box = protect(L, fname, [&] { return geometry::lbox(def); });

  lua_createtable(L, 0, 16);
  push_udata(L, kFormwork, std::move(box.formwork));
  lua_setfield(L, -2, "formwork");
  push_solid(L, std::move(box.vertical_room));
  lua_setfield(L, -2, "vertical_room");
  push_solid(L, std::move(box.horizontal_room));
  lua_setfield(L, -2, "horizontal_room");
  push_solid(L, std::move(box.gate));
  lua_setfield(L, -2, "gate");
  push_aabb(L, box.gate_slot);
  lua_setfield(L, -2, "gate_slot");
  const geometry::LboxDef& d = box.def;
  lua_pushinteger(L, d.dim), lua_setfield(L, -2, "dim");
  lua_pushnumber(L, d.spacing), lua_setfield(L, -2, "spacing");
  lua_pushinteger(L, d.layers), lua_setfield(L, -2, "layers");
  lua_pushnumber(L, d.width), lua_setfield(L, -2, "width");
  lua_pushnumber(L, d.vertical_length), lua_setfield(L, -2, "vertical_length");
  lua_pushnumber(L, d.vertical_height), lua_setfield(L, -2, "vertical_height");
  lua_pushnumber(L, d.horizontal_length), lua_setfield(L, -2, "horizontal_length");
  lua_pushnumber(L, d.h_room), lua_setfield(L, -2, "h_room");
  lua_pushboolean(L, d.horizontal_top), lua_setfield(L, -2, "horizontal_top");
  return 1;
}

int l_rebar_rows(lua_State* L) {
  const char* fname = "scc.geometry.rebar_rows";
  if (lua_isnoneornil(L, 1)) lua_settop(L, 0), lua_newtable(L);  // all defaults
  check_def_table(L, 1, fname,
                  {"axis", "along", "count", "diameter", "clear_spacing", "center", "from", "to", "rows"});
  // In Lua-owned storage: a raised error (longjmp) must not leak the vector inside.
  geometry::RebarRowsDef& def = scratch<geometry::RebarRowsDef>(L);
  def.axis = axis_of(L, fname, "axis", "z");
  def.along = axis_of(L, fname, "along", "y");
  if (def.along == def.axis) field_error(L, fname, "along", "an axis other than axis", "the same axis");
  def.count = static_cast<int>(get_integer(L, 1, fname, "count", def.count, Range::at_least(1)));
  def.diameter = get_number(L, 1, fname, "diameter", def.diameter, Range::positive());
  def.clear_spacing = get_number(L, 1, fname, "clear_spacing", def.clear_spacing, Range::at_least(0));
  def.center = get_number(L, 1, fname, "center", def.center);
  def.from = get_number(L, 1, fname, "from", def.from);
  def.to = get_number(L, 1, fname, "to", def.to);
  if (!(def.to > def.from)) {
    char got[64];
    std::snprintf(got, sizeof got, "%g (from = %g)", def.to, def.from);
    field_error(L, fname, "to", "> from", got);
  }
  int t = lua_getfield(L, 1, "rows");
  if (t != LUA_TNIL) {
    if (t != LUA_TTABLE || lua_rawlen(L, -1) == 0) type_error(L, fname, "rows", "an array of numbers", -1);
    int n = static_cast<int>(lua_rawlen(L, -1));
    for (int i = 1; i <= n; ++i) {  // validate first, then copy (no raise while the vector grows)
      lua_rawgeti(L, -1, i);
      if (lua_type(L, -1) != LUA_TNUMBER) {
        char got[96];
        std::snprintf(got, sizeof got, "%s at [%d]", luaL_typename(L, -1), i);
        field_error(L, fname, "rows", "an array of numbers", got);
      }
      lua_pop(L, 1);
    }
    def.rows.clear();
    for (int i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      def.rows.push_back(lua_tonumber(L, -1));
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  Bars bars = protect(L, fname, [&] { return geometry::rebar_rows(def); });
  push_udata(L, kBars, std::move(bars));
  return 1;
}

int l_bar(lua_State* L) {
  const char* fname = "scc.geometry.bar";
  check_def_table(L, 1, fname, {"a", "b", "radius", "center"});
  Bar bar;
  bar.radius = need_number(L, 1, fname, "radius", Range::positive());
  if (has_field(L, 1, "center")) {
    int n = 0;
    Vec3 c = need_vec3(L, 1, fname, "center", &n);
    if (n != 2) field_error(L, fname, "center", "a table of 2 numbers (a 2D bar across the plane)", "3 numbers");
    bar.a = {c.x(), c.y(), -kSlab};
    bar.b = {c.x(), c.y(), kSlab};
  } else {
    bar.a = need_vec3(L, 1, fname, "a");
    bar.b = need_vec3(L, 1, fname, "b");
    if ((bar.b - bar.a).norm() == 0) field_error(L, fname, "b", "a point other than a", "b = a");
  }
  push_udata(L, kBars, Bars{bar});
  return 1;
}

// ---- scc.Solid methods -----------------------------------------------------------------------------

// A point as (x, y[, z]) numbers or one table {x, y[, z]} starting at idx.
Vec3 point_arg(lua_State* L, int idx, const char* fname) {
  if (lua_istable(L, idx)) return to_vec3(L, idx, fname, "point");
  return {luaL_checknumber(L, idx), luaL_checknumber(L, idx + 1), luaL_optnumber(L, idx + 2, 0.0)};
}

Solid& self_solid(lua_State* L) { return check_udata<Solid>(L, 1, kSolid); }

int solid_contains(lua_State* L) {
  const Solid& s = self_solid(L);
  lua_pushboolean(L, s.contains(point_arg(L, 2, "scc.Solid:contains")));
  return 1;
}
int solid_distance(lua_State* L) {
  const Solid& s = self_solid(L);
  lua_pushnumber(L, s.distance(point_arg(L, 2, "scc.Solid:distance")));
  return 1;
}
int solid_closest_point(lua_State* L) {
  const Solid& s = self_solid(L);
  Vec3 q = s.closest_point(point_arg(L, 2, "scc.Solid:closest_point"));
  lua_pushnumber(L, q.x()), lua_pushnumber(L, q.y()), lua_pushnumber(L, q.z());
  return 3;
}
int solid_bounds(lua_State* L) {
  push_aabb(L, self_solid(L).bounds());
  return 1;
}
int solid_volume(lua_State* L) {
  lua_pushnumber(L, self_solid(L).volume());
  return 1;
}
int solid_translated(lua_State* L) {
  const Solid& s = self_solid(L);
  Vec3 d = point_arg(L, 2, "scc.Solid:translated");
  return push_solid(L, protect(L, "scc.Solid:translated", [&] { return s.translated(d); }));
}
int solid_write(lua_State* L) {
  const Solid& s = self_solid(L);
  const char* path = luaL_checkstring(L, 2);
  protect(L, "scc.Solid:write", [&] { s.write(path); });
  return 0;
}
int solid_tostring(lua_State* L) {
  const Solid& s = self_solid(L);
  std::string d = "scc.Solid(" + s.describe() + ")";
  lua_pushlstring(L, d.data(), d.size());  // may raise only on out-of-memory
  return 1;
}
int solid_gc(lua_State* L) { return destroy_udata<Solid>(L, kSolid); }

const luaL_Reg kSolidMethods[] = {{"contains", solid_contains},
                                  {"distance", solid_distance},
                                  {"closest_point", solid_closest_point},
                                  {"bounds", solid_bounds},
                                  {"volume", solid_volume},
                                  {"translated", solid_translated},
                                  {"write", solid_write},
                                  {nullptr, nullptr}};
const luaL_Reg kSolidMeta[] = {{"__tostring", solid_tostring}, {"__gc", solid_gc}, {nullptr, nullptr}};

// ---- scc.Formwork methods ------------------------------------------------------------------------

int formwork_contains(lua_State* L) {
  const Formwork& f = check_udata<Formwork>(L, 1, kFormwork);
  lua_pushboolean(L, f.contains(point_arg(L, 2, "scc.Formwork:contains")));
  return 1;
}
// Lists of the parts: fw:cavity(), fw:openings(), fw:obstacles() return arrays of solids.
int push_solids(lua_State* L, const std::vector<Solid>& v) {
  lua_createtable(L, static_cast<int>(v.size()), 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    push_solid(L, v[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}
int formwork_cavity(lua_State* L) { return push_solids(L, check_udata<Formwork>(L, 1, kFormwork).cavity); }
int formwork_openings(lua_State* L) { return push_solids(L, check_udata<Formwork>(L, 1, kFormwork).openings); }
int formwork_obstacles(lua_State* L) { return push_solids(L, check_udata<Formwork>(L, 1, kFormwork).obstacles); }
int formwork_tostring(lua_State* L) {
  const Formwork& f = check_udata<Formwork>(L, 1, kFormwork);
  lua_pushfstring(L, "scc.Formwork(%d cavity solids, %d openings, %d obstacles)", static_cast<int>(f.cavity.size()),
                  static_cast<int>(f.openings.size()), static_cast<int>(f.obstacles.size()));
  return 1;
}
int formwork_gc(lua_State* L) { return destroy_udata<Formwork>(L, kFormwork); }

const luaL_Reg kFormworkMethods[] = {{"contains", formwork_contains},
                                     {"cavity", formwork_cavity},
                                     {"openings", formwork_openings},
                                     {"obstacles", formwork_obstacles},
                                     {nullptr, nullptr}};
const luaL_Reg kFormworkMeta[] = {{"__tostring", formwork_tostring}, {"__gc", formwork_gc}, {nullptr, nullptr}};

// ---- scc.Bars methods ------------------------------------------------------------------------------

int bars_len(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(check_udata<Bars>(L, 1, kBars).size()));
  return 1;
}
// bars:get(i) -> {a = {...}, b = {...}, radius = r}, 1-based.
int bars_get(lua_State* L) {
  const Bars& b = check_udata<Bars>(L, 1, kBars);
  lua_Integer i = luaL_checkinteger(L, 2);
  luaL_argcheck(L, i >= 1 && i <= static_cast<lua_Integer>(b.size()), 2, "index out of range");
  const Bar& bar = b[static_cast<std::size_t>(i - 1)];
  lua_createtable(L, 0, 3);
  push_vec3(L, bar.a), lua_setfield(L, -2, "a");
  push_vec3(L, bar.b), lua_setfield(L, -2, "b");
  lua_pushnumber(L, bar.radius), lua_setfield(L, -2, "radius");
  return 1;
}
int bars_tostring(lua_State* L) {
  const Bars& b = check_udata<Bars>(L, 1, kBars);
  lua_pushfstring(L, "scc.Bars(%d bars)", static_cast<int>(b.size()));
  return 1;
}
int bars_gc(lua_State* L) { return destroy_udata<Bars>(L, kBars); }

const luaL_Reg kBarsMethods[] = {{"get", bars_get}, {nullptr, nullptr}};
const luaL_Reg kBarsMeta[] = {
    {"__len", bars_len}, {"__tostring", bars_tostring}, {"__gc", bars_gc}, {nullptr, nullptr}};

const luaL_Reg kFunctions[] = {{"box", l_box},
                               {"open_box", l_open_box},
                               {"cylinder", l_cylinder},
                               {"frustum", l_frustum},
                               {"mesh", l_mesh},
                               {"formwork", l_formwork},
                               {"lbox", l_lbox},
                               {"rebar_rows", l_rebar_rows},
                               {"bar", l_bar},
                               {nullptr, nullptr}};

void register_type(lua_State* L, const char* name, const luaL_Reg* meta, const luaL_Reg* methods) {
  if (luaL_newmetatable(L, name)) {
    luaL_setfuncs(L, meta, 0);
    lua_newtable(L);
    luaL_setfuncs(L, methods, 0);
    lua_setfield(L, -2, "__index");
  }
  lua_pop(L, 1);
}

}  // namespace

void push_geometry(lua_State* L) {
  register_type(L, kSolid, kSolidMeta, kSolidMethods);
  register_type(L, kFormwork, kFormworkMeta, kFormworkMethods);
  register_type(L, kBars, kBarsMeta, kBarsMethods);
  luaL_newlib(L, kFunctions);
  add_aggregate_functions(L);
}

bool is_solid(lua_State* L, int idx) { return is_type(L, idx, kSolid); }

bool is_formwork(lua_State* L, int idx) {
  if (is_type(L, idx, kFormwork)) return true;
  if (!lua_istable(L, idx)) return false;
  lua_getfield(L, idx, "formwork");  // an L-box table
  bool ok = is_type(L, -1, kFormwork);
  lua_pop(L, 1);
  return ok;
}

namespace {
[[noreturn]] void arg_error(lua_State* L, int idx, const char* fname, const char* expectation) {
  char key[32];
  std::snprintf(key, sizeof key, "argument #%d", idx);
  type_error(L, fname, key, expectation, idx);
}
}  // namespace

Formwork check_formwork(lua_State* L, int idx, const char* fname) {
  idx = lua_absindex(L, idx);
  if (Formwork* f = test_udata<Formwork>(L, idx, kFormwork)) return *f;
  if (Solid* s = test_udata<Solid>(L, idx, kSolid)) return Formwork{{*s}, {}, {}};
  if (lua_istable(L, idx)) {
    lua_getfield(L, idx, "formwork");
    Formwork* f = test_udata<Formwork>(L, -1, kFormwork);
    lua_pop(L, 1);  // the table keeps the userdata alive
    if (f) return *f;
  }
  arg_error(L, idx, fname, "a formwork (formwork, open_box, lbox) or a solid");
}

Solid check_solid(lua_State* L, int idx, const char* fname) {
  if (Solid* s = test_udata<Solid>(L, idx, kSolid)) return *s;
  arg_error(L, idx, fname, "a solid (box, cylinder, frustum, mesh)");
}

std::vector<Bar> check_bars(lua_State* L, int idx, const char* fname) {
  idx = lua_absindex(L, idx);
  if (Bars* b = test_udata<Bars>(L, idx, kBars)) return *b;
  // An array of bar sets: validate all, then concatenate.
  if (!lua_istable(L, idx)) arg_error(L, idx, fname, "bars (rebar_rows, bar) or an array of them");
  int n = static_cast<int>(lua_rawlen(L, idx));
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, idx, i);
    bool ok = is_type(L, -1, kBars);
    lua_pop(L, 1);
    if (!ok) arg_error(L, idx, fname, "bars (rebar_rows, bar) or an array of them");
  }
  Bars out;
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, idx, i);
    const Bars& b = *test_udata<Bars>(L, -1, kBars);
    out.insert(out.end(), b.begin(), b.end());
    lua_pop(L, 1);
  }
  return out;
}

}  // namespace scc::lua
