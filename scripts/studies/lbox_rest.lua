-- Concrete at rest behind the closed gate of the 2D L-box (SPMP, VGM concrete No. 1, wall slip and
-- rebar restraint as in the L-box cases; the gate is never lifted): how still does it stay, at each
-- time step? A resting concrete should keep its shear strain (the VGM structure breakdown of
-- Eqs. 6-7 grows only on the yielded branch) and come to rest; velocity noise that grows with dt
-- breaks the structure down before the gate is even opened.
--   sccflow scripts/studies/lbox_rest.lua [--set dts=0.0005,0.002,0.008] [--set times=0.2,1,3]
--        [--set spacing=0.02] [--scene KEY=VALUE]
-- Prints, per dt: the mean pressure after the first step against the hydrostatic mean
-- rho g (h - y) over the fluid (h: highest particle + l0/2), then at each time the mean shear
-- rate, the mean shear strain, and the mean and largest speed of the concrete.
local scc = require "scc"
local lbox = require "scc.lbox"

local dts = scc.param_list("dts", "0.0005,0.002,0.008")
local times = scc.param_list("times", "0.2,1,3")
local spacing = scc.param("spacing", 0.02)

local function mean(t)
  local s = 0
  for i = 1, #t do s = s + t[i] end
  return s / #t
end

print(("2D L-box, concrete No. 1 at rest behind the closed gate, l0 = %g mm"):format(spacing * 1000))
print("dt(ms)   t(s)  mean gdot(1/s)  mean strain  mean |u|(m/s)  max |u|(m/s)")
for _, dt in ipairs(dts) do
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  local scene = lbox.build(m, { dim = 2, spacing = spacing, gate_start = 1e9, wall_slip = wall_slip, restraint = restraint,
    scene = { dt_max = dt, courant = 0.2, threads = 1 } })
  scene:run{ t_end = dt, progress = false }
  local x, pr = scene:field("position", "fluid"), scene:field("pressure", "fluid")
  local top = -math.huge
  for i = 1, #x do top = math.max(top, x[i][2]) end
  local h, hyd = top + spacing / 2, {}
  for i = 1, #x do hyd[i] = m.density * 9.81 * (h - x[i][2]) end
  print(("%6.2f  after the first step: mean pressure %.0f Pa, hydrostatic %.0f Pa (%.0f %%)"):format(
        dt * 1000, mean(pr), mean(hyd), 100 * mean(pr) / mean(hyd)))
  for _, t in ipairs(times) do
    scene:run{ t_end = t, progress = false }
    local v = scene:field("velocity", "fluid")
    local speed, vmax = {}, 0
    for i = 1, #v do
      speed[i] = math.sqrt(v[i][1] ^ 2 + v[i][2] ^ 2)
      vmax = math.max(vmax, speed[i])
    end
    print(("%6.2f %6g  %14.3e  %11.3e  %13.2e  %12.2e"):format(dt * 1000, t, mean(scene:field("shear_rate", "fluid")),
          mean(scene:field("shear_strain", "fluid")), mean(speed), vmax))
  end
  scene:close()
end
