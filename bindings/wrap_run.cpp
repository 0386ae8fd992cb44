// scene:initialize, scene:step and scene:run (the RunDef read from its table, the on_step callback,
// the probe series), and the clock and model constants: scene:time, steps, n0, lambda.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lua_util.hpp"
#include "scc/io/run_writer.hpp"
#include "wrap_scene.hpp"

namespace scc::lua {

// Keys of scene:run{} that are not RunDef parameters; read by scene_run.
const LuaKey kRunLuaKeys[4] = {
    {"parameters", "table", "{}", "-", "name -> value written into the run metadata (with the sccflow --set values)"},
    {"on_step", "function", "none", "-",
     "function(info) after every step (info: the table of scene:step()); returning false stops the run"},
    {"probes", "table", "none", "-", "a probe series { every =, csv =, columns = } (below)"},
    {"checkpoint", "table", "none", "-",
     "{ file =, every = s simulated, wall_every = s of wall time }: sets checkpoint_file, checkpoint_every, "
     "checkpoint_wall_every"},
};

namespace {

void push_step_report(lua_State* L, const StepReport& r) {
  lua_createtable(L, 0, 22);
  set_integer(L, "step", r.step);
  set_number(L, "time", r.time);
  set_number(L, "dt", r.dt);
  set_integer(L, "viscosity_iterations", r.viscosity_iterations);
  set_number(L, "viscosity_residual", r.viscosity_residual);
  set_number(L, "alg2_change", r.alg2_change);
  set_number(L, "alg2_uniform_force", r.alg2_uniform_force);
  set_number(L, "dt_error", r.dt_error);
  set_integer(L, "pressure_iterations", r.pressure_iterations);
  set_number(L, "pressure_residual", r.pressure_residual);
  set_integer(L, "collisions", r.collisions);
  set_integer(L, "surface_particles", r.surface_particles);
  set_integer(L, "cavity_particles", r.cavity_particles);
  set_integer(L, "rejected", r.rejected);
  set_integer(L, "removed", r.removed);
  set_integer(L, "poured", r.poured);
  set_integer(L, "drained", r.drained);
  set_number(L, "max_speed", r.max_speed);
  set_number(L, "kinetic_energy", r.kinetic_energy);
  set_number(L, "t_neighbours", r.t_neighbours);
  set_number(L, "t_rheology", r.t_rheology);
  set_number(L, "t_viscosity", r.t_viscosity);
  set_number(L, "t_pressure", r.t_pressure);
  set_number(L, "t_other", r.t_other);
}

int scene_step(lua_State* L) {
  const char* fname = "scene:step";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  auto& rep = scratch<StepReport>(L);
  protect(L, fname, [&] {
    BusyGuard guard(box);
    rep = box.scene->step();
  });
  push_step_report(L, rep);
  return 1;
}

int scene_initialize(lua_State* L) {
  const char* fname = "scene:initialize";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  protect(L, fname, [&] { box.scene->initialize(); });
  return 0;
}

struct RunArgs {
  RunDef def;
  ProbeSpec probes;  // columns without "t"
  RunReport report;
};

// Calls every probe column function (array table at `cols`) with the scene (stack index 1).
std::vector<double> sample_probes(lua_State* L, const RunArgs& a, int cols) {
  std::vector<double> row;
  row.reserve(a.probes.columns.size());
  int top = lua_gettop(L);
  for (std::size_t c = 0; c < a.probes.columns.size(); ++c) {
    const std::string& name = a.probes.columns[c];
    lua_geti(L, cols, static_cast<lua_Integer>(c + 1));
    lua_pushvalue(L, 1);
    if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
      std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error object is not a string";
      lua_settop(L, top);
      throw CallbackError("probe '" + name + "': " + msg);
    }
    double v = NAN;
    if (lua_type(L, -1) == LUA_TNUMBER) {
      v = lua_tonumber(L, -1);
    } else if (lua_type(L, -1) == LUA_TBOOLEAN) {
      v = lua_toboolean(L, -1) ? 1 : 0;
    } else if (!lua_isnil(L, -1)) {
      std::string got = luaL_typename(L, -1);
      lua_settop(L, top);
      throw CallbackError("probe '" + name + "': expected the function to return a number, got " + got);
    }
    lua_settop(L, top);
    row.push_back(v);
  }
  return row;
}

// probes = { every = s, csv = path, columns = { name = fn, ... } or { {"name", fn}, ... } }
// Leaves an array table of the column functions at the top of the stack; returns its index.
int read_probes(lua_State* L, int p, const char* fname, RunArgs& a) {
  const char* pname = "scene:run: probes";
  check_def_table(L, p, pname, {"every", "csv", "columns"});
  a.probes.every = need_number(L, p, pname, "every", Range::positive());
  a.probes.csv = get_string(L, p, pname, "csv", a.probes.csv);
  lua_newtable(L);
  int cols = lua_gettop(L);
  std::vector<std::string>& columns = a.probes.columns;
  columns.clear();
  if (lua_getfield(L, p, "columns") != LUA_TTABLE) type_error(L, pname, "columns", "a table of functions", -1);
  int c = lua_gettop(L);
  lua_Integer n = luaL_len(L, c);
  if (n > 0) {
    // { {"name", fn}, ... }: in the given order
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_geti(L, c, i);
      int e = lua_gettop(L);
      if (!lua_istable(L, e) || lua_geti(L, e, 1) != LUA_TSTRING || lua_geti(L, e, 2) != LUA_TFUNCTION)
        field_error(L, pname, "columns", "{name = function} or a list of {\"name\", function}",
                    "a list with a bad entry");
      columns.push_back(lua_tostring(L, e + 1));
      lua_rawseti(L, cols, static_cast<lua_Integer>(columns.size()));
      lua_settop(L, e - 1);
    }
  } else {
    // { name = fn, ... }: columns sorted by name (a Lua table has no order)
    std::vector<std::string>& names = scratch<std::vector<std::string>>(L);
    lua_pushnil(L);
    while (lua_next(L, c) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING || !lua_isfunction(L, -1))
        field_error(L, pname, "columns", "{name = function} or a list of {\"name\", function}",
                    "a non-function entry");
      names.push_back(lua_tostring(L, -2));
      lua_pop(L, 1);
    }
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      lua_getfield(L, c, name.c_str());
      columns.push_back(name);
      lua_rawseti(L, cols, static_cast<lua_Integer>(columns.size()));
    }
    lua_pop(L, 1);  // names
  }
  lua_pop(L, 1);  // columns
  return cols;
}

