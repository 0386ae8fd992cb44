-- Time-step dependence of a 2D Newtonian dam break (0.1 x 0.2 m column of eta Pa s in a 0.4 m
-- open tank, l0 = 5 mm, courant 0.9 so that dt = dt_max): the front and the height at the back
-- wall at 0.1, 0.2 and 0.3 s for each dt_max, with the collision guard's distance and restitution
-- and the PPE's density weight and guard_time as options, to find which term makes the result depend on dt
-- (docs/benchmarks.md, "Where the dt error comes from").
--   sccflow scripts/studies/dam_break_dt.lua --quiet [--set dts=0.00025,0.0005,0.001,0.002]
--        [--set eta=10] [--set l0=0.005] [--set cd=0.8] [--set e=0.2] [--set gamma=0.01] [--set gt=0.001]
local scc = require "scc"
local g = scc.geometry
local l0 = scc.param("l0", 0.005)
local eta = scc.param("eta", 10)
for _, dt in ipairs(scc.param_list("dts", "0.00025,0.0005,0.001,0.002")) do
  local scene = scc.scene{ dim = 2, spacing = l0, dt_max = dt, courant = 0.9, threads = 1,
                           collision_distance = scc.param("cd", 0.8), collision_restitution = scc.param("e", 0.2), density_weight = scc.param("gamma", 0.01),
                           guard_time = scc.param("gt", nil) }
  local tank = g.open_box{ min = { 0, 0 }, max = { 0.4, 0.3 } }
  scene:walls(tank, { name = "tank", slip = "no_slip" })
  local m = scene:material{ name = "f", density = 1000, model = "newtonian", viscosity = eta }
  scene:fill(g.box{ min = { 0, 0 }, max = { 0.1, 0.2 } }, m, { formwork = tank })
  local line = ("dt %5.2f ms:"):format(dt * 1000)
  local steps = 0
  for _, t in ipairs{ 0.1, 0.2, 0.3 } do
    local r = scene:run{ t_end = t, progress = false }
    steps = steps + r.steps
    line = line .. ("  t=%.1f front %.2f mm h0 %.2f mm"):format(t, scene:flow_front{ axis = "x", sign = 1 } * 1000,
      scene:surface_height{ x = 0.005 } * 1000)
  end
  print(line .. "  steps " .. steps)
  scene:close()
end
