// sccflow: runs a Lua case script with the scc module built in.
//   sccflow [CASE.lua] [--set name=value ...] [--max-steps N] [--out DIR] [--quiet] [--threads N]
// Without CASE.lua it runs scripts/cases/default.lua. Any error: "sccflow: error: <message>", exit 1
// (2 for a bad command line).
#include <lua.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "wrap_scene.hpp"

extern "C" int luaopen_scc(lua_State* L);

namespace {

const char* kUsage =
    "usage: sccflow [CASE.lua] [options]\n"
    "Runs a sccflow case script (Lua 5.4 with the scc module). Without CASE.lua, runs the\n"
    "built-in default case (scripts/cases/default.lua).\n"
    "\n"
    "options:\n"
    "  --set name=value  a value for the script: params.name, or scc.param(\"name\", default);\n"
    "                    numbers are converted; also recorded in the run metadata (repeatable)\n"
    "  --max-steps N     cap every scene:run at N steps (quick checks)\n"
    "  --out DIR         output directory returned by scc.output_dir() (default: out)\n"
    "  --quiet           no progress line\n"
    "  --threads N       OpenMP threads for every scene (overrides the script)\n"
    "  --restart FILE    continue the case from a checkpoint that scene:run wrote\n"
    "                    (scene:run{checkpoint = {file =, every =}}); same script and --set\n"
    "  --help            this text\n"
    "\n"
    "environment: SCC_SCRIPTS  the scripts directory (default: the source tree's scripts/)\n"
    "             SCC_TRACEBACK=1  print a Lua traceback with an error\n";

struct Options {
  std::string script;
  std::vector<std::pair<std::string, std::string>> sets;
  long max_steps = -1;
  std::string out = "out";
  bool quiet = false;
  int threads = 0;
  std::string restart;
  bool help = false;
};

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "sccflow: error: %s (see sccflow --help)\n", msg.c_str());
  return 2;
}

bool parse_long(const char* s, long& out) {
  char* end = nullptr;
  long v = std::strtol(s, &end, 10);
  if (!*s || *end) return false;
  out = v;
  return true;
}

// Returns an empty string on success, else the error.
std::string parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (a == "--set" || a.rfind("--set=", 0) == 0) {
      const char* v = a == "--set" ? value("--set") : argv[i] + 6;
      if (!v) return "--set: expected name=value";
      std::string s = v;
      auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) return "--set: expected name=value, got '" + s + "'";
      o.sets.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    } else if (a == "--max-steps") {
      const char* v = value(a.c_str());
      long n = 0;
      if (!v || !parse_long(v, n) || n < 0) return "--max-steps: expected an integer >= 0";
      o.max_steps = n;
    } else if (a == "--threads") {
      const char* v = value(a.c_str());
      long n = 0;
      if (!v || !parse_long(v, n) || n < 1) return "--threads: expected an integer >= 1";
      o.threads = static_cast<int>(n);
    } else if (a == "--restart") {
      const char* v = value(a.c_str());
      if (!v || !*v) return "--restart: expected a checkpoint file";
      o.restart = v;
    } else if (a == "--out") {
      const char* v = value(a.c_str());
      if (!v || !*v) return "--out: expected a directory";
      o.out = v;
    } else if (a.size() > 1 && a[0] == '-') {
      return "unknown option '" + a + "'";
    } else if (o.script.empty()) {
      o.script = a;
    } else {
      return "more than one script given ('" + o.script + "', '" + a + "')";
    }
  }
  return {};
}

std::string scripts_dir() {
  if (const char* env = std::getenv("SCC_SCRIPTS"); env && *env) return env;
#ifdef SCC_SOURCE_DIR
  return std::string(SCC_SOURCE_DIR) + "/scripts";
#else
  return "scripts";
#endif
}

// Message handler: keeps the message, adds a traceback when SCC_TRACEBACK is set.
int message_handler(lua_State* L) {
  const char* msg = lua_tostring(L, 1);
  if (!msg) msg = luaL_tolstring(L, 1, nullptr);
  const char* tb = std::getenv("SCC_TRACEBACK");
  if (tb && *tb && std::strcmp(tb, "0") != 0) {
    luaL_traceback(L, L, msg, 1);
  } else {
    lua_pushstring(L, msg);
  }
  return 1;
}

// Sets up the interpreter and runs the script; returns an error message or "".
std::string run(const Options& o) {
  lua_State* L = luaL_newstate();
  if (!L) return "cannot create the Lua state (out of memory)";
  luaL_openlibs(L);

  // require "scc" resolves to the built-in module, never to a scc.so on LUA_CPATH.
  lua_getglobal(L, "package");
  lua_getfield(L, -1, "preload");
  lua_pushcfunction(L, luaopen_scc);
  lua_setfield(L, -2, "scc");
  lua_pop(L, 1);
  // require "lib.x", "aggregates.x" from scripts/, and modules beside the case script.
  std::string dir = scripts_dir();
  std::string here = std::filesystem::path(o.script).parent_path().string();
  if (here.empty()) here = ".";
  std::string path = dir + "/?.lua;" + dir + "/?/init.lua;" + here + "/?.lua;";
  lua_getfield(L, -1, "path");
  path += lua_tostring(L, -1) ? lua_tostring(L, -1) : "";
  lua_pop(L, 1);
  lua_pushstring(L, path.c_str());
  lua_setfield(L, -2, "path");
  lua_pop(L, 1);

  // params: the --set values, numbers converted.
  lua_createtable(L, 0, static_cast<int>(o.sets.size()));
  for (const auto& [name, value] : o.sets) {
    if (lua_stringtonumber(L, value.c_str()) != value.size() + 1) lua_pushstring(L, value.c_str());
    lua_setfield(L, -2, name.c_str());
  }
  lua_setglobal(L, "params");
  // arg, as the stand-alone interpreter sets it.
  lua_createtable(L, 1, 1);
  lua_pushstring(L, o.script.c_str());
  lua_rawseti(L, -2, 0);
  lua_setglobal(L, "arg");

  std::string err;
  lua_pushcfunction(L, message_handler);
  int status = luaL_loadfile(L, o.script.c_str());
  if (status == LUA_OK) status = lua_pcall(L, 0, 0, -2);
  if (status != LUA_OK) {
    const char* m = lua_tostring(L, -1);
    err = m ? m : "error object is not a string";
  }
  lua_close(L);  // scenes are destroyed here (their HDF5 files are closed)
  return err;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (std::string e = parse(argc, argv, o); !e.empty()) return usage_error(e);
  if (o.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (o.script.empty()) o.script = scripts_dir() + "/cases/default.lua";
  if (!std::filesystem::exists(o.script)) {
    std::fprintf(stderr, "sccflow: error: cannot open script '%s'\n", o.script.c_str());
    return 1;
  }

  scc::lua::RunSettings& s = scc::lua::run_settings();
  s.max_steps = o.max_steps;
  s.quiet = o.quiet;
  s.threads = o.threads;
  s.output_dir = o.out;
  s.restart = o.restart;
  s.case_name = std::filesystem::path(o.script).stem().string();
  s.parameters = o.sets;

  std::string err;
  try {
    err = run(o);
  } catch (const std::exception& e) {
    err = e.what();
  } catch (...) {
    err = "unknown error";
  }
  if (!err.empty()) {
    std::fprintf(stderr, "sccflow: error: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
