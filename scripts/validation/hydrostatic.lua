-- Validation (a): hydrostatic pressure in a still tank, 2D or 3D.
--
--   sccflow scripts/validation/hydrostatic.lua                -- 2D, 20 x 20 particles
--   sccflow scripts/validation/hydrostatic.lua --set dim=3    -- 3D, 10 x 10 x 20 particles
--   options: --set n=<particles over the depth> width=<particles across> t_end=<s>
--
-- A column of liquid (rho = 1000 kg/m^3, eta = 1 Pa s) of depth D = n l0 at rest in an open tank
-- (no-slip walls, 3 layers) under gravity g = 9.81 m/s^2 settles; the pressure must become
-- p = rho g (h_s - y), with h_s the free surface MEASURED in the run (the highest fluid particle
-- over the tank centre plus l0/2, time-averaged like the pressure): the column compacts by a
-- fraction of a percent as the particles settle, so the initial D would bias the comparison.
-- Measure: over the last 20 % of the steps, the mean pressure and mean height of the fluid
-- particles of the mid-depth row (|y - h_s/2| < l0/2) in the central half of the tank (walls
-- away); error = |p_mean - rho g (h_s - y_mean)| / (rho g (h_s - y_mean)). Bound: < 2 %.

local scc = require "scc"
local V = require "scc.validation"

local dim = scc.param("dim", 2)
local l0 = scc.param("l0", 0.01)
local n = scc.param("n", 20)                          -- particles over the depth
local w = scc.param("width", dim == 2 and 20 or 10)   -- particles across (each horizontal axis)
local t_end = scc.param("t_end", 0.5)
local rho, grav = 1000, 9.81
local eta = scc.param("eta", 50)                      -- Pa s
local slip = scc.param("slip", "free_slip")           -- wall condition of the tank
local bound = scc.param("bound", 0.02)
local up = dim                                        -- index of the vertical axis

local g = scc.geometry
local D, W = n * l0, w * l0
local clock = V.clock()
local scene = scc.scene{ dim = dim, spacing = l0, gravity = dim == 2 and { 0, -grav } or { 0, 0, -grav },
                         threads = 1 }
local tank, fluid_region
if dim == 2 then
  tank = g.open_box{ min = { 0, 0 }, max = { W, D + 10 * l0 } }
  fluid_region = g.box{ min = { 0, 0 }, max = { W, D } }
else
  tank = g.open_box{ min = { 0, 0, 0 }, max = { W, W, D + 10 * l0 } }
  fluid_region = g.box{ min = { 0, 0, 0 }, max = { W, W, D } }
end
local wall = scene:walls(tank, { name = "tank", layers = 3, slip = slip })
local mat = scene:material{ name = "water", density = rho, model = "newtonian", viscosity = eta }
local nf = scene:fill(fluid_region, mat, { formwork = tank })

V.header(string.format("Hydrostatic tank %dD: l0 = %g m, depth %g m (%d particles), width %g m; %d fluid, %d wall particles",
  dim, l0, D, n, W, nf, wall.particles))

-- Is the particle in the central half of the tank (horizontally)?
local function central(pos)
  for k = 1, dim - 1 do
    if pos[k] < 0.25 * W or pos[k] > 0.75 * W then return false end
  end
  return true
end

local function surface()
  if dim == 2 then return scene:surface_height{ x = 0.5 * W, radius = 0.25 * W } end
  return scene:surface_height{ x = 0.5 * W, y = 0.5 * W, radius = 0.25 * W }
end

