-- A small 3D dam break of water in an open box (Newtonian, no slip).
--   sccflow scripts/cases/dam_break.lua --set l0=0.02 --set t_end=1
local scc = require "scc"
local g = scc.geometry

local l0 = scc.param("l0", 0.025)       -- m
local t_end = scc.param("t_end", 0.5)    -- s
-- A checkpoint to continue from (sccflow ... --restart FILE), every checkpoint_every s.
local checkpoint = scc.param("checkpoint", "")
local checkpoint_every = scc.param("checkpoint_every", 0.1)   -- s

local scene = scc.scene{ dim = 3, spacing = l0 }
local tank = g.open_box{ min = { 0, 0, 0 }, max = { 0.6, 0.15, 0.3 } }
scene:walls(tank, { name = "tank", slip = "no_slip" })
local water = scene:material{ name = "water", density = 1000, model = "newtonian", viscosity = 1e-3 }
local n = scene:fill(g.box{ min = { 0, 0, 0 }, max = { 0.2, 0.15, 0.2 } }, water, { formwork = tank })
print(("dam break: %d fluid particles, l0 = %g m"):format(n, l0))

local result = scene:run{
  t_end = t_end, output = scc.output_dir("dam_break.h5"), every = 0.05,
  checkpoint = checkpoint ~= "" and { file = checkpoint, every = checkpoint_every } or nil,
  probes = { every = 0.01, csv = scc.output_dir("dam_break_probes.csv"), columns = {
    front = function(s) return s:flow_front{ axis = "x", sign = 1 } end,
    h_wall = function(s) return s:surface_height{ x = 0.01, y = 0.075 } end,
  } },
}
print(("result: %d steps, t = %.3f s, front at x = %.3f m (%s)"):format(
  result.steps, result.time, result.probes.front[#result.probes.front], result.stop_reason))
