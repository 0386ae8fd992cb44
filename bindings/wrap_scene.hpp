#pragma once
// Lua side of scc::Scene, one file per Lua type, each with small functions and a luaL_Reg table
// (LÖVE's wrap_<Type>.cpp):
//   wrap_scene.cpp       scc.scene{...}, the scene userdata "scc.scene", fluid and rigid bodies
//   wrap_material.cpp    scene:material and the material handle (userdata "scc.material")
//   wrap_wall.cpp        scene:walls / solid_wall / rebars / moving_wall, the wall handle "scc.wall"
//   wrap_run.cpp         scene:initialize / step / run, the probe series of a run, time, n0
//   wrap_fields.cpp      scene:field and the probes that read particle fields
//   wrap_parameters.cpp  the SceneDef / RunDef registries in Lua: readers, keys, scc.parameters()
//   wrap_casting.cpp     scene:inlet / set_inlet / outlet / remove_wall / casting / unfilled
//   wrap_materials.cpp   scc.materials (the paper's parameter sets) and the material-law readers
//
// Long jumps: Lua errors are C long jumps. Every C++ value a method builds (definition structs,
// geometry handles, particle arrays) lives in a "scratch" userdata on the Lua stack whose __gc
// destroys it, so a Lua error raised while reading a table skips no destructor. Engine calls run
// inside protect() (lua_util.hpp), which turns a C++ exception into a Lua error after its catch
// block. Lua callbacks called by the engine (wall motion, on_step, probe columns) go through
// lua_pcall and come back as CallbackError exceptions, so they unwind through the engine normally.
#include <lua.hpp>

#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lua_util.hpp"
#include "scc/core/error.hpp"
#include "scc/geometry/formwork.hpp"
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
  std::string restart;           // default RunDef::restart (--restart FILE)
  std::vector<std::pair<std::string, std::string>> parameters;  // --set name=value, into run metadata
  std::vector<std::pair<std::string, std::string>> scene;  // --scene key=value: over every scc.scene{}
};
RunSettings& run_settings();

// Adds scc.scene and scc.parameters to the module table at the top of the stack and registers the
// metatables of the scene, material and wall userdata.
void register_scene(lua_State* L);

// Adds scc.materials (paper parameter sets as Lua tables) to the module table at the top.
void register_materials(lua_State* L);

// Like type_error (lua_util.hpp), but `got` shows numbers and strings by value ("got \"sticky\"").
[[noreturn]] void value_error(lua_State* L, const char* fname, const char* key, const char* expectation, int idx);

// Reads scene:material's definition table at `idx` into a MaterialDef (raises a Lua error naming
// `fname` and the key on bad input). The caller owns `out` in Lua-managed memory (a scratch).
void read_material(lua_State* L, int idx, const char* fname, MaterialDef& out);

// ---- shared by the wrap_*.cpp files of the scene ---------------------------------------------------
inline constexpr const char* kSceneMeta = "scc.scene";

// An error from a Lua callback run by the engine: the Lua message as it is.
struct CallbackError : Error {
  using Error::Error;
};

// The scene userdata.
struct SceneBox {
  std::unique_ptr<Scene> scene;
  Vec3 origin{0, 0, 0};       // lattice origin for walls and fills
  lua_State* L = nullptr;     // thread of the method now running (Lua callbacks run on it)
  std::vector<int> refs;      // registry references of wall-motion functions
  bool busy = false;          // inside step/run: callbacks may only read
  int unnamed_walls = 0;
};

// Argument 1 as an open scene ("<fname>: self: expected a scene, got table (call it as
// scene:method(...))"); records L as the thread callbacks run on.
SceneBox& check_scene(lua_State* L, const char* fname);
// Raises if the scene is inside step/run (a callback may read the scene, not change it).
void check_idle(lua_State* L, const SceneBox& box, const char* fname);
geometry::Lattice lattice_of(const SceneBox& box);
inline int dim_of(const SceneBox& box) { return box.scene->def().dim; }
// Argument idx as a definition table: nil/none becomes an empty table in that slot.
void opt_table(lua_State* L, int idx);

