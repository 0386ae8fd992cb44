-- Fluid that leaves the formwork (here: over the rim of a shallow open tank) stops the run with a
-- message naming the particle, where it is and what happened; the frames written so far stay.
local scc = require "scc"
local dir = os.getenv("TMPDIR") or "/tmp"
local out = dir .. "/scc_test_leak_" .. tostring(os.time()) .. ".h5"
local scene = scc.scene{ dim = 2, spacing = 0.01 }
local tank = scc.geometry.open_box{ min = { 0, 0 }, max = { 0.1, 0.03 } }
scene:walls(tank, { name = "tank" })
local water = scene:material{ name = "water", density = 1000, model = "newtonian", viscosity = 0.01 }
-- a column standing above the rim spills over the side walls
scene:add_particles(water, (function()
  local pts = {}
  for i = 0, 9 do for j = 0, 19 do pts[#pts + 1] = { 0.005 + 0.01 * i, 0.005 + 0.01 * j } end end
  return pts
end)())
local ok, msg = pcall(function() return scene:run{ t_end = 3, output = out, every = 0.05, progress = false } end)
assert(not ok, "the run should stop when fluid leaves the formwork")
print(msg)
assert(msg:find("has left the formwork", 1, true), msg)
assert(msg:find("material 'water'", 1, true), msg)
assert(msg:find("test_leak.lua:", 1, true), "the message names the script line: " .. msg)
local f = io.open(out, "rb")
assert(f, "the frames written before the error are kept in " .. out)
f:close()
os.remove(out)
os.remove((out:gsub("%.h5$", ".xmf")))
print("ok")

-- A particle placed outside the formwork is refused when the scene starts.
do
  local s = scc.scene{ dim = 2, spacing = 0.01 }
  s:walls(scc.geometry.open_box{ min = { 0, 0 }, max = { 0.1, 0.1 } }, { name = "b" })
  local m = s:material{ name = "c", density = 2300, model = "newtonian", viscosity = 1 }
  s:add_particles(m, { { 0.5, 0.05 } })
  local ok2, msg2 = pcall(function() return s:run{ t_end = 0.01, progress = false } end)
  assert(not ok2 and msg2:find("lies outside the formwork", 1, true), msg2)
  print(msg2)
end

-- Lengths in millimetres by mistake: the fill finds no lattice point and says so.
do
  local s = scc.scene{ dim = 3, spacing = 10 }
  local b = scc.geometry.open_box{ min = { 0, 0, 0 }, max = { 1, 1, 1 } }
  local m = s:material{ name = "c", density = 2300, model = "newtonian", viscosity = 1 }
  local ok3, msg3 = pcall(function()
    return s:fill(scc.geometry.box{ min = { 0, 0, 0 }, max = { 0.5, 0.5, 0.5 } }, m, { formwork = b })
  end)
  assert(not ok3 and msg3:find("no lattice point of spacing 10 m", 1, true), msg3)
  print(msg3)
end
print("ok")
