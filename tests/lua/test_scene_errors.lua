-- Every bad argument gives a Lua error naming the function, the key and what was expected, with
-- the script position in front.
local scc = require "scc"

local fails = require("testutil").fails
local E = scc.expect

scc.test("the error points at the line of the call in this file", function()
  -- position: the error points at the line of the call in this file
  do
    local ok, err = pcall(function() scc.scene{ spacig = 0.01 } end); local line = debug.getinfo(1, "l").currentline
    E.that(not ok, "an unknown key is an error")
    E.that(err:find("test_scene_errors.lua:" .. line .. ": scc.scene: unknown key 'spacig'", 1, true), err)
  end
end)

scc.test("scene definition: keys, ranges and choices", function()
  -- scene definition
  fails(function() scc.scene{ spacing = -1 } end, "scc.scene: spacing: expected > 0, got -1")
  fails(function() scc.scene{ spacing = "a" } end, 'scc.scene: spacing: expected a number, got string')
  fails(function() scc.scene{ dim = 4 } end, "scc.scene: dim: expected in [2, 3], got 4")
  fails(function() scc.scene{ pressure_solver = "lu" } end,
        'scc.scene: pressure_solver: expected one of "cg", "amg", "eigen_cg", "cholmod", got "lu"')
  fails(function() scc.scene{ gravity = { 0, 0 , 0, 0 } } end, "scc.scene: gravity: expected a table of 2 or 3 numbers")
  fails(function() scc.scene{ periodic = { w = { 0, 1 } } } end, "scc.scene: periodic: unknown key 'w'")
  -- checked by the engine (ConfigError), reported with the function name
  fails(function() scc.scene{ re_density = 9 } end, "scc.scene: re_density: expected")
  fails(function() scc.scene{ dt_min = 1, dt_max = 0.1 } end, "scc.scene: dt_min: expected <= dt_max")
  -- found by tests/fuzz: 1e5 threads crashed in OpenMP, 1e10 gave std::bad_alloc
  fails(function() scc.scene{ threads = 100000 } end, "scc.scene: threads: expected in [0, 512], got 100000")
end)

local scene = scc.scene{ dim = 2, spacing = 0.01 }
local water  -- defined by the materials test, used by the next ones

scc.test("materials: models, keys and ranges", function()
  -- materials
  fails(function() scene:material{ name = "p", viscosity = -1 } end, "scene:material: viscosity: expected > 0, got -1")
  fails(function() scene:material{ name = "p", model = "maxwell" } end,
        'scene:material: model: expected one of "newtonian", "bingham", "vgm", "mortar", "ca_assembly", got "maxwell"')
  fails(function() scene:material{ name = "p", model = "bingham", yield = 3 } end,
        "scene:material: unknown key 'yield' for model \"bingham\"")
  fails(function() scene:material{ name = "p", model = "bingham", yield_stress = -5 } end,
        "scene:material: yield_stress: expected >= 0, got -5")
  fails(function() scene:material{ name = "p", density = {} } end, "scene:material: density: expected a number, got table")
  fails(function() scene:material{ name = "p", density = 0 } end, "scene:material: density: expected in [0.01, 100000], got 0")
  -- found by tests/fuzz: a density of 5e-324 made 1/rho infinite and the pressure solve NaN
  fails(function() scene:material{ name = "p", density = 5e-324 } end, "scene:material: density: expected in [0.01, 100000], got 4.94066e-324")
  fails(function() scene:material{ density = 1000 } end, "scene:material: name: expected a string, got nil")
  fails(function() scene:material{ name = "p", model = "ca_assembly", mode = "eq99" } end,
        'scene:material: mode: expected one of "friction", "scaled_eq16", got "eq99"')
  fails(function() scene:material{ name = "p", model = "vgm", contact_angle = 2 } end,
        "scene:material: contact_angle: expected in [0, pi/2), got 2")
  fails(function() scene:material "p" end, "scene:material: definition: expected a table")
  fails(function() scene.material{ name = "p" } end, "scene:material: self: expected a scene, got table")
  water = scene:material{ name = "water", density = 1000, viscosity = 1e-3 }
  fails(function() scene:material{ name = "water" } end, "scene:material: material.name: 'water' is already defined")
end)

scc.test("fluid: materials, positions, overlaps", function()
  -- fluid
  fails(function() scene:add_particles("oil", { 0.1, 0.1 }) end,
        "scene:add_particles: material: expected a material defined with scene:material, got 'oil'")
  fails(function() scene:add_particles(water, { 0.1, 0.1, 0.2 }) end,
        "scene:add_particles: positions: expected a flat array of 2 n numbers, got 3 numbers")
  fails(function() scene:add_particles(water, { { 0.1, "y" } }) end, "scene:add_particles: positions[1]: expected a table of 2 or 3 numbers")
  fails(function() scene:add_particles(water, { 0, 0 }, { speed = 1 }) end, "scene:add_particles: unknown key 'speed'")
  do  -- overlapping particles: found by the engine when the scene starts
    local s2 = scc.scene{ dim = 2, spacing = 0.01 }
    s2:add_particles(s2:material{ name = "w" }, { 0, 0, 0.001, 0 })
    fails(function() s2:step() end, "scene:step: fill: fluid particle at")
  end
end)

