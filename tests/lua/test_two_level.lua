-- The two-level preconditioner through the stages (docs/method.md, "Two-level preconditioner";
-- scene options coarse_cell, coarse_rows, coarse_max). The test scenes are small, so the default
-- (coarse_rows = 20,000) keeps them one-level; coarse_rows = 0 switches it on for any size.
local scc = require "scc"
local E = scc.expect
local fails = require("testutil").fails

local g = scc.geometry
local l0 = 0.01

-- A 2D column of viscous water (30 x 20 particles) collapsing in an open tank: free surface,
-- walls, a flow that moves. Returns the fluid's positions after `steps` steps and the summed
-- iterations.
local function collapse(opts, steps)
  opts.dim, opts.spacing, opts.threads, opts.gravity = 2, l0, 1, { 0, -9.81 }
  opts.dt_max = 1e-3
  local scene = scc.scene(opts)
  local tank = g.open_box{ min = { 0, 0 }, max = { 0.6, 0.4 } }
  scene:walls(tank, { name = "tank", layers = 3 })
  local water = scene:material{ name = "water", density = 1000, model = "newtonian", viscosity = 5 }
  scene:fill(g.box{ min = { 0, 0 }, max = { 0.3, 0.2 } }, water, { formwork = tank })
  local it_v, it_p = 0, 0
  for _ = 1, steps do
    local r = scene:step()
    it_v, it_p = it_v + r.viscosity_iterations, it_p + r.pressure_iterations
  end
  local x = scene:field("position", "fluid")
  scene:close()
  return x, it_v, it_p
end

scc.test("two-level everywhere: the one-level run's positions to the solver tolerance, in fewer iterations", function()
  local steps = 100
  local x1, v1, p1 = collapse({}, steps)
  local x2, v2, p2 = collapse({ coarse_rows = 0 }, steps)
  local x8 = collapse({ solver_tolerance = 1e-8 }, steps)  -- one level, nearer the exact solves
  local function largest_difference(a, b)
    local d = 0
    for i = 1, #a do
      for k = 1, 2 do d = math.max(d, math.abs(a[i][k] - b[i][k])) end
    end
    return d
  end
  local moved = 0
  for i = 1, #x1 do moved = math.max(moved, x1[i][1]) end  -- the front
  -- The flow moved (the front runs out along the floor) ...
  E.that(moved > 0.3 + 2 * l0, ("the column spread (front at %.4f m)"):format(moved))
  -- ... and the two-level run is as near the tight-tolerance run as the one-level run is: both
  -- stop at the relative residual 1e-6, at other iterates.
  local d1, d2 = largest_difference(x1, x8), largest_difference(x2, x8)
  print(("largest position difference from the 1e-8 run: one level %.3g m, two-level %.3g m"):format(d1, d2))
  E.that(d2 < 3 * d1 and d2 < 1e-3 * l0, ("two-level %.3g m against one level %.3g m"):format(d2, d1))
  -- The coarse correction takes the PPE's iterations down; the viscous ones do not go up.
  E.that(p2 * 1.5 < p1, ("pressure iterations %d two-level against %d one-level"):format(p2, p1))
  E.that(v2 <= v1, ("viscous iterations %d two-level against %d one-level"):format(v2, v1))
end)

scc.test("below coarse_rows and with coarse_cell = 0 the run is one-level, to the bit", function()
  local x1, v1, p1 = collapse({}, 20)
  local x2, v2, p2 = collapse({ coarse_cell = 0, coarse_rows = 0 }, 20)
  E.equal(v2, v1, "viscous iterations")
  E.equal(p2, p1, "pressure iterations")
  for i = 1, #x1 do
    E.that(x1[i][1] == x2[i][1] and x1[i][2] == x2[i][2], "particle " .. i .. " at the same bits")
  end
end)

scc.test("a closed periodic channel runs with the two-level preconditioner on", function()
  -- A periodic channel between two walls, filled: no free surface. With coarse_rows = 0 the viscous
  -- step runs two-level; the PPE stays one-level as a precaution (stages/pressure.cpp: its constant
  -- mode is held by the 1e-10 shift alone). The run goes on and the flow starts. (With the PPE
  -- two-level as well, this channel ran too: the test does not show that the precaution is needed.)
  local V = require "scc.validation"
  local scene = V.channel{ scc = scc, height = 0.2, ny = 20, body_force = { 1, 0 }, dt_max = 1e-3,
                           material = { name = "oil", density = 1000, model = "newtonian", viscosity = 1 },
                           scene = { coarse_rows = 0 } }
  local ok, err = pcall(function()
    for _ = 1, 20 do scene:step() end
  end)
  local u = scene:field("velocity", "fluid")
  scene:close()
  E.that(ok, "closed periodic channel with the two-level preconditioner on: " .. tostring(err))
  local umax = 0
  for i = 1, #u do umax = math.max(umax, u[i][1]) end
  E.that(umax > 0, "the body force drives the flow: max u " .. umax)
end)

scc.test("the options are checked and named", function()
  fails(function() scc.scene{ dim = 2, spacing = l0, coarse_cell = -1 } end, "coarse_cell")
  fails(function() scc.scene{ dim = 2, spacing = l0, coarse_rows = -5 } end, "coarse_rows")
  fails(function() scc.scene{ dim = 2, spacing = l0, coarse_max = 0 } end, "coarse_max")
end)
