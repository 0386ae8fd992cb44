#pragma once
// Lua side of scc::Scene: scc.scene{...}, its methods (material, walls, fill, run, probes, ...),
// the material-law readers and the run settings the sccflow program imposes on every script.
#include <lua.hpp>

#include <string>
#include <utility>
#include <vector>

#include "scc/rheology/law.hpp"
#include "scc/sim/scene.hpp"

namespace scc::lua {

// Process-wide settings that sccflow sets before a script runs (defaults when the module is loaded
// by a stock lua5.4 interpreter).
struct RunSettings {
  long max_steps = -1;           // >= 0: caps the steps of every scene:run (--max-steps)
  bool quiet = false;            // true: no progress line (--quiet)
  int threads = 0;               // > 0: overrides SceneDef::threads (--threads)
  std::string output_dir = "out";  // scc.output_dir() (--out)
  std::string case_name;         // default RunDef::case_name (the script's file name)
  std::vector<std::pair<std::string, std::string>> parameters;  // --set name=value, into run metadata
};
RunSettings& run_settings();

// Adds scc.scene to the module table at the top of the stack and registers the scene metatable.
void register_scene(lua_State* L);

// Adds scc.materials (paper parameter sets as Lua tables) to the module table at the top.
void register_materials(lua_State* L);

// Like type_error (lua_util.hpp), but `got` shows numbers and strings by value ("got \"sticky\"").
[[noreturn]] void value_error(lua_State* L, const char* fname, const char* key, const char* expectation, int idx);

// Reads scene:material's definition table at `idx` into a MaterialDef (raises a Lua error naming
// `fname` and the key on bad input). The caller owns `out` in Lua-managed memory (see wrap_scene.cpp).
void read_material(lua_State* L, int idx, const char* fname, MaterialDef& out);

}  // namespace scc::lua
