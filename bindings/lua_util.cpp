#include "lua_util.hpp"

#include <cstdio>
#include <cstring>

#include "scc/core/error.hpp"

namespace scc::lua {
namespace {

// Fixed-size text (trivially destructible, so a long jump over it is harmless).
struct Text {
  char s[160];
};
Text text(const std::string& v) {
  Text t;
  std::snprintf(t.s, sizeof t.s, "%s", v.c_str());
  return t;
}

// Describes the value at idx for a "got ..." part: numbers and strings by value, others by type.
std::string describe_value(lua_State* L, int idx) {
  int t = lua_type(L, idx);
  if (t == LUA_TNUMBER) return format_number(lua_tonumber(L, idx));
  if (t == LUA_TSTRING) {
    const char* s = lua_tostring(L, idx);
    char buf[80];
    std::snprintf(buf, sizeof buf, "\"%.60s\"", s);
    return buf;
  }
  return lua_typename(L, t);
}

// Pushes t[key]; returns the type.
int get_field(lua_State* L, int idx, const char* key) { return lua_getfield(L, idx, key); }

// Raises with message text built in a stack buffer (no destructor is skipped by the long jump).
[[noreturn]] void raise_buffer(lua_State* L, const char* text) {
  luaL_error(L, "%s", text);
  __builtin_unreachable();
}

}  // namespace

void field_error(lua_State* L, const char* fname, const char* key, const char* expectation, const char* got) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s: %s: expected %s, got %s", fname, key, expectation, got);
  raise_buffer(L, buf);
}

void type_error(lua_State* L, const char* fname, const char* key, const char* expectation, int idx) {
  field_error(L, fname, key, expectation, luaL_typename(L, idx));
}

void raise(lua_State* L, const char* fname, const char* message) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s: %s", fname, message);
  raise_buffer(L, buf);
}

void check_def_table(lua_State* L, int idx, const char* fname, std::initializer_list<const char*> allowed) {
  check_def_table(L, idx, fname, std::span<const char* const>(allowed.begin(), allowed.size()));
}

void check_def_table(lua_State* L, int idx, const char* fname, std::span<const char* const> allowed) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s: expected a definition table, got %s", fname, luaL_typename(L, idx));
    raise_buffer(L, buf);
  }
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    // key at -2, value at -1
    bool ok = false;
    char keybuf[128] = "?";
    if (lua_type(L, -2) == LUA_TSTRING) {
      const char* k = lua_tostring(L, -2);
      std::snprintf(keybuf, sizeof keybuf, "'%s'", k);
      for (const char* a : allowed)
        if (std::strcmp(a, k) == 0) ok = true;
    } else {
      std::snprintf(keybuf, sizeof keybuf, "of type %s", luaL_typename(L, -2));
    }
    if (!ok) {
      char list[1024] = "";
      size_t used = 0;
      for (const char* a : allowed) {
        int w = std::snprintf(list + used, sizeof list - used, "%s%s", used ? ", " : "", a);
        if (w < 0 || used + static_cast<size_t>(w) >= sizeof list) break;
        used += static_cast<size_t>(w);
      }
      char buf[1536];
      std::snprintf(buf, sizeof buf, "%s: unknown key %s (allowed: %s)", fname, keybuf, list);
      raise_buffer(L, buf);
    }
    lua_pop(L, 1);
  }
}

bool has_field(lua_State* L, int idx, const char* key) {
  int t = get_field(L, idx, key);
  lua_pop(L, 1);
  return t != LUA_TNIL;
}

namespace {
double read_number(lua_State* L, const char* fname, const char* key, Range range) {
  // value at -1
  if (lua_type(L, -1) != LUA_TNUMBER) type_error(L, fname, key, "a number", -1);
  double v = lua_tonumber(L, -1);
  if (!std::isfinite(v) || !range.contains(v)) {
    Text got = text(format_number(v)), want = text(std::isfinite(v) ? range.describe() : "a finite number");
    field_error(L, fname, key, want.s, got.s);
  }
  lua_pop(L, 1);
  return v;
}
long read_integer(lua_State* L, const char* fname, const char* key, Range range) {
  if (!lua_isinteger(L, -1)) {
    if (lua_type(L, -1) == LUA_TNUMBER) {
      double d = lua_tonumber(L, -1);
      if (d != std::floor(d) || !std::isfinite(d)) {
        Text got = text(format_number(d));
        field_error(L, fname, key, "an integer", got.s);
      }
    } else {
      type_error(L, fname, key, "an integer", -1);
    }
  }
  double v = lua_tonumber(L, -1);
  if (!range.contains(v)) {
    Text got = text(format_number(v)), want = text(range.describe());
    field_error(L, fname, key, want.s, got.s);
  }
  lua_pop(L, 1);
  return static_cast<long>(v);
}
std::string read_string(lua_State* L, const char* fname, const char* key,
                        std::initializer_list<const char*> choices) {
  if (lua_type(L, -1) != LUA_TSTRING) type_error(L, fname, key, "a string", -1);
  const char* s = lua_tostring(L, -1);
  if (choices.size() > 0) {
    bool ok = false;
    for (const char* c : choices)
      if (std::strcmp(c, s) == 0) ok = true;
    if (!ok) {
      char list[512] = "one of ";
      size_t used = std::strlen(list);
      bool first = true;
      for (const char* c : choices) {
        int w = std::snprintf(list + used, sizeof list - used, "%s\"%s\"", first ? "" : ", ", c);
        if (w < 0 || used + static_cast<size_t>(w) >= sizeof list) break;
        used += static_cast<size_t>(w);
        first = false;
      }
      Text got = text(describe_value(L, -1));
      field_error(L, fname, key, list, got.s);
    }
  }
  std::string out = s;  // copied before any further call that could raise
  lua_pop(L, 1);
  return out;
}
}  // namespace

