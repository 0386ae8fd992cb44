// scc.geometry.aggregate_metrics(offsets, l0): the shape metrics of a numerical CA particle
// (geometry/aggregate.hpp) for the Lua shape libraries (scripts/scc/aggregates/, docs/aggregates.md).
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "lua_util.hpp"
#include "scc/geometry/aggregate.hpp"
#include "wrap_geometry.hpp"

namespace scc::lua {

namespace {

constexpr const char* kName = "scc.geometry.aggregate_metrics";

// offsets: an array of {i, j[, k]} integer lattice steps. Validated in full before the vector (in
// scratch storage, so a later error cannot leak it) is filled.
int l_aggregate_metrics(lua_State* L) {
  if (!lua_istable(L, 1)) type_error(L, kName, "offsets", "an array of {i, j, k} integer lattice offsets", 1);
  const double l0 = luaL_checknumber(L, 2);
  if (!(l0 > 0) || !std::isfinite(l0)) {
    char got[64];
    std::snprintf(got, sizeof got, "%g", l0);
    field_error(L, kName, "l0", "> 0 (m)", got);
  }
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, 1));
  if (n == 0) field_error(L, kName, "offsets", "at least one {i, j, k} offset", "an empty table");
  auto& cells = scratch<std::vector<std::array<int, 3>>>(L);
  cells.reserve(static_cast<std::size_t>(n));
  for (lua_Integer e = 1; e <= n; ++e) {
    char key[48];
    std::snprintf(key, sizeof key, "offsets[%lld]", static_cast<long long>(e));
    if (lua_rawgeti(L, 1, e) != LUA_TTABLE) type_error(L, kName, key, "a table {i, j, k} of integers", -1);
    const lua_Integer m = static_cast<lua_Integer>(lua_rawlen(L, -1));
    if (m != 2 && m != 3) {
      char got[48];
      std::snprintf(got, sizeof got, "%lld numbers", static_cast<long long>(m));
      field_error(L, kName, key, "2 or 3 integers", got);
    }
    std::array<int, 3> c{0, 0, 0};
    for (lua_Integer k = 1; k <= m; ++k) {
      lua_rawgeti(L, -1, k);
      int isint = 0;
      const lua_Integer v = lua_tointegerx(L, -1, &isint);
      if (!isint || v < -1000000 || v > 1000000) {
        char got[64];
        if (lua_type(L, -1) == LUA_TNUMBER) std::snprintf(got, sizeof got, "%g", lua_tonumber(L, -1));
        else std::snprintf(got, sizeof got, "%s", luaL_typename(L, -1));
        field_error(L, kName, key, "integer lattice steps (offsets in units of l0)", got);
      }
      c[k - 1] = static_cast<int>(v);
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
    cells.push_back(c);
  }
  auto m = protect(L, kName, [&] { return geometry::aggregate_metrics(cells, l0); });
  lua_createtable(L, 0, 11);
  set_integer(L, "particles", m.particles);
  set_number(L, "volume", m.volume);
  set_number(L, "surface", m.surface);
  set_number(L, "length", m.length);
  set_number(L, "breadth", m.breadth);
  set_number(L, "short_axis", m.breadth);
  set_number(L, "thickness", m.thickness);
  set_number(L, "specific_surface", m.specific_surface);
  set_number(L, "shape_index", m.shape_index);
  set_number(L, "hull_volume", m.hull_volume);
  set_number(L, "hull_surface", m.hull_surface);
  return 1;
}

}  // namespace

void add_aggregate_functions(lua_State* L) {
  lua_pushcfunction(L, l_aggregate_metrics);
  lua_setfield(L, -2, "aggregate_metrics");
}

}  // namespace scc::lua
