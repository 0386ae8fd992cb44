-- Rigid bodies (coarse-aggregate particles) from Lua: scene:lattice_points, scene:add_body,
-- scene:body, scene:bodies, the "body" field; and their errors.
local scc = require "scc"
local g = scc.geometry

local fails = require("testutil").fails
local E = scc.expect

local l0 = 0.01
local scene = scc.scene{ dim = 2, spacing = l0, threads = 1 }
local tank = g.open_box{ min = { 0, 0 }, max = { 0.2, 0.3 } }
scene:walls(tank, { name = "tank" })
scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
scene:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }

scc.test("lattice_points, add_body and the body field", function()
  local pts = scene:lattice_points(g.box{ min = { 0, 0 }, max = { 0.2, 0.2 } }, { formwork = tank })
  E.equal(#pts, 2 * 20 * 20, "lattice_points: 400 points of 2 numbers, got " .. #pts)
  -- the points are those fill would take: none added yet
  E.equal(#scene:field("position", "fluid"), 0)

  -- a 2 x 2 aggregate in the middle, the rest mortar
  local agg, rest = require("testutil").split_box(pts, { 0.09, 0.09 }, { 0.11, 0.11 })
  E.equal(#agg, 4)
  E.equal(scene:add_particles("mortar", rest), 396)
  E.equal(scene:add_body("ca", agg), 1)
  E.equal(scene:bodies(), 1)
  local b0 = scene:body(1)
  E.that(math.abs(b0.centre[1] - 0.1) < 1e-12 and math.abs(b0.centre[2] - 0.1) < 1e-12, "centre of the 2 x 2 body")

  local bodyf = scene:field("body", "fluid")
  local members = 0
  for _, v in ipairs(bodyf) do if v == 1 then members = members + 1 else E.equal(v, 0) end end
  E.equal(members, 4)
end)

scc.test("the heavier aggregate sinks and keeps its shape", function()
  scene:run{ t_end = 0.05, progress = false }
  local b = scene:body(1)
  E.that(b.centre[2] < 0.1, "the heavier aggregate sinks: y = " .. b.centre[2])
  -- the members are still a 2 x 2 square of side l0
  local pos, bf = scene:field("position", "fluid"), scene:field("body", "fluid")
  local mine = {}
  for i, v in ipairs(bf) do if v == 1 then mine[#mine + 1] = pos[i] end end
  for i = 1, #mine do
    for j = i + 1, #mine do
      local d = math.sqrt((mine[i][1] - mine[j][1]) ^ 2 + (mine[i][2] - mine[j][2]) ^ 2)
      E.that(math.abs(d - l0) < 1e-9 or math.abs(d - l0 * math.sqrt(2)) < 1e-9, "member distance " .. d)
    end
  end
end)

scc.test("the errors of add_body, body and lattice_points", function()
  -- errors
  local s2 = scc.scene{ dim = 2, spacing = l0 }
  s2:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }
  fails(function() s2:add_body("ca", {}) end, "scene:add_body: body: no particles given")
  fails(function() s2:add_body("stone", { { 0, 0 } }) end, "scene:add_body")
  fails(function() s2:add_body("ca", { { 0, 0 } }, { speed = 1 }) end, "scene:add_body: unknown key 'speed'")
  fails(function() s2:add_body("ca", { 0, 0, 0 }) end, "scene:add_body: positions: expected a flat array of 2 n numbers")
  fails(function() scene:body(2) end, "scene:body: body: expected a body number in [1, 1], got 2")
  fails(function() s2:body(1) end, "scene:body: body: expected a body number (the scene has none), got 1")
  fails(function() s2:lattice_points(g.box{ min = { 0, 0 }, max = { 0.001, 0.001 } }) end, "no lattice point")
  fails(function() s2:lattice_points(g.box{ min = { 0, 0 }, max = { 1, 1 } }, { velocity = { 1, 0 } }) end,
        "scene:lattice_points: unknown key 'velocity'")
end)
