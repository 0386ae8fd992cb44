#pragma once
// Small helpers shared by the binding files: reading Lua definition tables into C++ values with
// errors that name the function, the key and what was expected, userdata with named metatables,
// and turning C++ exceptions into Lua errors safely.
//
// Error format (every helper): "<fname>: <key>: expected <what>, got <value or type>", raised with
// the script position in front (luaL_where), e.g.
//   scc.geometry.box: min: expected a table of 2 or 3 numbers, got string
//   scc.geometry.cylinder: radius: expected > 0, got -1
// Lua errors long-jump (Debian's Lua is C-built): no helper that may raise is called while a C++
// object with a destructor that matters lives in the same frame; see protect().
#include <lua.hpp>

#include <cmath>
#include <initializer_list>
#include <new>
#include <span>
#include <string>
#include <utility>

#include "scc/core/parameters.hpp"
#include "scc/core/types.hpp"

namespace scc::lua {

// Allowed values of a number (the engine's type, scc/core/parameters.hpp): Range::positive(),
// Range::closed(a, b), ...; messages take their text from it ("> 0", "in [0, 1]").
using Range = scc::Range;

// Raises "<fname>: <key>: expected <expectation>, got <got>". Never returns.
[[noreturn]] void field_error(lua_State* L, const char* fname, const char* key, const char* expectation,
                              const char* got);
// Same, with `got` = the Lua type name of the value at `idx` ("got string").
[[noreturn]] void type_error(lua_State* L, const char* fname, const char* key, const char* expectation,
                             int idx);
// Raises "<fname>: <message>". Never returns.
[[noreturn]] void raise(lua_State* L, const char* fname, const char* message);

// Argument `idx` must be a table whose keys are all strings from `allowed` (catches typos):
// "<fname>: unknown key 'radus' (allowed: a, b, radius)". Also raises if the argument is not a table.
void check_def_table(lua_State* L, int idx, const char* fname, std::initializer_list<const char*> allowed);
void check_def_table(lua_State* L, int idx, const char* fname, std::span<const char* const> allowed);
// True if t[key] (t at idx) is not nil.
bool has_field(lua_State* L, int idx, const char* key);

// Fields of the table at `idx`. get_*: optional (nil gives the default); need_*: required
// ("<fname>: <key>: expected a number, got nil").
double get_number(lua_State* L, int idx, const char* fname, const char* key, double def,
                  Range range = Range::any());
double need_number(lua_State* L, int idx, const char* fname, const char* key, Range range = Range::any());
long get_integer(lua_State* L, int idx, const char* fname, const char* key, long def,
                 Range range = Range::any());
long need_integer(lua_State* L, int idx, const char* fname, const char* key, Range range = Range::any());
bool get_bool(lua_State* L, int idx, const char* fname, const char* key, bool def);
// `choices` empty = any string; else one of them ("expected one of "cg", "cholmod", got "x"").
std::string get_string(lua_State* L, int idx, const char* fname, const char* key, const std::string& def,
                       std::initializer_list<const char*> choices = {});
std::string need_string(lua_State* L, int idx, const char* fname, const char* key,
                        std::initializer_list<const char*> choices = {});
// A vector as a table of 2 or 3 numbers ({x, y} gives z = `z2d`). `count`, if given, receives 2 or 3.
Vec3 get_vec3(lua_State* L, int idx, const char* fname, const char* key, const Vec3& def, int* count = nullptr,
              double z2d = 0);
Vec3 need_vec3(lua_State* L, int idx, const char* fname, const char* key, int* count = nullptr, double z2d = 0);
// The value at stack index `idx` itself (not a field) as a vector; `key` only names it in errors.
Vec3 to_vec3(lua_State* L, int idx, const char* fname, const char* key, int* count = nullptr, double z2d = 0);

// Pushes {x, y, z} (or {x, y} if n == 2).
void push_vec3(lua_State* L, const Vec3& v, int n = 3);
// Pushes {min = {...}, max = {...}}.
void push_aabb(lua_State* L, const Aabb& box, int n = 3);
// t[key] = v for the table at the top of the stack.
void set_number(lua_State* L, const char* key, double v);
void set_integer(lua_State* L, const char* key, lua_Integer v);
void set_string(lua_State* L, const char* key, const char* v);

// ---- userdata holding a C++ value, with a named metatable -------------------------------------
// The metatable must exist (luaL_newmetatable at module load). __gc should call destroy_udata<T>.
template <class T>
T* push_udata(lua_State* L, const char* metatable, T value) {
  void* mem = lua_newuserdatauv(L, sizeof(T), 0);
  T* obj = new (mem) T(std::move(value));
  luaL_setmetatable(L, metatable);
  return obj;
}
template <class T>
T& check_udata(lua_State* L, int idx, const char* metatable) {
  return *static_cast<T*>(luaL_checkudata(L, idx, metatable));
}
template <class T>
T* test_udata(lua_State* L, int idx, const char* metatable) {
  return static_cast<T*>(luaL_testudata(L, idx, metatable));
}
template <class T>
int destroy_udata(lua_State* L, const char* metatable) {
  static_cast<T*>(luaL_checkudata(L, 1, metatable))->~T();
  return 0;
}

// Sets `methods` into the table at the top of the stack and, if `meta` is given, creates the
// metatable `meta` with `metamethods` (once).
void add_methods(lua_State* L, const luaL_Reg* methods, const char* meta = nullptr,
                 const luaL_Reg* metamethods = nullptr);

// ---- C++ exceptions to Lua errors ---------------------------------------------------------------
// Runs f(); a C++ exception becomes the Lua error "<where><fname>: <what()>" raised only after the
// catch block has ended and the message string is destroyed (Lua long-jumps over C++ frames).
// f must not itself call Lua functions that may raise.
template <class F>
decltype(auto) protect(lua_State* L, const char* fname, F&& f) {
  {
    std::string msg;
    try {
      return std::forward<F>(f)();
    } catch (const std::exception& e) {
      msg = e.what();
    } catch (...) {
      msg = "unknown C++ exception";
    }
    luaL_where(L, 1);
    lua_pushstring(L, fname);
    lua_pushliteral(L, ": ");
    lua_pushlstring(L, msg.data(), msg.size());
  }
  lua_concat(L, 4);
  lua_error(L);
  __builtin_unreachable();
}

// ---- scratch storage ---------------------------------------------------------------------------
// A C++ value owned by a userdata on the Lua stack, destroyed by __gc. A function that may raise a
// Lua error (a longjmp, which skips C++ destructors) keeps its vectors and strings here. The
// destroy pointer comes first so __gc finds it for any T.
template <class T>
struct Scratch {
  void (*destroy)(void*) = nullptr;
  T value;
};
void set_scratch_metatable(lua_State* L);  // on the userdata at the top; creates it on first use

template <class T>
T& scratch(lua_State* L) {
  void* mem = lua_newuserdatauv(L, sizeof(Scratch<T>), 0);
  auto* s = new (mem) Scratch<T>();
  set_scratch_metatable(L);
  s->destroy = [](void* p) { static_cast<Scratch<T>*>(p)->~Scratch<T>(); };
  return s->value;
}

}  // namespace scc::lua
