-- surface_hysteresis (docs/method.md step 7): a fluid particle on the free surface stays on it
-- until its number density or its neighbour count passes a margin. A column of concrete No. 1
-- (VGM, 20 mm, 2D) that has slumped in an open box for 3 s: without the margin the surface flags
-- of its resting surface flip hundreds of times in 100 steps (a neighbour crossing re changes the
-- count by one, and the particle's pressure jumps between 0 and its depth's), with h = 0.1 a few
-- times. About 5 s on one thread.
local scc = require "scc"
local lbox = require "scc.lbox"
local g = scc.geometry
local E = scc.expect

local function flips(h)
  local s = scc.scene{ dim = 2, spacing = 0.02, dt_max = 0.002, threads = 1, surface_hysteresis = h }
  s:walls(g.open_box{ min = { 0, 0 }, max = { 0.6, 0.4 } }, { name = "form" })
  local m = lbox.paper_concrete(1)
  s:material(m)
  s:fill(g.box{ min = { 0, 0 }, max = { 0.2, 0.3 } }, m.name)
  s:run{ t_end = 3, progress = false }
  local last, count = s:field("surface", "fluid"), 0
  for _ = 1, 100 do
    s:run{ t_end = s:time() + 0.002, progress = false }
    local now = s:field("surface", "fluid")
    for i = 1, #now do if now[i] ~= last[i] then count = count + 1 end end
    last = now
  end
  s:close()
  return count
end

scc.test("surface_hysteresis: the surface flags of a resting deposit stop flipping", function()
  local plain, held = flips(0), flips(0.1)
  print(("surface flag flips in 100 steps: %d without the margin, %d with h = 0.1"):format(plain, held))
  E.that(plain > 100, ("without the margin the flags should chatter: %d flips"):format(plain))
  E.that(held * 5 < plain, ("h = 0.1 should take out most flips: %d against %d"):format(held, plain))
end)

scc.test("surface_hysteresis: out of range is an error", function()
  E.error(function() scc.scene{ dim = 2, spacing = 0.02, surface_hysteresis = 0.6 } end, "surface_hysteresis", "h = 0.6")
  E.error(function() scc.scene{ dim = 2, spacing = 0.02, surface_hysteresis = -0.1 } end, "surface_hysteresis", "h = -0.1")
end)
