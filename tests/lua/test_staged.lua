-- A staged sequence: fluid added between two scene:run calls (a second layer poured on the
-- first), its checks (overlap, outside the formwork), unique ids, and a restart inside the second
-- run that passes through the addition (already in the checkpoint) and ends as the run never stopped.
local scc = require "scc"
local g = scc.geometry

local E = scc.expect
local fails = require("testutil").fails

local dir = os.tmpname() .. "_staged"
os.execute(("mkdir -p %q"):format(dir))

-- stop_at: the second run fails (as a kill would stop it) after that time; restart: a checkpoint
local function case(stop_at, restart)
  local scene = scc.scene{ dim = 2, spacing = 0.01, threads = 1 }
  local tank = g.open_box{ min = { 0, 0 }, max = { 0.2, 0.3 } }
  scene:walls(tank, { name = "tank" })
  local m = scene:material{ name = "paste", density = 2300, model = "bingham", yield_stress = 5, plastic_viscosity = 5 }
  local n1 = scene:fill(g.box{ min = { 0, 0 }, max = { 0.2, 0.05 } }, m, { formwork = tank })
  local ck = { file = dir .. "/staged.ckpt.h5", every = 0.01 }
  scene:run{ t_end = 0.03, progress = false, checkpoint = ck, restart = restart }
  -- the second layer, 0.1 m above the settled first one
  local pts = {}
  for i = 0, 9 do for j = 0, 2 do pts[#pts + 1] = 0.055 + i * 0.01; pts[#pts + 1] = 0.155 + j * 0.01 end end
  E.equal(scene:add_particles("paste", pts), 30)
  local ok, err = pcall(scene.run, scene, { t_end = 0.08, progress = false, checkpoint = ck,
    on_step = function(info) if stop_at and info.time > stop_at then error("stopped") end end })
  return scene, n1, ok, err
end

local ref, c  -- the sequence run through, and its counts (the restart test compares with them)

scc.test("a second layer poured between runs: counts, unique ids, its checks", function()
  -- the sequence run through
  local n1
  ref, n1 = case()
  c = ref:count()
  E.equal(c.fluid, n1 + 30, ("fluid after the second layer: %d, expected %d"):format(c.fluid, n1 + 30))
  local ids, seen = ref:field("id", "fluid"), {}
  for _, id in ipairs(ids) do E.that(not seen[id], "duplicate id " .. id); seen[id] = true end
  fails(function() ref:add_particles("paste", { 0.105, 0.005 }) end, "overlaps")
  fails(function() ref:add_particles("paste", { 0.5, 0.1 }) end, "outside the formwork")
end)

scc.test("stopped in the second run, continued from its checkpoint: as if never stopped", function()
  -- stopped in the second run, continued from its checkpoint
  local _, _, ok, err = case(0.055)
  E.that(not ok and tostring(err):find("stopped", 1, true), tostring(err))
  local again = case(nil, dir .. "/staged.ckpt.h5")
  E.equal(again:count().fluid, c.fluid, "particles after the restart: " .. again:count().fluid)
  local a, b = ref:field("position", "fluid", { flat = true }), again:field("position", "fluid", { flat = true })
  E.equal(#a, #b)
  for k = 1, #a do E.equal(a[k], b[k], ("position %d differs after the restart: %.17g vs %.17g"):format(k, a[k], b[k])) end
  E.equal(again:time(), ref:time())
  os.execute(("rm -rf %q"):format(dir))
end)
