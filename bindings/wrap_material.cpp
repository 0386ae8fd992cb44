// scene:material{...} and the material handle it returns: a userdata "scc.material" whose fields
// name, id, density and model are read-only. Functions that take a material (fill, add_particles,
// add_body, box_stats) accept the handle or the material's name, nothing else.
#include <cstdio>
#include <cstring>
#include <string>

#include "lua_util.hpp"
#include "wrap_scene.hpp"

namespace scc::lua {
namespace {

constexpr const char* kMaterialMeta = "scc.material";

struct MaterialHandle {
  std::string name;
  int id = -1;
  double density = 0;
  std::string model;
};

MaterialHandle& check_material(lua_State* L) { return check_udata<MaterialHandle>(L, 1, kMaterialMeta); }

// scene:material{name =, density =, model =, <law fields>} -> material handle
int scene_material(lua_State* L) {
  const char* fname = "scene:material";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  MaterialDef& m = scratch<MaterialDef>(L);
  read_material(L, 2, fname, m);
  int id = protect(L, fname, [&] { return box.scene->add_material(m); });
  push_udata(L, kMaterialMeta, MaterialHandle{m.name, id, m.density, rheology::name(m.law)});
  return 1;
}

int material_index(lua_State* L) {
  const MaterialHandle& h = check_material(L);
  const char* k = luaL_checkstring(L, 2);
  if (std::strcmp(k, "name") == 0) lua_pushstring(L, h.name.c_str());
  else if (std::strcmp(k, "id") == 0) lua_pushinteger(L, h.id);
  else if (std::strcmp(k, "density") == 0) lua_pushnumber(L, h.density);
  else if (std::strcmp(k, "model") == 0) lua_pushstring(L, h.model.c_str());
  else lua_pushnil(L);
  return 1;
}

int material_newindex(lua_State* L) {
  raise(L, "scc.material", "a material handle is read-only (fields name, id, density, model)");
}

int material_tostring(lua_State* L) {
  const MaterialHandle& h = check_material(L);
  lua_pushfstring(L, "scc.material(%s, %s)", h.name.c_str(), h.model.c_str());
  return 1;
}

int material_gc(lua_State* L) { return destroy_udata<MaterialHandle>(L, kMaterialMeta); }

const luaL_Reg kMaterialMetamethods[] = {
    {"__index", material_index},
    {"__newindex", material_newindex},
    {"__tostring", material_tostring},
    {"__gc", material_gc},
    {nullptr, nullptr},
};

const luaL_Reg kMaterialMethods[] = {
    {"material", scene_material},
    {nullptr, nullptr},
};

}  // namespace

int material_arg(lua_State* L, SceneBox& box, int idx, const char* fname) {
  idx = lua_absindex(L, idx);
  const char* name = handle_name<MaterialHandle>(L, idx, kMaterialMeta);
  if (!name) type_error(L, fname, "material", "a material (from scene:material) or its name", idx);
  return id_of(L, fname, "material", name, "a material defined with scene:material",
               [&](const char* n) { return box.scene->material_id(n); });
}

void add_material_methods(lua_State* L) { add_methods(L, kMaterialMethods, kMaterialMeta, kMaterialMetamethods); }

}  // namespace scc::lua
