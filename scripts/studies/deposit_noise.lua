-- Where the velocity noise of a resting deposit sits (issue 10): the 2D L-box (SPMP, concrete
-- No. 1, wall slip, rebar restraint, 20 mm, gate lifted in 2.5 s) run to t_end, then stepped
-- `steps` more steps one at a time. Prints, for the free-surface particles and the rest: the mean
-- and largest speed, the share on the yielded branch; over the traced steps: how often a surface
-- flag flipped, the rms change of the pressure from step to step, and the lag-1 autocorrelation of
-- the velocity about each particle's mean (near -0.5: a velocity that flips sign every step; near
-- 1: a smooth motion). Scene options with --scene (surface_hysteresis, dt via --set dt=).
--   sccflow scripts/studies/deposit_noise.lua [--set t_end=30] [--set dt=0.002] [--set steps=50]
--        [--scene surface_hysteresis=0.1]
local scc = require "scc"
local lbox = require "scc.lbox"

local spacing = scc.param("spacing", 0.02)
local t_end = scc.param("t_end", 30)
local dt = scc.param("dt", 0.002)
local steps = math.tointeger(scc.param("steps", 50)) or error("steps: expected an integer")

local m, wall_slip, restraint = lbox.paper_concrete(1)
local scene, info = lbox.build(m, { dim = 2, spacing = spacing, wall_slip = wall_slip, restraint = restraint,
                                    gate_time = 2.5, scene = { dt_max = dt, threads = 1 } })
local r = scene:run{ t_end = t_end, progress = false }

local fluid = function(name) return scene:field(name, "fluid") end
local n = #fluid("surface")
local vs, ps = {}, {}
local flips, last = 0, fluid("surface")
for k = 1, steps do
  scene:run{ t_end = scene:time() + dt, progress = false }
  local s = fluid("surface")
  for i = 1, n do if s[i] ~= last[i] then flips = flips + 1 end end
  last = s
  vs[k], ps[k] = fluid("velocity"), fluid("pressure")
end

-- Lag-1 autocorrelation of u - mean_t(u), all particles and components together.
local num, den = 0, 0
for i = 1, n do
  for c = 1, 2 do
    local mean = 0
    for k = 1, steps do mean = mean + vs[k][i][c] end
    mean = mean / steps
    for k = 1, steps do
      local d = vs[k][i][c] - mean
      den = den + d * d
      if k > 1 then num = num + d * (vs[k - 1][i][c] - mean) end
    end
  end
end
local dp2, cnt = 0, 0
for k = 2, steps do for i = 1, n do dp2 = dp2 + (ps[k][i] - ps[k - 1][i]) ^ 2; cnt = cnt + 1 end end

local surface, branch, v = fluid("surface"), fluid("branch"), vs[steps]
local groups = { { name = "surface", sel = function(i) return surface[i] == 1 end },
                 { name = "interior", sel = function(i) return surface[i] ~= 1 end } }
local h = lbox.heights(scene, info)
print(string.format("2D L-box, %.0f mm, dt %.2g ms: t = %.2f s (%d steps to t_end, %.1f s wall); h I-IV %.1f / %.1f / %.1f / %.1f mm",
                    spacing * 1e3, dt * 1e3, scene:time(), r.steps, r.wall_time, h[1] * 1e3, h[2] * 1e3, h[3] * 1e3, h[4] * 1e3))
for _, g in ipairs(groups) do
  local k, sum, top, yielded = 0, 0, 0, 0
  for i = 1, n do
    if g.sel(i) then
      local sp = math.sqrt(v[i][1] ^ 2 + v[i][2] ^ 2)
      k, sum, top = k + 1, sum + sp, math.max(top, sp)
      if branch[i] == 2 then yielded = yielded + 1 end
    end
  end
  print(string.format("%-8s %4d particles: speed mean %.2e, largest %.2e m/s; yielded %.0f %%", g.name, k,
                      k > 0 and sum / k or 0, top, k > 0 and 100 * yielded / k or 0))
end
print(string.format("over %d steps: %d surface-flag flips, pressure change per step (rms) %.1f Pa, velocity lag-1 autocorrelation %.2f",
                    steps, flips, math.sqrt(dp2 / math.max(cnt, 1)), den > 0 and num / den or 0))
