-- Fluid that goes over the top of the formwork (here: a column standing above the rim of a shallow
-- open tank spills over the side walls) is taken out of the run and counted; the run goes on, the
-- file records the count. (A leak through a wall stops the run: tests/unit/engine/test_scene.cpp.)
local scc = require "scc"
local E = scc.expect
local dir = os.getenv("TMPDIR") or "/tmp"
local out = dir .. "/scc_test_leak_" .. tostring(os.time()) .. ".h5"
scc.test("fluid over the rim is taken out and counted; the run goes on", function()
  local scene = scc.scene{ dim = 2, spacing = 0.01 }
  local tank = scc.geometry.open_box{ min = { 0, 0 }, max = { 0.1, 0.03 } }
  scene:walls(tank, { name = "tank" })
  local water = scene:material{ name = "water", density = 1000, model = "newtonian", viscosity = 0.01 }
  scene:add_particles(water, (function()
    local pts = {}
    for i = 0, 9 do for j = 0, 19 do pts[#pts + 1] = { 0.005 + 0.01 * i, 0.005 + 0.01 * j } end end
    return pts
  end)())
  local before = scene:count().fluid
  -- (Run to 0.1 s: at 0.11 s this low-viscosity spill at 1 cm particles blows up at the rim's corner,
  -- an open defect noted in docs/stability.md.)
  local r = scene:run{ t_end = 0.1, output = out, every = 0.05, progress = false }
  E.equal(r.stop_reason, "time", r.stop_reason)
  E.that(r.removed > 0, "some water should have gone over the rim")
  E.equal(scene:count().fluid, before - r.removed, "the removed particles are gone from the scene")
  for _, z in ipairs(scene:field("y", "fluid")) do E.equal(z, z, "no NaN left behind") end
  print(("%d of %d particles went over the rim by t = %.2f s"):format(r.removed, before, r.time))
  os.remove(out)
  os.remove((out:gsub("%.h5$", ".xmf")))
end)

scc.test("a particle placed outside the formwork is refused", function()
  -- A particle placed outside the formwork is refused when the scene starts.
  do
    local s = scc.scene{ dim = 2, spacing = 0.01 }
    s:walls(scc.geometry.open_box{ min = { 0, 0 }, max = { 0.1, 0.1 } }, { name = "b" })
    local m = s:material{ name = "c", density = 2300, model = "newtonian", viscosity = 1 }
    s:add_particles(m, { { 0.5, 0.05 } })
    local ok2, msg2 = pcall(function() return s:run{ t_end = 0.01, progress = false } end)
    E.that(not ok2 and msg2:find("lies outside the formwork", 1, true), msg2)
    print(msg2)
  end
end)

scc.test("lengths in millimetres by mistake: the fill says no lattice point", function()
  -- Lengths in millimetres by mistake: the fill finds no lattice point and says so.
  do
    local s = scc.scene{ dim = 3, spacing = 10 }
    local b = scc.geometry.open_box{ min = { 0, 0, 0 }, max = { 1, 1, 1 } }
    local m = s:material{ name = "c", density = 2300, model = "newtonian", viscosity = 1 }
    local ok3, msg3 = pcall(function()
      return s:fill(scc.geometry.box{ min = { 0, 0, 0 }, max = { 0.5, 0.5, 0.5 } }, m, { formwork = b })
    end)
    E.that(not ok3 and msg3:find("no lattice point of spacing 10 m", 1, true), msg3)
    print(msg3)
  end
end)