-- Run: a hand-written step loop (we need the step count for "the last 20 %").
local steps = {}
local info
repeat
  info = scene:step()
  steps[#steps + 1] = info
  if info.max_speed ~= info.max_speed then error("hydrostatic: NaN speed at step " .. info.step) end
  if #steps % 100 == 0 then
    print(string.format("  step %5d t = %.3f s dt = %.2e vmax = %.3e m/s  surface %.5f m",
      info.step, info.time, info.dt, info.max_speed, surface()))
  end
until info.time >= t_end - 1e-12
local nsteps = #steps

-- The averaging window: the last 20 % of the steps, run again so that each step is sampled.
-- (The run above gives the step count at this dt; we continue for 25 % more steps, which are the
-- last 20 % of the whole run.)
local extra = math.max(10, math.floor(0.25 * nsteps + 0.5))
local nrows = n + 2
local acc = { h = 0, p = 0, y = 0, k = 0 }
local row_p, row_y, row_n = {}, {}, {}
for j = 1, nrows do row_p[j], row_y[j], row_n[j] = 0, 0, 0 end
local dt_sum = 0
for s = 1, extra do
  info = scene:step()
  dt_sum = dt_sum + info.dt
  if info.max_speed ~= info.max_speed then error("hydrostatic: NaN speed at step " .. info.step) end
  local hs = surface()
  local pos = scene:field("position", "fluid")
  local p = scene:field("pressure", "fluid")
  local ym = 0.5 * hs
  local sp, sy, c = 0, 0, 0
  for i = 1, #pos do
    local q = pos[i]
    if central(q) then
      local y = q[up]
      if math.abs(y - ym) < 0.5 * l0 then sp, sy, c = sp + p[i], sy + y, c + 1 end
      local j = math.floor(y / l0) + 1
      if j >= 1 and j <= nrows then row_p[j], row_y[j], row_n[j] = row_p[j] + p[i], row_y[j] + y, row_n[j] + 1 end
    end
  end
  if c > 0 then
    acc.h, acc.p, acc.y, acc.k = acc.h + hs, acc.p + sp / c, acc.y + sy / c, acc.k + 1
  end
end
local total_steps = nsteps + extra
local hs = acc.h / acc.k
local p_mid = acc.p / acc.k
local y_mid = acc.y / acc.k
local p_exact = rho * grav * (hs - y_mid)
local err = math.abs(p_mid - p_exact) / p_exact
local wall_time = clock()

print(string.format("settled: %d steps to t = %.3f s; averaged over the last %d steps (%.0f %%)",
  total_steps, info.time, extra, 100 * extra / total_steps))
print(string.format("free surface (measured, time-averaged): h_s = %.5f m (initial fill %.5f m, settled by %.2f %%)",
  hs, D, 100 * (D - hs) / D))
print("pressure profile (central half of the tank, time-averaged rows of height l0):")
print("    y [m]     depth [m]   p_sim [Pa]   rho g depth [Pa]   rel. diff")
for j = 1, nrows do
  if row_n[j] > 0 then
    local y = row_y[j] / row_n[j]
    local pj = row_p[j] / row_n[j]
    local pe = rho * grav * (hs - y)
    print(string.format("  %8.5f   %8.5f   %10.2f   %10.2f        %s", y, hs - y, pj, pe,
      pe > 0 and string.format("%+.2f %%", 100 * (pj - pe) / pe) or "-"))
  end
end
print(string.format("mid depth: y = %.5f m, depth %.5f m below the measured surface: p = %.2f Pa, rho g depth = %.2f Pa",
  y_mid, hs - y_mid, p_mid, p_exact))
print(string.format("relative error at mid depth: %.3f %%   (wall time %.1f s)", 100 * err, wall_time))
V.record{ case = "hydrostatic_" .. dim .. "d", resolution = n, dt = dt_sum / extra, error = err,
          wall_time_s = wall_time }
V.check("hydrostatic mid-depth pressure error", err, bound)
V.assert(info.max_speed < 0.05 * math.sqrt(2 * grav * D),
  string.format("still: max speed %.3g m/s < 5 %% of sqrt(2 g D) = %.3g m/s", info.max_speed, 0.05 * math.sqrt(2 * grav * D)))
V.finish("hydrostatic")
