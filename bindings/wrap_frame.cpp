// scc.read_frame(path [, names]): one frame file of a run (<run>.frames/NNNNN.h5) as a Lua table,
// for post-processing a run that is finished or still going (scripts/tools/lbox_zones.lua).
//   {time = s, step =, count = particles, fields = {name = flat array}, components = {name = 1|3}}
// Vectors are flat, particle-major (x1, y1, z1, x2, ...), always three components (2D: z = 0).
// names: an array of field names to keep (default: all); a name the frame lacks is an error.
#include <string>
#include <vector>

#include "lua_util.hpp"
#include "scc/io/frame_reader.hpp"
#include "wrap_frame.hpp"

namespace scc::lua {
namespace {

int l_read_frame(lua_State* L) {
  const char* fname = "scc.read_frame";
  const char* path = luaL_checkstring(L, 1);
  const bool some = !lua_isnoneornil(L, 2);
  if (some) luaL_checktype(L, 2, LUA_TTABLE);
  lua_settop(L, 2);
  auto& wanted = scratch<std::vector<std::string>>(L);
  if (some) {
    const lua_Integer n = luaL_len(L, 2);
    for (lua_Integer k = 1; k <= n; ++k) {
      lua_geti(L, 2, k);
      if (lua_type(L, -1) != LUA_TSTRING) luaL_error(L, "%s: names[%d]: expected a field name (string)", fname, int(k));
      wanted.emplace_back(lua_tostring(L, -1));
      lua_pop(L, 1);
    }
  }
  auto& frame = scratch<io::FrameData>(L);
  frame = protect(L, fname, [&] { return io::read_frame(path); });
  auto& msg = scratch<std::string>(L);  // a Lua error skips C++ destructors: the text lives here
  for (const std::string& w : wanted)
    if (!frame.find(w)) msg += (msg.empty() ? "no field " : ", ") + w;
  if (!msg.empty()) {
    msg += " (the frame holds:";
    for (const auto& f : frame.fields) msg += " " + f.name;
    msg += ")";
    luaL_error(L, "%s: %s: %s", fname, path, msg.c_str());
  }
  lua_createtable(L, 0, 5);
  set_number(L, "time", frame.time);
  set_integer(L, "step", static_cast<lua_Integer>(frame.step));
  set_integer(L, "count", static_cast<lua_Integer>(frame.count));
  lua_newtable(L);  // fields
  lua_newtable(L);  // components
  for (const io::FrameField& f : frame.fields) {
    bool keep = !some;
    for (const std::string& w : wanted) keep = keep || w == f.name;
    if (!keep) continue;
    lua_createtable(L, static_cast<int>(f.data.size()), 0);
    for (std::size_t i = 0; i < f.data.size(); ++i) {
      lua_pushnumber(L, f.data[i]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
    }
    lua_setfield(L, -3, f.name.c_str());
    lua_pushinteger(L, f.components);
    lua_setfield(L, -2, f.name.c_str());
  }
  lua_setfield(L, -3, "components");
  lua_setfield(L, -2, "fields");
  return 1;
}

}  // namespace

void push_read_frame(lua_State* L) { lua_pushcfunction(L, l_read_frame); }

}  // namespace scc::lua
