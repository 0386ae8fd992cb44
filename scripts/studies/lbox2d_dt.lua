-- Time-step convergence of the 2D L-box (SPMP, VGM concrete No. 1, wall slip, rebar restraint, the
-- paper's constants) at one spacing: for each dt_max, the heights I-IV and the front at given times,
-- the steps and the wall time, as a table; the last column is the largest height difference from
-- the smallest dt_max at the last time. 2D, so a study of many dt runs in minutes.
--   sccflow scripts/studies/lbox2d_dt.lua [--set dts=0.0005,0.001,0.002,0.004,0.008]
--        [--set times=1,2,5,10,20] [--set spacing=0.01] [--set slip=0] [--set restraint=0] [--set newtonian=ETA] [--set gate_time=2.5] [--scene KEY=VALUE: a scene option, e.g. solver_tolerance=1e-4]
local scc = require "scc"
local lbox = require "scc.lbox"

local dts = scc.param_list("dts", "0.0005,0.001,0.002,0.004,0.008")
local times = scc.param_list("times", "1,2,5,10,20")
local spacing = scc.param("spacing", 0.01)
local courant = scc.param("courant", 0.2)

local function one(dt)
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  local eta = scc.param("newtonian", 0)  -- > 0: a Newtonian fluid of this viscosity (Pa s) instead
  if eta > 0 then m = { name = "newtonian", density = m.density, model = "newtonian", viscosity = eta } end
  local scene_opts = { dt_max = dt, courant = courant, threads = 1 }
  local scene, info = lbox.build(m, { dim = 2, spacing = spacing,
    wall_slip = scc.param("slip", 1) ~= 0 and wall_slip or nil,
    restraint = scc.param("restraint", 1) ~= 0 and restraint or nil,
    gate_time = scc.param("gate_time", 2.5), scene = scene_opts })
  local rows, wall, steps, itv, itp = {}, 0, 0, 0, 0
  for _, t in ipairs(times) do
    local ok, r = pcall(scene.run, scene, { t_end = t, progress = false })
    if not ok then
      rows[#rows + 1] = { t = t, error = tostring(r):sub(1, 120) }
      break
    end
    wall, steps = wall + r.wall_time, steps + r.steps
    itv, itp = itv + r.viscosity_iterations, itp + r.pressure_iterations
    local h = lbox.heights(scene, info)
    rows[#rows + 1] = { t = t, h = h, front = scene:flow_front{ axis = "x", sign = 1 }, steps = steps, wall = wall,
                         it = ("%5.1f/%4.1f"):format(itv / math.max(steps, 1), itp / math.max(steps, 1)) }
  end
  scene:close()
  return rows
end

local results = {}
for k, dt in ipairs(dts) do results[k] = one(dt) end
local function mm(v) return v == v and ("%6.1f"):format(v * 1000) or "    --" end
print(("2D L-box, concrete No. 1, l0 = %g mm, courant %g (sccflow --scene options apply over these)"):format(
      spacing * 1000, courant))
print("dt_max(ms)  t(s)    h_I   h_II  h_III   h_IV  front  steps  wall(s)  max|dh| vs first (mm)  iterations v/p per step")
for k, dt in ipairs(dts) do
  for j, row in ipairs(results[k]) do
    if row.error then
      print(("%9.2f %5g  error: %s"):format(dt * 1000, row.t, row.error))
    else
      local ref = results[1][j]
      local d = 0 / 0
      if ref and ref.h then
        d = 0
        for i = 1, 4 do
          local a, b = row.h[i], ref.h[i]
          if a == a and b == b then d = math.max(d, math.abs(a - b)) end
        end
      end
      print(("%9.2f %5g  %s %s %s %s %s %6d %8.1f  %s  %s"):format(dt * 1000, row.t, mm(row.h[1]), mm(row.h[2]),
            mm(row.h[3]), mm(row.h[4]), mm(row.front), row.steps, row.wall, mm(d), row.it))
    end
  end
end
