-- Walls, a moving gate, rebars with restraint and a fill, on a small 2D tank; runs a few steps.
local scc = require "scc"
local g = scc.geometry
local E = scc.expect

local l0 = 0.01
local tank = g.open_box{ min = { 0, 0 }, max = { 0.12, 0.06 } }
local gate = g.box{ min = { 0.04, 0 }, max = { 0.05, 0.06 } }  -- slides up into a slot

scc.test("walls, a moving gate, rebars and fills: handles, errors, counts", function()
  local scene = scc.scene{ dim = 2, spacing = l0, threads = 1 }
  local walls = scene:walls(tank, { name = "tank", slip = { tau_sy = 148, eta_s = 4.36 }, layers = 3 })
  E.that(walls.name == "tank" and walls.id == 0 and walls.particles > 0)
  E.that(tostring(walls):find("scc.wall(tank, ", 1, true))

  local ok, err = pcall(function() scene:walls(tank, { name = "t2", slip = { tau_sy = -1 } }) end)
  E.that(not ok and err:find("scene:walls: slip: tau_sy: expected >= 0, got -1", 1, true), err)
  ok, err = pcall(function() scene:walls(tank, { name = "t2", slip = { tau = 1 } }) end)
  E.that(not ok and err:find("scene:walls: slip: unknown key 'tau'", 1, true), err)
  ok, err = pcall(function() scene:walls(tank, { name = "t2", layers = 0 }) end)
  E.that(not ok and err:find("scene:walls: layers: expected in [1, 6], got 0", 1, true), err)
  ok, err = pcall(function() scene:walls(tank, { name = "tank" }) end)
  E.that(not ok and err:find("scene:walls: wall.name: 'tank' is already defined", 1, true), err)

  -- a gate that slides up into a slot, driven by its velocity
  local gw = scene:solid_wall(gate, { name = "gate", slip = "free_slip",
                                      hidden_region = { min = { 0.03, 0.06 }, max = { 0.06, 1 } } })
  E.that(gw.name == "gate" and gw.id == 1)
  local calls = 0
  scene:moving_wall(gw, { velocity = function(t) calls = calls + 1; return 0, 0.5 end })

  -- one bar in the horizontal room, with the Eq. 17 restraint of concrete No. 1
  local bar = g.bar{ center = { 0.09, 0.01 }, radius = 0.003 }
  local r = scc.materials.restraint("concrete_1")
  r.reach = 0.02
  local rb = scene:rebars(bar, { name = "bar", restraint = r })
  E.that(rb.id == 2 and rb.particles > 0)

  local paste = scene:material{ name = "paste", density = 2300, model = "bingham", viscosity = 50, yield_stress = 5 }
  local n = scene:fill(g.box{ min = { 0, 0 }, max = { 0.04, 0.04 } }, paste, { formwork = tank })
  E.equal(n, 16, "fill count " .. n)
  ok, err = pcall(function() scene:fill(g.box{ min = { 0, 0 }, max = { 0.04, 0.04 } }, paste, { formwork = tank }) end)
  -- a second fill of the same region is only found when the scene starts (overlap check)
  E.that(ok)
  local s2 = scc.scene{ dim = 2, spacing = l0 }
  local w2 = s2:material{ name = "w" }
  E.equal(s2:fill(g.box{ min = { 0, 0 }, max = { 0.04, 0.04 } }, w2,
                 { exclude = { g.box{ min = { 0, 0 }, max = { 0.02, 0.02 } } } }), 12, "exclude takes 4 out")

  -- the scene with the double fill refuses to start; build a clean one for the run
  ok, err = pcall(function() scene:step() end)
  E.that(not ok and err:find("scene:step: fill: fluid particle at", 1, true), err)
end)

scc.test("a small tank with a lifted gate runs a few steps", function()
  local s = scc.scene{ dim = 2, spacing = l0, threads = 1 }
  s:walls(tank, { name = "tank" })
  local sg = s:solid_wall(gate, { name = "gate" })
  local lifted = {}
  s:moving_wall("gate", function(t) lifted[#lifted + 1] = t; return 0, 0.1 * t end)
  local m = s:material{ name = "paste", density = 2300, model = "bingham", viscosity = 50, yield_stress = 5 }
  E.equal(s:fill(g.box{ min = { 0, 0 }, max = { 0.04, 0.04 } }, m, { formwork = tank }), 16)
  local c = s:count()
  E.that(c.fluid == 16 and c.wall > 0 and c.dummy > 0 and c.boundary == c.wall + c.dummy)
  local res = s:run{ t_end = 1, max_steps = 3, progress = false }
  E.that(res.steps == 3 and res.stop_reason == "steps")
  E.that(#lifted >= 1, "the wall motion is called")
  local h = s:surface_height{ x = 0.02 }
  E.that(h > 0.02 and h < 0.05, "surface height " .. h)
  local st = s:box_stats{ min = { 0, 0 }, max = { 0.04, 0.04 }, field = "pressure", material = m }
  E.that(st.count > 0 and st.mean == st.mean)
end)
