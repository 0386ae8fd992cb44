// luaopen_scc: the module table of `require "scc"`.
//   scc.version, scc.scene{...}, scc.materials, scc.geometry, scc.param(name, default),
//   scc.param_list(name, default), scc.output_dir([name]), scc.clock(); scc.test, scc.expect,
//   scc.run_tests (bindings/lua/test.lua)
#include <lua.hpp>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "embedded_lua.hpp"
#include "lua_util.hpp"
#include "wrap_frame.hpp"
#include "wrap_geometry.hpp"
#include "wrap_scene.hpp"

#ifndef SCC_VERSION
#define SCC_VERSION "unknown"
#endif

namespace scc::lua {
namespace {

// scc.param(name [, default]): params[name] (the --set values of sccflow) or `default`. With a
// default, the value must have its type: numbers, strings (a number is given as its text) and
// booleans ("true"/"false", "1"/"0").
int l_param(lua_State* L) {
  const char* fname = "scc.param";
  if (lua_type(L, 1) != LUA_TSTRING) type_error(L, fname, "name", "a string", 1);
  const char* name = lua_tostring(L, 1);
  bool has_default = !lua_isnoneornil(L, 2);
  lua_settop(L, 2);
  int t = LUA_TNIL;
  if (lua_getglobal(L, "params") == LUA_TTABLE) t = lua_getfield(L, -1, name);
  else lua_pushnil(L);
  // value at 4
  if (t == LUA_TNIL) {
    lua_pushvalue(L, 2);
    return 1;
  }
  if (!has_default) return 1;
  int want = lua_type(L, 2);
  if (want == t) return 1;
  if (want == LUA_TSTRING && t == LUA_TNUMBER) {
    luaL_tolstring(L, 4, nullptr);
    return 1;
  }
  if (want == LUA_TBOOLEAN && t == LUA_TSTRING) {
    const char* s = lua_tostring(L, 4);
    if (std::strcmp(s, "true") == 0 || std::strcmp(s, "1") == 0) {
      lua_pushboolean(L, 1);
      return 1;
    }
    if (std::strcmp(s, "false") == 0 || std::strcmp(s, "0") == 0) {
      lua_pushboolean(L, 0);
      return 1;
    }
  }
  if (want == LUA_TBOOLEAN && t == LUA_TNUMBER && (lua_tonumber(L, 4) == 0 || lua_tonumber(L, 4) == 1)) {
    lua_pushboolean(L, lua_tonumber(L, 4) != 0);
    return 1;
  }
  char what[32];
  std::snprintf(what, sizeof what, "a %s", lua_typename(L, want));
  value_error(L, fname, name, what, 4);
}

// Appends the numbers of the comma-separated text `s` to the table at the top of the stack (`*n`
// counts them). Empty and blank items are skipped; any other item must parse as a Lua number
// (lua_stringtonumber, as tonumber: "5", "0.002", "1e-3"), or "<fname>: <key>: item <k>: expected
// a number, got "<item>"" is raised, k counting the comma-separated fields from 1.
void append_list_items(lua_State* L, const char* fname, const char* key, const char* s, lua_Integer* n) {
  for (int item = 1;; ++item) {
    const char* end = std::strchr(s, ',');
    std::size_t len = end ? static_cast<std::size_t>(end - s) : std::strlen(s);
    bool blank = true;
    for (std::size_t i = 0; i < len && blank; ++i) blank = std::isspace(static_cast<unsigned char>(s[i])) != 0;
    if (!blank) {
      lua_pushlstring(L, s, len);
      if (lua_stringtonumber(L, lua_tostring(L, -1)) == 0) {
        char what[160];
        std::snprintf(what, sizeof what, "%s: item %d", key, item);
        value_error(L, fname, what, "a number", -1);
      }
      lua_rawseti(L, -3, ++*n);
      lua_pop(L, 1);
    }
    if (!end) break;
    s = end + 1;
  }
}

// scc.param_list(name [, default]): a list of numbers as a new Lua array, from params[name] (the
// --set value: "0.001,0.002,0.004", or one number) or else from `default` (a string "a,b,c", a
// table of numbers, or one number); nil when neither is given. An item that is not a number
// raises "scc.param_list: <name>: item <k>: expected a number, got "<item>"" ("<name> (default)"
// when the default holds it).
int l_param_list(lua_State* L) {
  const char* fname = "scc.param_list";
  if (lua_type(L, 1) != LUA_TSTRING) type_error(L, fname, "name", "a string", 1);
  const char* name = lua_tostring(L, 1);
  lua_settop(L, 2);
  if (lua_getglobal(L, "params") == LUA_TTABLE) lua_getfield(L, -1, name);
  else lua_pushnil(L);
  // 1 name, 2 default, 3 params, 4 params[name]
  int src = lua_isnil(L, 4) ? 2 : 4;
  char key[128];
  std::snprintf(key, sizeof key, src == 2 ? "%.100s (default)" : "%.100s", name);
  int t = lua_type(L, src);
  if (t == LUA_TNIL) {
    lua_pushnil(L);
    return 1;
  }
  lua_newtable(L);  // 5: the list
  lua_Integer n = 0;
  if (t == LUA_TNUMBER) {
    lua_pushvalue(L, src);
    lua_rawseti(L, 5, ++n);
  } else if (t == LUA_TSTRING) {
    append_list_items(L, fname, key, lua_tostring(L, src), &n);
  } else if (t == LUA_TTABLE) {
    lua_Integer len = static_cast<lua_Integer>(lua_rawlen(L, src));
    for (lua_Integer i = 1; i <= len; ++i) {
      int it = lua_rawgeti(L, src, i);
      if (!(it == LUA_TNUMBER || (it == LUA_TSTRING && lua_stringtonumber(L, lua_tostring(L, -1)) != 0))) {
        char what[160];
        std::snprintf(what, sizeof what, "%s: item %lld", key, static_cast<long long>(i));
        value_error(L, fname, what, "a number", -1);
      }
      lua_rawseti(L, 5, ++n);
      if (it == LUA_TSTRING) lua_pop(L, 1);  // the string under its number
    }
  } else {
    value_error(L, fname, key, "a comma-separated list of numbers (a string, a table or a number)", src);
  }
  return 1;
}

// scc.output_dir([name]): the output directory (sccflow --out, default "out"), created if missing;
// with a name, the path of that file inside it.
int l_output_dir(lua_State* L) {
  const char* fname = "scc.output_dir";
  const char* file = nullptr;
  if (!lua_isnoneornil(L, 1)) {
    if (lua_type(L, 1) != LUA_TSTRING) type_error(L, fname, "name", "a string", 1);
    file = lua_tostring(L, 1);
  }
  const std::string& dir = run_settings().output_dir;
  char err[512] = "";
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) std::snprintf(err, sizeof err, "cannot create directory '%s': %s", dir.c_str(), ec.message().c_str());
  }
  if (err[0]) raise(L, fname, err);
  lua_pushstring(L, dir.c_str());
  if (file) {
    lua_pushliteral(L, "/");
    lua_pushvalue(L, 1);
    lua_concat(L, 3);
  }
  return 1;
}

