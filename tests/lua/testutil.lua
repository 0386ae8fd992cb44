-- Helpers shared by the Lua tests that drive the sccflow program: files in and out, and one run
-- of the program with its exit code and output.
local M = {}

function M.write(path, text)
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
end

-- The file's text, or nil if it is not there.
function M.read(path)
  local f = io.open(path, "r")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

-- The sccflow program of this build (SCC_BINARY_DIR, set by tests/CMakeLists.txt).
function M.sccflow()
  local bindir = os.getenv("SCC_BINARY_DIR")
  assert(bindir, "SCC_BINARY_DIR must name the build directory (tests/CMakeLists.txt sets it)")
  return bindir .. "/sccflow"
end

-- Runs a shell command line with stdout and stderr into files beside `tmp`; returns the exit
-- code, stdout and stderr.
function M.run(command, tmp)
  local _, how, code = os.execute(("%s >%q 2>%q"):format(command, tmp .. ".out", tmp .. ".err"))
  assert(how == "exit", "the command did not exit normally: " .. command)
  return code, M.read(tmp .. ".out"), M.read(tmp .. ".err")
end

return M