scc.test("walls, motion and fills", function()
  -- walls and motion
  fails(function() scene:walls(42) end, "scene:walls: formwork: expected a formwork or a solid (scc.geometry), got 42")
  fails(function() scene:solid_wall("gate") end, 'scene:solid_wall: solid: expected a solid (scc.geometry), got "gate"')
  fails(function() scene:moving_wall("gate", function(t) return 0, 0 end) end,
        "scene:moving_wall: wall: expected a wall defined with scene:walls, solid_wall or rebars, got 'gate'")
  fails(function() scene:fill(nil, water) end, "scene:fill: region: expected a solid (scc.geometry), got nil")
  -- found by tests/fuzz: lengths in mm with a spacing in m took minutes and all memory (2e8 points)
  fails(function() scene:lattice_points(scc.geometry.box{ min = { 0, 0 }, max = { 200, 100 } }) end,
        "scene:lattice_points: lattice: the sampled box (0, 0, -0.5)-(200, 100, 0.5) m (size (200, 100, 1) m) holds 2e+08 points of spacing 0.01 m, more than 2e+07; are the lengths and the spacing in metres?")
end)

scc.test("run definition, probes and fields", function()
  -- run definition
  scene:add_particles(water, { 0.0, 0.0, 0.01, 0.0, 0.0, 0.01, 0.01, 0.01 })
  fails(function() scene:run{ t_end = -1 } end, "scene:run: t_end: expected > 0, got -1")
  fails(function() scene:run{ stop = "never" } end, 'scene:run: stop: expected one of "time", "rest", "steady", "still", got "never"')
  fails(function() scene:run{ t_ned = 1 } end, "scene:run: unknown key 't_ned'")
  fails(function() scene:run{ on_step = 3 } end, "scene:run: on_step: expected a function(info), got number")
  -- found by tests/fuzz: an output directory that cannot be made gave the std::filesystem text
  fails(function() scene:run{ t_end = 0.01, output = "/dev/null/x.h5" } end,
        "scene:run: output: cannot create the directory '/dev/null' (Not a directory) for: /dev/null/x.h5")
  fails(function() scene:run{ probes = { csv = "x.csv" } } end, "scene:run: probes: every: expected a number, got nil")
  fails(function() scene:run{ probes = { every = 0.1, columns = { h = 1 } } } end, "scene:run: probes: columns: expected")
  fails(function() scene:box_stats{ min = { 0, 0 }, max = { 1, 1 }, field = "colour" } end, "scene:box_stats:")
  fails(function() scene:flow_front{ axis = "w" } end, 'scene:flow_front: axis: expected "x" or "y", got "w"')
  fails(function() scene:flow_front{ sign = 2 } end, "scene:flow_front: sign: expected 1 or -1, got 2")
  fails(function() scene:field("colour") end, 'scene:field: name: expected one of position')
end)

scc.test("errors inside Lua callbacks come back with their own position", function()
  -- errors inside Lua callbacks come back through the engine with their own position
  do
    local err = fails(function()
      scene:run{ t_end = 1, max_steps = 3, progress = false, on_step = function(info) error("boom at " .. info.step) end }
    end, "scene:run: on_step: ")
    E.that(err:find("test_scene_errors.lua:%d+: boom at 1"), err)
    local err2 = fails(function()
      scene:run{ t_end = 1, max_steps = 3, progress = false,
                 probes = { every = 1e-9, columns = { bad = function(s) return s:nonexistent() end } } }
    end, "scene:run: probe 'bad': ")
    E.that(err2:find("attempt to call a nil value"), err2)
    -- a mutating call from inside a callback is refused
    local err3 = fails(function()
      scene:run{ t_end = 1, max_steps = 2, progress = false, on_step = function() scene:step() end }
    end, "scene:step: not allowed while the scene is running")
    -- once running, nothing can be added (engine ConfigError)
    fails(function() scene:material{ name = "late" } end, "scene:material: material: the scene has already started running")
  end
end)

scc.test("yield_solver = alg2 takes Bingham fluid with a yield stress only", function()
  local g = scc.geometry
  local s = scc.scene{ dim = 2, spacing = 0.01, yield_solver = "alg2" }
  local box = g.open_box{ min = { 0, 0 }, max = { 0.1, 0.1 } }
  s:walls(box, { name = "tank" })
  local m = s:material{ name = "thin", density = 1000, viscosity = 1 }
  s:fill(g.box{ min = { 0, 0 }, max = { 0.05, 0.05 } }, m, { formwork = box })
  fails(function() s:step() end, "yield_solver = \"alg2\" takes Bingham materials with yield_stress > 0 only; material 'thin' is not one")
  fails(function() scc.scene{ alg2_penalty = -1 } end, "scc.scene: alg2_penalty: expected >= 0, got -1")
end)
