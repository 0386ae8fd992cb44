// sccflow: runs a Lua case script with the scc module built in.
//   sccflow [CASE.lua] [--set name=value ...] [--scene key=value ...] [--max-steps N] [--out DIR] [--quiet] [--threads N]
//   sccflow test DIR|FILE... [options]   runs the test_*.lua suites (scc.test, scc.run_tests)
//   sccflow --list                       the shipped cases with their one-line descriptions
// Without CASE.lua it runs the default case (cases/default.lua). Any error: "sccflow: error:
// <message>", exit 1 (2 for a bad command line); `sccflow test` exits 1 when a test failed.
//
// Where the Lua libraries (scc/*.lua) and the cases are (Layout): an installed program
// (PREFIX/bin/sccflow with PREFIX/share/sccflow/cases beside it) uses PREFIX/share/lua/5.4 and
// PREFIX/share/sccflow/cases; a program in its build tree uses the source tree's scripts/ and
// scripts/cases; SCC_SCRIPTS=DIR overrides both (DIR/scc/*.lua, DIR/cases).
#include <lua.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "wrap_scene.hpp"

extern "C" int luaopen_scc(lua_State* L);

namespace {

// The install layout, relative to the prefix (set by bindings/CMakeLists.txt).
#ifndef SCC_INSTALL_BINDIR
#define SCC_INSTALL_BINDIR "bin"
#endif
#ifndef SCC_INSTALL_LUADIR
#define SCC_INSTALL_LUADIR "share/lua/5.4"
#endif
#ifndef SCC_INSTALL_CASESDIR
#define SCC_INSTALL_CASESDIR "share/sccflow/cases"
#endif

const char* kUsage =
    "usage: sccflow [CASE.lua] [options]\n"
    "       sccflow test DIR|FILE... [options]\n"
    "       sccflow --list\n"
    "Runs a sccflow case script (Lua 5.4 with the scc module). Without CASE.lua, runs the\n"
    "built-in default case (cases/default.lua). `sccflow test` runs every test_*.lua of each DIR\n"
    "(and each FILE): one line per test, then \"N passed, N failed\"; exit 1 if a test failed.\n"
    "\n"
    "options:\n"
    "  --set name=value  a value for the script: params.name, or scc.param(\"name\", default);\n"
    "                    numbers are converted; also recorded in the run metadata (repeatable)\n"
    "  --max-steps N     cap every scene:run at N steps (quick checks)\n"
    "  --out DIR         output directory returned by scc.output_dir() (default: out)\n"
    "  --quiet           no progress line\n"
    "  --threads N       OpenMP threads for every scene (overrides the script)\n"
    "  --scene key=value a scene option (scc.scene's keys, e.g. solver_tolerance=1e-6) for every\n"
    "                    scene the script makes, over the script's value; recorded in the run\n"
    "                    metadata as scene.key (repeatable)\n"
    "  --restart FILE    continue the case from a checkpoint that scene:run wrote\n"
    "                    (scene:run{checkpoint = {file =, every =}}); same script and --set\n"
    "  --list            the shipped cases with their descriptions, and where they are\n"
    "  --help            this text\n"
    "\n"
    "environment: SCC_SCRIPTS  a scripts directory (DIR/scc/*.lua libraries, DIR/cases) instead\n"
    "                          of the installed ones (or the source tree's scripts/)\n"
    "             SCC_TRACEBACK=1  print a Lua traceback with an error\n";

struct Options {
  std::string script;
  std::vector<std::string> tests;  // sccflow test: the directories and files given
  bool test = false;
  bool list = false;
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<std::pair<std::string, std::string>> scene;  // --scene key=value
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
  int first = 1;
  if (argc > 1 && std::strcmp(argv[1], "test") == 0) {
    o.test = true;
    first = 2;
  }
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--list") {
      o.list = true;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (a == "--set" || a.rfind("--set=", 0) == 0) {
      const char* v = a == "--set" ? value("--set") : argv[i] + 6;
      if (!v) return "--set: expected name=value";
      std::string s = v;
      auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) return "--set: expected name=value, got '" + s + "'";
      o.sets.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    } else if (a == "--scene" || a.rfind("--scene=", 0) == 0) {
      const char* v = a == "--scene" ? value("--scene") : argv[i] + 8;
      if (!v) return "--scene: expected key=value";
      std::string s = v;
      auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) return "--scene: expected key=value, got '" + s + "'";
      o.scene.emplace_back(s.substr(0, eq), s.substr(eq + 1));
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
    } else if (o.test) {
      o.tests.push_back(a);
    } else if (o.script.empty()) {
      o.script = a;
    } else {
      return "more than one script given ('" + o.script + "', '" + a + "')";
    }
  }
  if (o.test && o.tests.empty() && !o.help) return "test: expected a directory or test file";
  if (o.list && (o.test || !o.script.empty())) return "--list takes no script";
  return {};
}

