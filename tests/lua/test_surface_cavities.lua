-- surface_open_count (docs/method.md step 7): a set of free-surface particles in which no particle
-- has fewer than s N0 neighbours is a closed cavity inside the fluid and loses its flags; the open
-- surface keeps them. A 2D block of water on a square lattice with a hole of two sites in its
-- middle: the particles around the hole have two neighbours fewer (10 of N0 = 12) and a number
-- density below beta n0, so the plain test flags them as free surface; with s = 0.75 they take
-- part in the PPE, while the top row (8 neighbours, 0.67 N0) stays flagged. Under a second.
local scc = require "scc"
local g = scc.geometry
local E = scc.expect

local l0 = 0.01
local hole = { { 9, 9 }, { 10, 9 } }  -- lattice sites left empty (i, j), in the block's middle

local function is_hole(i, j)
  for _, h in ipairs(hole) do if h[1] == i and h[2] == j then return true end end
  return false
end

-- One step of the block; returns the surface flags and positions of the fluid, and the report.
local function one_step(s_open)
  local s = scc.scene{ dim = 2, spacing = l0, dt_max = 1e-4, threads = 1, surface_open_count = s_open }
  s:walls(g.open_box{ min = { 0, 0 }, max = { 0.2, 0.3 } }, { name = "tank" })
  s:material{ name = "water", density = 1000, model = "newtonian", viscosity = 1e-3 }
  local xy = {}
  for j = 0, 19 do
    for i = 0, 19 do
      if not is_hole(i, j) then
        xy[#xy + 1] = (i + 0.5) * l0
        xy[#xy + 1] = (j + 0.5) * l0
      end
    end
  end
  E.equal(s:add_particles("water", xy), 400 - #hole)
  local rep = s:step()
  local flags, pos = s:field("surface", "fluid"), s:field("position", "fluid")
  s:close()
  return flags, pos, rep
end

-- Flagged particles near the hole (within 2 l0 of its centre) and in the top row.
local function count(flags, pos)
  local cx, cy = 10 * l0, 9.5 * l0
  local near, top = 0, 0
  for k = 1, #flags do
    if flags[k] == 1 then
      local x, y = pos[k][1], pos[k][2]
      if math.sqrt((x - cx) ^ 2 + (y - cy) ^ 2) < 2 * l0 then near = near + 1 end
      if y > 19 * l0 then top = top + 1 end
    end
  end
  return near, top
end

scc.test("surface_open_count: a closed cavity loses its flags, the open surface keeps them", function()
  local f0, p0, r0 = one_step(0)
  local f1, p1, r1 = one_step(0.75)
  local near0, top0 = count(f0, p0)
  local near1, top1 = count(f1, p1)
  print(("flagged around the hole: %d plain, %d with s = 0.75; in the top row: %d and %d; cavity_particles %d and %d")
    :format(near0, near1, top0, top1, r0.cavity_particles, r1.cavity_particles))
  E.that(near0 >= 2, ("the plain test should flag the hole's rim: %d flagged"):format(near0))
  E.equal(near1, 0)
  E.equal(r0.cavity_particles, 0)
  E.equal(r1.cavity_particles, near0)
  E.that(top0 >= 18, ("the top row should be free surface: %d of 20 flagged"):format(top0))
  E.equal(top1, top0)
end)

scc.test("surface_open_count: out of range is an error", function()
  E.error(function() scc.scene{ dim = 2, spacing = 0.02, surface_open_count = 1.5 } end, "surface_open_count", "1.5")
  E.error(function() scc.scene{ dim = 2, spacing = 0.02, surface_open_count = -0.1 } end, "surface_open_count", "-0.1")
end)
