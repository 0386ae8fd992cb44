// The definition-struct registries (SCC_SCENE_PARAMETERS, SCC_RUN_PARAMETERS in scene.hpp) on the
// Lua side: one generic reader per table (scc.scene{}, scene:run{}), their allowed keys, and
// scc.parameters(), from which scripts/tools/doc_parameters.lua writes docs/scripting.md's tables.
#include <span>
#include <string>
#include <vector>

#include "lua_util.hpp"
#include "wrap_scene.hpp"

namespace scc::lua {
namespace {

// One registry value from t[key] by its C++ type; nil keeps v. Numbers are checked against the
// declared range here too, so that the message names the key as written (an alias); the engine
// checks everything again when the object is made (choices are left to it: same message).
void read_value(lua_State* L, int idx, const char* fname, const char* key, const Range& r, double& v) {
  v = get_number(L, idx, fname, key, v, r);
}
void read_value(lua_State* L, int idx, const char* fname, const char* key, const Range& r, int& v) {
  v = static_cast<int>(get_integer(L, idx, fname, key, v, r));
}
void read_value(lua_State* L, int idx, const char* fname, const char* key, const Range& r, long& v) {
  v = get_integer(L, idx, fname, key, v, r);
}
void read_value(lua_State* L, int idx, const char* fname, const char* key, const Range&, bool& v) {
  v = get_bool(L, idx, fname, key, v);
}
void read_value(lua_State* L, int idx, const char* fname, const char* key, const Range&, std::string& v) {
  v = get_string(L, idx, fname, key, v);
}
void read_value(lua_State* L, int idx, const char* fname, const char* key, const Range&, Vec3& v) {
  v = get_vec3(L, idx, fname, key, v);
}

void push_value(lua_State* L, double v) { lua_pushnumber(L, v); }
void push_value(lua_State* L, int v) { lua_pushinteger(L, v); }
void push_value(lua_State* L, long v) { lua_pushinteger(L, v); }
void push_value(lua_State* L, bool v) { lua_pushboolean(L, v); }
void push_value(lua_State* L, const std::string& v) { lua_pushstring(L, v.c_str()); }
void push_value(lua_State* L, const Vec3& v) { push_vec3(L, v, 3); }

// What a definition table of Def may hold: its parameters, their aliases and the binding's keys.
// Built once (a static: nothing a long jump could skip). Registry keys are string literals.
template <class Def>
std::span<const char* const> allowed_keys(std::span<const ParamAlias> aliases, std::span<const LuaKey> extra) {
  static const std::vector<const char*> keys = [&] {
    std::vector<const char*> k;
    for (const ParamInfo& p : Def::registry()) k.push_back(p.key.data());
    for (const ParamAlias& a : aliases) k.push_back(a.alias.data());
    for (const LuaKey& e : extra) k.push_back(e.key);
    return k;
  }();
  return keys;
}

template <class Def>
void read_def(lua_State* L, int idx, const char* fname, Def& d, std::span<const ParamAlias> aliases,
              std::span<const LuaKey> extra) {
  idx = lua_absindex(L, idx);
  check_def_table(L, idx, fname, allowed_keys<Def>(aliases, extra));
  Def::visit(d, [&](const ParamInfo& p, auto& v) { read_value(L, idx, fname, p.key.data(), p.allowed.range, v); });
  for (const ParamAlias& a : aliases)  // an alias given wins over the key (as it always did)
    Def::visit(d, [&](const ParamInfo& p, auto& v) {
      if (p.key == a.key) read_value(L, idx, fname, a.alias.data(), p.allowed.range, v);
    });
}

// Pushes the list { {key =, type =, default =, unit =, allowed =, doc =, aliases = {...}}, ... }
// of Def's parameters, then the binding's keys (their default as text, binding = true).
template <class Def>
void push_keys(lua_State* L, std::span<const ParamAlias> aliases, std::span<const LuaKey> extra) {
  lua_newtable(L);
  lua_Integer n = 0;
  const Def defaults{};
  Def::visit(defaults, [&](const ParamInfo& p, const auto& v) {
    lua_createtable(L, 0, 7);
    lua_pushlstring(L, p.key.data(), p.key.size());
    lua_setfield(L, -2, "key");
    const std::string_view type = type_name(p.type);
    lua_pushlstring(L, type.data(), type.size());
    lua_setfield(L, -2, "type");
    push_value(L, v);
    lua_setfield(L, -2, "default");
    lua_pushlstring(L, p.unit.data(), p.unit.size());
    lua_setfield(L, -2, "unit");
    lua_pushstring(L, p.describe_allowed().c_str());  // a temporary: pushing copies it
    lua_setfield(L, -2, "allowed");
    lua_pushlstring(L, p.doc.data(), p.doc.size());
    lua_setfield(L, -2, "doc");
    lua_newtable(L);
    lua_Integer k = 0;
    for (const ParamAlias& a : aliases)
      if (a.key == p.key) {
        lua_pushlstring(L, a.alias.data(), a.alias.size());
        lua_rawseti(L, -2, ++k);
      }
    lua_setfield(L, -2, "aliases");
    lua_rawseti(L, -2, ++n);
  });
  for (const LuaKey& e : extra) {
    lua_createtable(L, 0, 7);
    set_string(L, "key", e.key);
    set_string(L, "type", e.type);
    set_string(L, "default", e.default_text);
    set_string(L, "unit", e.unit);
    set_string(L, "allowed", "");
    set_string(L, "doc", e.doc);
    lua_newtable(L);
    lua_setfield(L, -2, "aliases");
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, "binding");
    lua_rawseti(L, -2, ++n);
  }
}

}  // namespace

void read_parameters(lua_State* L, int idx, const char* fname, SceneDef& d) {
  read_def(L, idx, fname, d, kSceneAliases, kSceneLuaKeys);
}

void read_parameters(lua_State* L, int idx, const char* fname, RunDef& d) {
  read_def(L, idx, fname, d, kRunAliases, kRunLuaKeys);
}

int l_parameters(lua_State* L) {
  lua_createtable(L, 0, 2);
  push_keys<SceneDef>(L, kSceneAliases, kSceneLuaKeys);
  lua_setfield(L, -2, "scene");
  push_keys<RunDef>(L, kRunAliases, kRunLuaKeys);
  lua_setfield(L, -2, "run");
  return 1;
}

}  // namespace scc::lua
