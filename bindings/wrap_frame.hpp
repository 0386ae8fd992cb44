#pragma once
#include <lua.hpp>

namespace scc::lua {
// Pushes scc.read_frame (wrap_frame.cpp).
void push_read_frame(lua_State* L);
}  // namespace scc::lua