// A material given as its handle (scene:material) or its name -> material id. A plain table is
// rejected ("<fname>: material: expected a material (from scene:material) or its name, got table").
int material_arg(lua_State* L, SceneBox& box, int idx, const char* fname);
// A wall given as its handle, its name or its id -> wall id.
int wall_arg(lua_State* L, SceneBox& box, int idx, const char* fname);
// The name at idx: a string, or the `name` of a Handle userdata (metatable `meta`); else nullptr.
template <class Handle>
const char* handle_name(lua_State* L, int idx, const char* meta) {
  if (lua_type(L, idx) == LUA_TSTRING) return lua_tostring(L, idx);
  if (auto* h = test_udata<Handle>(L, idx, meta)) return h->name.c_str();
  return nullptr;
}
// id = lookup(name) of a named material or wall; < 0 raises "<fname>: <key>: expected <what>, got
// '<name>'".
template <class Lookup>
int id_of(lua_State* L, const char* fname, const char* key, const char* name, const char* what, Lookup&& lookup) {
  const int id = protect(L, fname, [&] { return lookup(name); });
  if (id < 0) {
    char got[160];
    std::snprintf(got, sizeof got, "'%s'", name);
    field_error(L, fname, key, what, got);
  }
  return id;
}

// Marks the scene busy for the lifetime of a step/run (also on the error path: destroyed by
// protect's unwinding, before the Lua error is raised).
struct BusyGuard {
  SceneBox& box;
  explicit BusyGuard(SceneBox& b) : box(b) { box.busy = true; }
  ~BusyGuard() { box.busy = false; }
};

// Positions at stack index idx: {{x,y,z}, ...} or the flat {x1,y1,z1, x2,...}, into pts.
void read_positions(lua_State* L, int idx, const char* fname, SceneBox& box, std::vector<Vec3>& pts);
// Calls the function in registry slot `ref` with t on box's thread; returns its 2 or 3 numbers
// (a CallbackError names `what` on a bad result).
Vec3 call_vector_fn(SceneBox* box, int ref, double t, const char* what);

// The scene methods of each file: add_*_methods(L) sets them into the method table at the top of
// the stack and registers the file's own metatables.
void add_material_methods(lua_State* L);
void add_wall_methods(lua_State* L);
void add_run_methods(lua_State* L);
void add_field_methods(lua_State* L);
void add_casting_methods(lua_State* L);  // wrap_casting.cpp: inlets, outlets, remove_wall, unfilled

// ---- parameters (wrap_parameters.cpp) --------------------------------------------------------------
// A key read by the bindings themselves, not a definition-struct parameter (origin, periodic,
// on_step, probes, ...): declared once where it is read, for the key check and the docs.
struct LuaKey {
  const char* key;
  const char* type;          // "vector", "table", "function", ...
  const char* default_text;  // as the docs show it
  const char* unit;
  const char* doc;
};
extern const LuaKey kSceneLuaKeys[2];  // wrap_scene.cpp
extern const LuaKey kRunLuaKeys[4];    // wrap_run.cpp

// The definition table at idx: unknown keys rejected (registry keys, aliases and the LuaKeys are
// allowed), then every registry parameter read by its type and range (nil keeps the value in `d`),
// then the aliases. The engine checks the same declarations again (check_parameters); cross-field
// rules (dt_min <= dt_max) and choices are only checked there, with the same message format.
void read_parameters(lua_State* L, int idx, const char* fname, SceneDef& d);
void read_parameters(lua_State* L, int idx, const char* fname, RunDef& d);
// scc.parameters() -> { scene = {...}, run = {...} }: every key with type, default, unit, allowed
// values, doc and aliases (scripts/tools/doc_parameters.lua makes docs/scripting.md's tables).
int l_parameters(lua_State* L);

}  // namespace scc::lua