// Where the Lua libraries and the cases are.
struct Layout {
  std::string lua_dir;    // holds scc/*.lua (require "scc.lbox")
  std::string cases_dir;  // the shipped cases
  const char* origin;     // "installed", "source tree" or "SCC_SCRIPTS"
};

Layout layout() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("SCC_SCRIPTS"); env && *env)
    return {env, std::string(env) + "/cases", "SCC_SCRIPTS"};
  // Installed: the program is PREFIX/SCC_INSTALL_BINDIR/sccflow and PREFIX/SCC_INSTALL_CASESDIR exists.
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path bindir = fs::path(SCC_INSTALL_BINDIR).lexically_normal();
    fs::path prefix = exe.parent_path();
    for (const fs::path& part : bindir)  // one level up per component of the bin directory
      if (!part.empty()) prefix = prefix.parent_path();
    bool bindir_matches = (prefix / bindir).lexically_normal() == exe.parent_path().lexically_normal();
    fs::path cases = prefix / SCC_INSTALL_CASESDIR;
    if (bindir_matches && fs::is_directory(cases, ec))
      return {(prefix / SCC_INSTALL_LUADIR).string(), cases.string(), "installed"};
  }
#ifdef SCC_SOURCE_DIR
  std::string scripts = std::string(SCC_SOURCE_DIR) + "/scripts";
#else
  std::string scripts = "scripts";
#endif
  return {scripts, scripts + "/cases", "source tree"};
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

// A new interpreter with the scc module built in, `params` from --set, `arg` and the module
// path: the Lua libraries (require "scc.lbox"), then modules beside `script`, then LUA_PATH.
lua_State* new_state(const Options& o, const std::string& script) {
  lua_State* L = luaL_newstate();
  if (!L) return nullptr;
  luaL_openlibs(L);

  // require "scc" resolves to the built-in module, never to a scc.so on LUA_CPATH.
  lua_getglobal(L, "package");
  lua_getfield(L, -1, "preload");
  lua_pushcfunction(L, luaopen_scc);
  lua_setfield(L, -2, "scc");
  lua_pop(L, 1);
  std::string dir = layout().lua_dir;
  std::filesystem::path parent = std::filesystem::path(script).parent_path();
  std::string here = parent.empty() ? std::string(".") : parent.string();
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
  lua_pushstring(L, script.c_str());
  lua_rawseti(L, -2, 0);
  lua_setglobal(L, "arg");
  return L;
}

std::string error_text(lua_State* L) {
  const char* m = lua_tostring(L, -1);
  return m ? m : "error object is not a string";
}

// Sets up the interpreter and runs the script; returns an error message or "".
std::string run(const Options& o) {
  lua_State* L = new_state(o, o.script);
  if (!L) return "cannot create the Lua state (out of memory)";
  std::string err;
  lua_pushcfunction(L, message_handler);
  int status = luaL_loadfile(L, o.script.c_str());
  if (status == LUA_OK) status = lua_pcall(L, 0, 0, -2);
  if (status != LUA_OK) err = error_text(L);
  lua_close(L);  // scenes are destroyed here (their HDF5 files are closed)
  return err;
}