// Creates the directory of an output file; IoError (not the std::filesystem text) if it cannot.
void ensure_parent_dir(const std::string& path, const char* what) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw IoError(std::string(what) + ": cannot create the directory '" + parent.string() + "' (" + ec.message() + ") for", path);
}

// scene:run{ t_end =, stop =, ..., on_step = fn, probes = {...} } -> result table
int scene_run(lua_State* L) {
  const char* fname = "scene:run";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  opt_table(L, 2);
  lua_settop(L, 2);
  RunArgs& a = scratch<RunArgs>(L);  // index 3
  RunDef& d = a.def;
  read_parameters(L, 2, fname, d);
  const RunSettings& cli = run_settings();
  if (cli.max_steps >= 0) d.max_steps = d.max_steps < 0 ? cli.max_steps : std::min(d.max_steps, cli.max_steps);
  if (!cli.case_name.empty() && !has_field(L, 2, "case_name")) d.case_name = cli.case_name;
  if (!cli.restart.empty() && !has_field(L, 2, "restart")) d.restart = cli.restart;
  d.progress = d.progress && !cli.quiet;
  d.parameters = cli.parameters;
  if (lua_getfield(L, 2, "parameters") != LUA_TNIL) {
    int p = lua_gettop(L);
    if (!lua_istable(L, p)) type_error(L, fname, "parameters", "a table {name = value}", p);
    lua_pushnil(L);
    while (lua_next(L, p) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING) field_error(L, fname, "parameters", "string keys", luaL_typename(L, -2));
      luaL_tolstring(L, -1, nullptr);
      d.parameters.emplace_back(lua_tostring(L, -3), lua_tostring(L, -1));
      lua_pop(L, 2);
    }
  }
  lua_pop(L, 1);
  if (lua_getfield(L, 2, "checkpoint") != LUA_TNIL) {
    const int c = lua_gettop(L);
    const char* cname = "scene:run: checkpoint";
    if (!lua_istable(L, c)) type_error(L, fname, "checkpoint", "a table {file =, every =, wall_every =}", c);
    check_def_table(L, c, cname, {"file", "every", "wall_every"});
    d.checkpoint_file = get_string(L, c, cname, "file", d.checkpoint_file);
    if (d.checkpoint_file.empty()) field_error(L, cname, "file", "a file name", "an empty string");
    if (has_field(L, c, "every")) d.checkpoint_every = need_number(L, c, cname, "every", Range::positive());
    if (has_field(L, c, "wall_every")) d.checkpoint_wall_every = need_number(L, c, cname, "wall_every", Range::positive());
  }
  lua_pop(L, 1);
  int on_step = 0;
  if (lua_getfield(L, 2, "on_step") != LUA_TNIL) {
    if (!lua_isfunction(L, -1)) type_error(L, fname, "on_step", "a function(info)", -1);
    on_step = lua_gettop(L);
  } else {
    lua_pop(L, 1);
  }
  int cols = 0;
  if (lua_getfield(L, 2, "probes") != LUA_TNIL) {
    int p = lua_gettop(L);
    if (!lua_istable(L, p)) type_error(L, fname, "probes", "a table {every =, csv =, columns =}", p);
    cols = read_probes(L, p, fname, a);
  } else {
    lua_pop(L, 1);
  }

  protect(L, fname, [&] {
    check_parameters(d);  // before any file or directory is made (Scene::run checks them too)
    BusyGuard guard(box);
    if (!d.output.empty()) ensure_parent_dir(d.output, "output");
    if (!d.checkpoint_file.empty()) ensure_parent_dir(d.checkpoint_file, "checkpoint");
    if (cols) {
      if (!a.probes.csv.empty()) ensure_parent_dir(a.probes.csv, "probes.csv");
      a.probes.sample = [&] {
        std::vector<double> row = sample_probes(L, a, cols);
        box.L = L;
        return row;
      };
    }
    StepCallback cb = [&](const StepReport& r) {
      if (!on_step) return true;
      int top = lua_gettop(L);
      lua_pushvalue(L, on_step);
      push_step_report(L, r);
      if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
        std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error object is not a string";
        lua_settop(L, top);
        throw CallbackError("on_step: " + msg);
      }
      bool go = lua_isnil(L, -1) || lua_toboolean(L, -1);
      lua_settop(L, top);
      box.L = L;  // a scene method called from the callback (maybe in a coroutine) moved it
      return go;
    };
    a.report = box.scene->run(d, on_step ? cb : StepCallback{}, cols ? &a.probes : nullptr);
  });

  const RunReport& r = a.report;
  lua_createtable(L, 0, 16);
  set_integer(L, "steps", r.steps);
  set_number(L, "time", r.time);
  set_number(L, "wall_time", r.wall_time);
  lua_pushstring(L, r.stop_reason.c_str());
  lua_setfield(L, -2, "stop_reason");
  set_integer(L, "frames", r.frames);
  if (!r.output.empty()) {
    lua_pushstring(L, r.output.c_str());
    lua_setfield(L, -2, "output");
  }
  set_integer(L, "viscosity_iterations", r.viscosity_iterations);
  set_integer(L, "pressure_iterations", r.pressure_iterations);
  set_integer(L, "rejected", r.rejected);
  set_integer(L, "removed", r.removed);
  set_integer(L, "poured", r.poured);
  set_integer(L, "drained", r.drained);
  set_string(L, "stage", r.stage.c_str());
  set_integer(L, "neighbour_builds", r.neighbour_builds);
  set_number(L, "t_neighbours", r.t_neighbours);
  set_number(L, "t_rheology", r.t_rheology);
  set_number(L, "t_viscosity", r.t_viscosity);
  set_number(L, "t_pressure", r.t_pressure);
  set_number(L, "t_other", r.t_other);
  set_integer(L, "checkpoints", r.checkpoints);
  if (!std::isnan(r.steady_since)) set_number(L, "steady_since", r.steady_since);
  if (!std::isnan(r.still_since)) {
    set_number(L, "still_since", r.still_since);
    set_number(L, "still_displacement", r.still_displacement);
    set_number(L, "still_yielded", r.still_yielded);
  }
  if (!r.steady_rates.empty()) {
    lua_createtable(L, static_cast<int>(r.steady_rates.size()), 0);
    for (std::size_t k = 0; k < r.steady_rates.size(); ++k) {
      lua_pushnumber(L, r.steady_rates[k]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    lua_setfield(L, -2, "steady_rates");
  }
  if (r.restarted) {
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, "restarted");
  }
  if (!r.probe_columns.empty()) {
    lua_createtable(L, 0, static_cast<int>(r.probe_columns.size()));
    for (std::size_t c = 0; c < r.probe_columns.size(); ++c) {
      lua_createtable(L, static_cast<int>(r.probe_rows.size()), 0);
      for (std::size_t i = 0; i < r.probe_rows.size(); ++i) {
        lua_pushnumber(L, r.probe_rows[i][c]);
        lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
      }
      lua_setfield(L, -2, r.probe_columns[c].c_str());
    }
    lua_setfield(L, -2, "probes");
    if (!r.probes_csv.empty()) {
      lua_pushstring(L, r.probes_csv.c_str());
      lua_setfield(L, -2, "probes_csv");
    }
  }
  a.report = RunReport{};
  a.probes = ProbeSpec{};
  return 1;
}

