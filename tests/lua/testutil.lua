-- Helpers shared by the Lua tests: files in and out, one run of the sccflow program with its exit
-- code and output, and `fails` for the error messages.
local M = {}

-- fn() must raise an error whose message holds `expected` (plain text); returns the message. A
-- failure is reported at the line of the call (as scc.expect's are).
function M.fails(fn, expected)
  local ok, err = pcall(fn)
  if ok then error(expected .. ": expected an error, got none", 2) end
  if type(err) ~= "string" then error(("%s: the error is a %s, not a message"):format(expected, type(err)), 2) end
  if not err:find(expected, 1, true) then error(("error %q does not contain %q"):format(err, expected), 2) end
  return err
end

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

-- A 2D scene with a 4 x 4 block of 10 mm particles of a Newtonian fluid (1000 kg/m^3, 1 Pa s) and
-- no walls, stepped at dt_max = 10 ms, 1 thread; `gravity` as given (nil: the 2D default).
function M.block(scc, gravity)
  local s = scc.scene{ dim = 2, spacing = 0.01, gravity = gravity, dt_max = 0.01, threads = 1 }
  s:material{ name = "w", density = 1000, model = "newtonian", viscosity = 1 }
  local pts = {}
  for i = 0, 3 do for j = 0, 3 do pts[#pts + 1] = i * 0.01; pts[#pts + 1] = j * 0.01 end end
  s:add_particles("w", pts)
  return s
end

-- Splits flat 2D lattice points {x1, y1, x2, y2, ...} (scene:lattice_points) by the open box
-- lo < (x, y) < hi: the points inside as a list of {x, y} (a body for scene:add_body), the rest flat
-- (for scene:add_particles).
function M.split_box(pts, lo, hi)
  local inside, rest = {}, {}
  for k = 1, #pts, 2 do
    local x, y = pts[k], pts[k + 1]
    if x > lo[1] and x < hi[1] and y > lo[2] and y < hi[2] then inside[#inside + 1] = { x, y }
    else rest[#rest + 1] = x; rest[#rest + 1] = y end
  end
  return inside, rest
end

return M
