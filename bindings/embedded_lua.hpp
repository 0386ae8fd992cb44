#pragma once
// Lua sources compiled into the module (generated from bindings/lua/*.lua at configure time).

namespace scc::lua {
// bindings/lua/test.lua: scc.test, scc.expect, scc.run_tests. A chunk that takes the module table.
extern const char* const kTestLua;
}  // namespace scc::lua
