-- Shared helper of the validation scripts (scripts/validation/*.lua): printing, the results CSV
-- and the pass/fail check. Each script requires it as `require "scc.validation"` (scripts/ on the
-- Lua path: sccflow sets it; installed as share/lua/5.4/scc/validation.lua).
--
--   local V = require "scc.validation"
--   local clock = V.clock()                       -- wall time of the case
--   V.record{ case = "poiseuille", resolution = 20, dt = 1e-3, error = 0.011, wall_time_s = clock() }
--   V.check("poiseuille L2 error", 0.011, 0.02)   -- error() when value >= bound
--
-- Rows are appended to results/validation.csv (relative to the working directory; the file and
-- its header are created when missing). Set the environment variable SCC_VALIDATION_CSV to write
-- elsewhere.

local M = {}

M.csv_path = os.getenv("SCC_VALIDATION_CSV") or "results/validation.csv"
M.columns = { "case", "resolution", "dt", "error", "wall_time_s" }

-- Seconds since the epoch with sub-second resolution (date +%s.%N), else os.time().
local function now()
  local h = io.popen("date +%s.%N 2>/dev/null")
  if h then
    local v = tonumber(h:read("*l") or "")
    h:close()
    if v then return v end
  end
  return os.time()
end

-- A wall clock: returns a function giving the wall seconds since this call.
function M.clock()
  local t0 = now()
  return function() return now() - t0 end
end

local function file_exists(path)
  local f = io.open(path, "r")
  if f then f:close() return true end
  return false
end

local function ensure_dir(path)
  local dir = path:match("^(.*)/[^/]*$")
  if dir and dir ~= "" and not file_exists(dir) then os.execute('mkdir -p "' .. dir .. '"') end
end

local function fmt(v)
  if type(v) == "number" then
    if v == math.floor(v) and math.abs(v) < 1e15 then return string.format("%d", v) end
    return string.format("%.6g", v)
  end
  return tostring(v)
end

-- Append one row {case =, resolution =, dt =, error =, wall_time_s =} to the CSV and print it.
function M.record(row)
  for _, k in ipairs { "case", "resolution", "dt", "error", "wall_time_s" } do
    if row[k] == nil then error("validation.record: missing field '" .. k .. "'", 2) end
  end
  ensure_dir(M.csv_path)
  local new = not file_exists(M.csv_path)
  local f = assert(io.open(M.csv_path, "a"))
  if new then f:write(table.concat(M.columns, ","), "\n") end
  local cells = {}
  for i, k in ipairs(M.columns) do cells[i] = fmt(row[k]) end
  f:write(table.concat(cells, ","), "\n")
  f:close()
  print(string.format("RESULT case=%s resolution=%s dt=%s error=%s wall_time_s=%s  (-> %s)",
    fmt(row.case), fmt(row.resolution), fmt(row.dt), fmt(row.error), fmt(row.wall_time_s), M.csv_path))
end

M.failures = {}

-- Check value < bound (or, with bound_kind = "<=", value <= bound); prints PASS/FAIL and keeps
-- the failure for M.finish(). NaN always fails.
function M.check(what, value, bound)
  local ok = (value == value) and value < bound
  print(string.format("%s %s = %.4g (bound < %.4g)", ok and "PASS" or "FAIL", what, value, bound))
  if not ok then M.failures[#M.failures + 1] = string.format("%s = %.4g, expected < %.4g", what, value, bound) end
  return ok
end

-- Check a condition with a message.
function M.assert(ok, what)
  print(string.format("%s %s", ok and "PASS" or "FAIL", what))
  if not ok then M.failures[#M.failures + 1] = what end
  return ok
end

-- Raise an error (non-zero exit of sccflow) when any check failed.
function M.finish(case)
  if #M.failures > 0 then
    error(case .. ": validation failed: " .. table.concat(M.failures, "; "), 0)
  end
  print(case .. ": all checks passed")
end

-- Helpers for the analyses.
function M.mean(t)
  local s = 0
  for i = 1, #t do s = s + t[i] end
  return #t > 0 and s / #t or 0 / 0
end

-- Observed order of convergence from errors e1 (coarse) and e2 (fine) at resolutions n1 < n2.
function M.order(e1, n1, e2, n2)
  return math.log(e1 / e2) / math.log(n2 / n1)
end

-- A 2D plane channel, periodic in x: walls (3 layers) below y = 0 and above y = H, fluid on the
-- lattice in between; nx particles along the period, ny across. opts: scc (the module), ny, nx,
-- height, material (a scene:material table), body_force, slip (scene:walls slip), dt_max,
-- courant, scene (further scc.scene options). Returns scene, info {l0, length, wall, fluid}.
-- The cavity is the box [0, L] x [0, H]; openings at both x ends keep the walls to x in [0, L]
-- (the periodic cell), so walls exist only at the top and bottom.
function M.channel(o)
  local scc, g = o.scc, o.scc.geometry
  local H, ny, nx = o.height, o.ny, o.nx or 16
  local l0 = H / ny
  local L = nx * l0
  local opts = { dim = 2, spacing = l0, gravity = { 0, 0 }, body_force = o.body_force,
                 periodic = { x = { 0, L } }, dt_max = o.dt_max or 2e-3,
                 courant = o.courant or 0.2, threads = o.threads or 1 }
  for k, v in pairs(o.scene or {}) do opts[k] = v end  -- further scene options
  local scene = scc.scene(opts)
  local big = 10 * H + 10 * L
  local fw = g.formwork{
    cavity = { g.box{ min = { 0, 0 }, max = { L, H } } },
    openings = { g.box{ min = { -big, -big }, max = { 0, big } },
                 g.box{ min = { L, -big }, max = { L + big, big } } } }
  local wall = scene:walls(fw, { name = "channel", slip = o.slip or "no_slip", layers = 3 })
  local mat = scene:material(o.material)
  local n = scene:fill(g.box{ min = { 0, 0 }, max = { L, H } }, mat, { formwork = fw })
  local expect_wall = 2 * 3 * nx
  if wall.particles ~= expect_wall or n ~= nx * ny then
    error(string.format("validation.channel: expected %d wall and %d fluid particles, got %d and %d",
      expect_wall, nx * ny, wall.particles, n))
  end
  return scene, { l0 = l0, length = L, wall = wall, fluid = n, nx = nx, ny = ny, height = H }
end

-- Per-particle (y, vx) of the fluid, and the row means (ny rows of height l0).
function M.profile(scene, info)
  local pos = scene:field("position", "fluid")
  local vx = scene:field("vx", "fluid")
  local ys = {}
  for i = 1, #pos do ys[i] = pos[i][2] end
  local rows, cnt = {}, {}
  for j = 1, info.ny do rows[j], cnt[j] = 0, 0 end
  for i = 1, #ys do
    local j = math.floor(ys[i] / info.l0) + 1
    if j >= 1 and j <= info.ny then rows[j] = rows[j] + vx[i]; cnt[j] = cnt[j] + 1 end
  end
  for j = 1, info.ny do rows[j] = cnt[j] > 0 and rows[j] / cnt[j] or 0 / 0 end
  return ys, vx, rows
end

function M.header(title)
  print(string.rep("=", 72))
  print(title)
  print(string.rep("=", 72))
end

return M
