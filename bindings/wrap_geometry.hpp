#pragma once
// Lua side of the geometry library: the table scc.geometry and its userdata types.
#include <lua.hpp>

#include "scc/geometry/formwork.hpp"

namespace scc::lua {

// Pushes the table scc.geometry (box, open_box, cylinder, frustum, mesh, lbox, rebar_rows, ...).
void push_geometry(lua_State* L);

// For the scene bindings: read a formwork or solid argument (raises a Lua argument error naming
// `fname` and the argument otherwise). A Solid passed where a formwork is wanted is a closed box
// of walls around it.
geometry::Formwork check_formwork(lua_State* L, int idx, const char* fname);
geometry::Solid check_solid(lua_State* L, int idx, const char* fname);
std::vector<geometry::Bar> check_bars(lua_State* L, int idx, const char* fname);
bool is_solid(lua_State* L, int idx);
bool is_formwork(lua_State* L, int idx);

// Sets scc.geometry.aggregate_metrics into the table at the top of the stack (wrap_aggregate.cpp).
void add_aggregate_functions(lua_State* L);

}  // namespace scc::lua