// scc.clock(): wall-clock seconds from a steady clock (for timing; only differences mean anything).
int l_clock(lua_State* L) {
  using namespace std::chrono;
  lua_pushnumber(L, duration<double>(steady_clock::now().time_since_epoch()).count());
  return 1;
}

// Runs bindings/lua/test.lua with the module table at the top of the stack.
void add_test_functions(lua_State* L) {
  if (luaL_loadbufferx(L, kTestLua, std::strlen(kTestLua), "=[scc test.lua]", "t") != LUA_OK) lua_error(L);
  lua_pushvalue(L, -2);
  lua_call(L, 1, 0);
}

}  // namespace
}  // namespace scc::lua

extern "C" LUAMOD_API int luaopen_scc(lua_State* L) {
  lua_newtable(L);
  lua_pushliteral(L, SCC_VERSION);
  lua_setfield(L, -2, "version");
  scc::lua::register_scene(L);
  scc::lua::register_materials(L);
  scc::lua::push_geometry(L);
  lua_setfield(L, -2, "geometry");
  lua_pushcfunction(L, scc::lua::l_param);
  lua_setfield(L, -2, "param");
  lua_pushcfunction(L, scc::lua::l_param_list);
  lua_setfield(L, -2, "param_list");
  lua_pushcfunction(L, scc::lua::l_output_dir);
  lua_setfield(L, -2, "output_dir");
  lua_pushcfunction(L, scc::lua::l_clock);
  lua_setfield(L, -2, "clock");
  scc::lua::push_read_frame(L);
  lua_setfield(L, -2, "read_frame");
  scc::lua::add_test_functions(L);
  return 1;
}
