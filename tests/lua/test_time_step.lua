-- The time step's bounds (docs/method.md, step 1): dt = min(dt_max, courant l0 / |u|max,
-- c_a sqrt(l0 / |g + f|)), c_a = courant_acceleration or, when that is 0, courant.
local scc = require "scc"

local E = scc.expect
local l0, g = 0.01, 9.81

-- A 2D block of 4 x 4 water particles in free fall (no walls), all at velocity u; the dt of its
-- first step.
local function first_dt(opts, u)
  opts.dim, opts.spacing, opts.threads = 2, l0, 1
  local scene = scc.scene(opts)
  local water = scene:material{ name = "water", density = 1000, viscosity = 1e-3 }
  local pts = {}
  for i = 0, 3 do
    for j = 0, 3 do pts[#pts + 1] = { (i + 0.5) * l0, (j + 0.5) * l0 } end
  end
  scene:add_particles(water, pts, { velocity = { u, 0 } })
  local dt = scene:step().dt
  scene:close()
  return dt
end

scc.test("at rest the acceleration bound rules, with courant's number by default", function()
  local acc = math.sqrt(l0 / g)
  E.near(first_dt({ dt_max = 1, courant = 0.05 }, 0), 0.05 * acc, 1e-12, "courant 0.05")
  E.near(first_dt({ dt_max = 1, courant = 0.2 }, 0), 0.2 * acc, 1e-12, "courant 0.2")
end)

scc.test("courant_acceleration sets the acceleration bound's number alone", function()
  local acc = math.sqrt(l0 / g)
  E.near(first_dt({ dt_max = 1, courant = 0.05, courant_acceleration = 0.2 }, 0), 0.2 * acc, 1e-12,
         "at rest: 0.2 sqrt(l0 / g)")
  -- Moving at 1 m/s: the Courant bound 0.05 l0 / u = 0.5 ms is below 0.2 sqrt(l0 / g) = 6.4 ms.
  E.near(first_dt({ dt_max = 1, courant = 0.05, courant_acceleration = 0.2 }, 1.0), 0.05 * l0 / 1.0, 1e-12,
         "moving: courant l0 / |u|")
  -- dt_max below both.
  E.near(first_dt({ dt_max = 1e-4, courant = 0.05, courant_acceleration = 0.2 }, 0), 1e-4, 1e-15, "dt_max")
end)

scc.test("courant_acceleration out of range is an error that names it", function()
  local ok, err = pcall(scc.scene, { dim = 2, spacing = l0, courant_acceleration = 2 })
  E.that(not ok and tostring(err):find("courant_acceleration", 1, true), tostring(err))
end)