// ---- probes ----------------------------------------------------------------------------------------
int scene_time(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:time");
  lua_pushnumber(L, box.scene->time());
  return 1;
}

int scene_steps(lua_State* L) {
  SceneBox& box = check_scene(L, "scene:steps");
  lua_pushinteger(L, box.scene->steps());
  return 1;
}

int scene_n0(lua_State* L) {
  const char* fname = "scene:n0";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  double v[2];
  protect(L, fname, [&] {
    box.scene->initialize();
    v[0] = box.scene->n0_density();
    v[1] = box.scene->n0_laplacian();
  });
  lua_pushnumber(L, v[0]);
  lua_pushnumber(L, v[1]);
  return 2;
}

int scene_lambda(lua_State* L) {
  const char* fname = "scene:lambda";
  SceneBox& box = check_scene(L, fname);
  check_idle(L, box, fname);
  double v = protect(L, fname, [&] {
    box.scene->initialize();
    return box.scene->lambda();
  });
  lua_pushnumber(L, v);
  return 1;
}


const luaL_Reg kRunMethods[] = {
    {"initialize", scene_initialize},
    {"step", scene_step},
    {"run", scene_run},
    {"time", scene_time},
    {"steps", scene_steps},
    {"n0", scene_n0},
    {"lambda", scene_lambda},
    {nullptr, nullptr},
};

}  // namespace

void add_run_methods(lua_State* L) { add_methods(L, kRunMethods); }

}  // namespace scc::lua