double get_number(lua_State* L, int idx, const char* fname, const char* key, double def, Range range) {
  if (get_field(L, idx, key) == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  return read_number(L, fname, key, range);
}

double need_number(lua_State* L, int idx, const char* fname, const char* key, Range range) {
  get_field(L, idx, key);
  return read_number(L, fname, key, range);
}

long get_integer(lua_State* L, int idx, const char* fname, const char* key, long def, Range range) {
  if (get_field(L, idx, key) == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  return read_integer(L, fname, key, range);
}

long need_integer(lua_State* L, int idx, const char* fname, const char* key, Range range) {
  get_field(L, idx, key);
  return read_integer(L, fname, key, range);
}

bool get_bool(lua_State* L, int idx, const char* fname, const char* key, bool def) {
  int t = get_field(L, idx, key);
  if (t == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  if (t != LUA_TBOOLEAN) type_error(L, fname, key, "a boolean", -1);
  bool v = lua_toboolean(L, -1);
  lua_pop(L, 1);
  return v;
}

std::string get_string(lua_State* L, int idx, const char* fname, const char* key, const std::string& def,
                       std::initializer_list<const char*> choices) {
  if (get_field(L, idx, key) == LUA_TNIL) {
    lua_pop(L, 1);
    return def;
  }
  return read_string(L, fname, key, choices);
}

std::string need_string(lua_State* L, int idx, const char* fname, const char* key,
                        std::initializer_list<const char*> choices) {
  get_field(L, idx, key);
  return read_string(L, fname, key, choices);
}

Vec3 to_vec3(lua_State* L, int idx, const char* fname, const char* key, int* count, double z2d) {
  idx = lua_absindex(L, idx);
  const char* what = "a table of 2 or 3 numbers";
  if (!lua_istable(L, idx)) type_error(L, fname, key, what, idx);
  lua_Integer n = luaL_len(L, idx);
  if (n != 2 && n != 3) {
    char got[64];
    std::snprintf(got, sizeof got, "a table of %lld values", static_cast<long long>(n));
    field_error(L, fname, key, what, got);
  }
  Vec3 v(0, 0, z2d);
  for (int i = 1; i <= n; ++i) {
    lua_geti(L, idx, i);
    if (lua_type(L, -1) != LUA_TNUMBER) {
      char got[128];
      std::snprintf(got, sizeof got, "%s at [%d]", luaL_typename(L, -1), i);
      field_error(L, fname, key, what, got);
    }
    double x = lua_tonumber(L, -1);
    if (!std::isfinite(x)) {
      Text got = text(format_number(x));
      field_error(L, fname, key, "finite numbers", got.s);
    }
    v[i - 1] = x;
    lua_pop(L, 1);
  }
  if (count) *count = static_cast<int>(n);
  return v;
}

Vec3 get_vec3(lua_State* L, int idx, const char* fname, const char* key, const Vec3& def, int* count,
              double z2d) {
  idx = lua_absindex(L, idx);
  if (get_field(L, idx, key) == LUA_TNIL) {
    lua_pop(L, 1);
    if (count) *count = 0;
    return def;
  }
  Vec3 v = to_vec3(L, -1, fname, key, count, z2d);
  lua_pop(L, 1);
  return v;
}

Vec3 need_vec3(lua_State* L, int idx, const char* fname, const char* key, int* count, double z2d) {
  idx = lua_absindex(L, idx);
  get_field(L, idx, key);
  Vec3 v = to_vec3(L, -1, fname, key, count, z2d);
  lua_pop(L, 1);
  return v;
}

void push_vec3(lua_State* L, const Vec3& v, int n) {
  lua_createtable(L, n, 0);
  for (int i = 0; i < n; ++i) {
    lua_pushnumber(L, v[i]);
    lua_rawseti(L, -2, i + 1);
  }
}

void push_aabb(lua_State* L, const Aabb& box, int n) {
  lua_createtable(L, 0, 2);
  push_vec3(L, box.lo, n);
  lua_setfield(L, -2, "min");
  push_vec3(L, box.hi, n);
  lua_setfield(L, -2, "max");
}

void set_number(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}
void set_integer(lua_State* L, const char* key, lua_Integer v) {
  lua_pushinteger(L, v);
  lua_setfield(L, -2, key);
}
void set_string(lua_State* L, const char* key, const char* v) {
  lua_pushstring(L, v);
  lua_setfield(L, -2, key);
}

void add_methods(lua_State* L, const luaL_Reg* methods, const char* meta, const luaL_Reg* metamethods) {
  luaL_setfuncs(L, methods, 0);
  if (!meta) return;
  if (luaL_newmetatable(L, meta)) luaL_setfuncs(L, metamethods, 0);
  lua_pop(L, 1);
}

namespace {
int scratch_gc(lua_State* L) {
  void* p = lua_touserdata(L, 1);
  auto destroy = *static_cast<void (**)(void*)>(p);
  if (destroy) destroy(p);
  *static_cast<void (**)(void*)>(p) = nullptr;
  return 0;
}
}  // namespace

void set_scratch_metatable(lua_State* L) {
  if (luaL_newmetatable(L, "scc.scratch")) {
    lua_pushcfunction(L, scratch_gc);
    lua_setfield(L, -2, "__gc");
  }
  lua_setmetatable(L, -2);
}

}  // namespace scc::lua
