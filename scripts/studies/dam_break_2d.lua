-- The front of a 2D water dam break under two free-surface settings, side by side (issue 10,
-- docs/validation.md (i)): how much does a scene option move a Newtonian splash?
--
--   sccflow scripts/studies/dam_break_2d.lua --quiet --set a=0.1 --set l0=0.0025 \
--     --set option=surface_open_count --set values=0,0.75
--
-- A square column of water a x a (a = 0.1 m) at the left wall of an open tank 4a long and 2a high,
-- no-slip walls, let go at t = 0. Printed every `every` s (0.025) until t_end (0.3 s): the
-- dimensionless time T = t sqrt(2 g / a) and the front Z = x_front / a of each run, the form in
-- which Martin and Moyce (1952) give their measurements (not compared here: their front lags the
-- first instants of a numerical one, whose gate is gone at t = 0). One scene per value of the
-- option, run one after the other on `threads` threads (1).
local scc = require "scc"
local g = scc.geometry

local a = scc.param("a", 0.1)            -- m, column width and height
local l0 = scc.param("l0", 0.0025)       -- m
local t_end = scc.param("t_end", 0.3)    -- s
local every = scc.param("every", 0.025)  -- s
local option = scc.param("option", "surface_open_count")
local values = scc.param_list("values", "0,0.75")
local threads = scc.param("threads", 1)

local fronts, times = {}, {}
for k, v in ipairs(values) do
  local scene = scc.scene{ dim = 2, spacing = l0, threads = threads, [option] = v }
  local tank = g.open_box{ min = { 0, 0 }, max = { 4 * a, 2 * a } }
  scene:walls(tank, { name = "tank", slip = "no_slip" })
  local water = scene:material{ name = "water", density = 1000, model = "newtonian", viscosity = 1e-3 }
  scene:fill(g.box{ min = { 0, 0 }, max = { a, a } }, water, { formwork = tank })
  fronts[k] = {}
  local t = 0
  while t < t_end - 1e-9 do
    scene:run{ t_end = math.min(t + every, t_end), progress = false }
    t = scene:time()
    if k == 1 then times[#times + 1] = t end
    fronts[k][#fronts[k] + 1] = scene:flow_front{ axis = "x", sign = 1 } / a
  end
  scene:close()
end

local head = { "       t (s)      T" }
for _, v in ipairs(values) do head[#head + 1] = ("  Z (%s = %s)"):format(option, tostring(v)) end
print(table.concat(head))
for i, t in ipairs(times) do
  local row = { ("%12.3f %6.3f"):format(t, t * math.sqrt(2 * 9.81 / a)) }
  for k = 1, #values do row[#row + 1] = ("%16.3f"):format(fronts[k][i] or 0 / 0) end
  print(table.concat(row, " "))
end
