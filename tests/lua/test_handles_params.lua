-- The parameter registry seen from Lua (scc.parameters, aliases, range messages), material and wall
-- handles as userdata (plain tables rejected), and the flat form of scene:field.
local scc = require "scc"

local fails = require("testutil").fails
local E = scc.expect

scc.test("the parameter registry: every key once, with default and allowed values", function()
  -- registry: every scene key once, in declaration order, with its default and allowed values
  local P = scc.parameters()
  local by_key = {}
  for _, p in ipairs(P.scene) do
    E.that(not by_key[p.key], "duplicate key " .. p.key)
    by_key[p.key] = p
  end
  E.that(P.scene[1].key == "dim" and P.scene[1].default == 3 and P.scene[1].allowed == "in [2, 3]")
  E.that(by_key.courant.allowed == "in (0, 1]" and by_key.courant.type == "number")
  E.equal(by_key.solver_tolerance.aliases[1], "tolerance")
  E.that(by_key.pressure_solver.type == "choice" and by_key.pressure_solver.default == "cg")
  E.that(by_key.gravity.type == "vector" and by_key.gravity.default[3] == -9.81)
  E.that(by_key.origin.binding and by_key.periodic.binding)
  local run_keys = {}
  for _, p in ipairs(P.run) do run_keys[p.key] = p end
  E.that(run_keys.t_end.default == 1 and run_keys.output_every.aliases[1] == "every" and run_keys.on_step.binding)
end)

local s = scc.scene{ dim = 2, spacing = 0.01, tolerance = 1e-6, max_iterations = 50 }
local w  -- the material handle (its test makes it; the next ones use it)

scc.test("range messages name the key as written, aliases included", function()
  -- range messages name the key as written, aliases included; the engine checks the same ranges
  fails(function() scc.scene{ courant = 2 } end, "scc.scene: courant: expected in (0, 1], got 2")
  fails(function() scc.scene{ tolerance = 1 } end, "scc.scene: tolerance: expected in (0, 0.01], got 1")
  fails(function() scc.scene{ max_iterations = 0 } end, "scc.scene: max_iterations: expected > 0, got 0")
  fails(function() scc.scene{ preconditioner = "ilu" } end, 'scc.scene: preconditioner: expected one of "jacobi", "ichol", got "ilu"')
  fails(function() scc.scene{ body_force = { 0, 0 / 0 } } end, "scc.scene: body_force: expected finite numbers")
  fails(function() s:run{ every = -1 } end, "scene:run: every: expected > 0, got -1")
end)

scc.test("material handles: read-only userdata, plain tables refused", function()
  -- material handle
  w = s:material{ name = "w", density = 1000 }
  E.that(type(w) == "userdata" and w.name == "w" and w.id == 0 and w.density == 1000 and w.model == "newtonian")
  E.that(w.colour == nil and tostring(w) == "scc.material(w, newtonian)")
  fails(function() w.name = "x" end, "scc.material: a material handle is read-only")
  fails(function() s:add_particles({ name = "w" }, { 0, 0 }) end,
        "scene:add_particles: material: expected a material (from scene:material) or its name, got table")
  E.equal(s:add_particles(w, { 0.005, 0.005, 0.015, 0.005 }), 2)
  E.equal(s:add_particles("w", { { 0.005, 0.015 } }), 1)
end)

scc.test("wall handles: read-only userdata, plain tables refused", function()
  -- wall handle
  local tank = s:walls(scc.geometry.open_box{ min = { -0.05, -0.05 }, max = { 0.1, 0.1 } }, { name = "tank" })
  E.that(type(tank) == "userdata" and tank.name == "tank" and tank.id == 0 and tank.particles > 0)
  E.that(tostring(tank):find("scc.wall(tank, ", 1, true))
  fails(function() tank.id = 3 end, "scc.wall: a wall handle is read-only")
  fails(function() s:moving_wall({ name = "tank" }, function() return 0, 0 end) end,
        "scene:moving_wall: wall: expected a wall (from scene:walls / solid_wall / rebars) or its name, got table")
  fails(function() s:moving_wall(w, function() return 0, 0 end) end, "scene:moving_wall: wall: expected a wall")
  s:moving_wall(tank, function() return 0, 0 end)
end)

scc.test("scene:field: tables per particle or one flat array", function()
  -- scene:field: tables per particle, or one flat array of dim numbers per particle
  local pos, flat = s:field("position", "fluid"), s:field("position", "fluid", { flat = true })
  E.that(#pos == 3 and #flat == 6)
  for i = 1, 3 do E.that(flat[2 * i - 1] == pos[i][1] and flat[2 * i] == pos[i][2]) end
  local flat2 = s:field("position", { fluid = true, flat = true })
  for i = 1, 6 do E.equal(flat2[i], flat[i]) end
  E.equal(#s:field("velocity", { flat = true }), 2 * #s:field("velocity"))
  E.equal(#s:field("pressure", { flat = true }), #s:field("pressure"))
  fails(function() s:field("position", { flt = true }) end, "scene:field: unknown key 'flt'")
  fails(function() s:field("position", "all") end, 'scene:field: which: expected "fluid"')
end)