// The test files named by `sccflow test`: every test_*.lua of a directory (sorted), a file as given.
std::string test_files(const Options& o, std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  for (const std::string& p : o.tests) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        std::string name = e.path().filename().string();
        if (e.is_regular_file() && name.rfind("test_", 0) == 0 && e.path().extension() == ".lua")
          found.push_back(e.path().string());
      }
      if (ec) return "test: cannot read directory '" + p + "': " + ec.message();
      if (found.empty()) return "test: no test_*.lua files in '" + p + "'";
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      return "test: no such directory or file '" + p + "'";
    }
  }
  return {};
}

// sccflow test: each file in a fresh interpreter through scc.run_tests (bindings/lua/test.lua),
// which prints one line per test. Returns the exit code.
int run_tests(const Options& o) {
  std::vector<std::string> files;
  if (std::string e = test_files(o, files); !e.empty()) {
    std::fprintf(stderr, "sccflow: error: %s\n", e.c_str());
    return 1;
  }
  auto t0 = std::chrono::steady_clock::now();
  long passed = 0, failed = 0;
  for (const std::string& file : files) {
    scc::lua::run_settings().case_name = std::filesystem::path(file).stem().string();
    lua_State* L = new_state(o, file);
    if (!L) {
      std::fprintf(stderr, "sccflow: error: cannot create the Lua state (out of memory)\n");
      return 1;
    }
    // require("scc").run_tests(file) -> passed, failed
    lua_pushcfunction(L, message_handler);
    int h = lua_gettop(L);
    lua_getglobal(L, "require");
    lua_pushliteral(L, "scc");
    int status = lua_pcall(L, 1, 1, h);
    if (status == LUA_OK) {
      lua_getfield(L, -1, "run_tests");
      lua_pushstring(L, file.c_str());
      status = lua_pcall(L, 1, 2, h);
    }
    if (status == LUA_OK) {
      passed += static_cast<long>(lua_tointeger(L, -2));
      failed += static_cast<long>(lua_tointeger(L, -1));
    } else {
      std::printf("FAIL  %s  (the test runner failed): %s\n", file.c_str(), error_text(L).c_str());
      ++failed;
    }
    std::fflush(stdout);
    lua_close(L);
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%ld passed, %ld failed (%.1f s)\n", passed, failed, wall);
  return failed == 0 ? 0 : 1;
}

// The description of a case: its first comment line ("-- ..."), without the dashes.
std::string case_description(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("#!", 0) == 0) continue;
    if (line.rfind("--", 0) != 0) return "";
    std::size_t b = line.find_first_not_of("- ");
    return b == std::string::npos ? "" : line.substr(b);
  }
  return "";
}

// sccflow --list: the cases of the layout's cases directory, sorted, one line each.
int list_cases() {
  namespace fs = std::filesystem;
  Layout lay = layout();
  std::vector<fs::path> cases;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(lay.cases_dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".lua") cases.push_back(e.path());
  if (ec) {
    std::fprintf(stderr, "sccflow: error: cannot read the cases directory '%s' (%s): %s\n",
                 lay.cases_dir.c_str(), lay.origin, ec.message().c_str());
    return 1;
  }
  std::sort(cases.begin(), cases.end());
  std::printf("cases in %s (%s):\n", lay.cases_dir.c_str(), lay.origin);
  std::size_t width = 0;
  for (const auto& c : cases) width = std::max(width, c.stem().string().size());
  for (const auto& c : cases)
    std::printf("  %-*s  %s\n", static_cast<int>(width), c.stem().string().c_str(), case_description(c).c_str());
  std::printf("run one with: sccflow %s/NAME.lua [--set name=value ...]\n", lay.cases_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (std::string e = parse(argc, argv, o); !e.empty()) return usage_error(e);
  if (o.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (o.list) return list_cases();
  if (o.script.empty() && !o.test) o.script = layout().cases_dir + "/default.lua";
  if (o.test) {
    scc::lua::RunSettings& s = scc::lua::run_settings();
    s.max_steps = o.max_steps;
    s.quiet = true;  // the test lines, not progress lines
    s.threads = o.threads;
    s.output_dir = o.out;
    s.parameters = o.sets;
    s.scene = o.scene;
    try {
      return run_tests(o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sccflow: error: %s\n", e.what());
    }
    return 1;
  }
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
  s.scene = o.scene;
  for (const auto& [k, v] : o.scene) s.parameters.emplace_back("scene." + k, v);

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
