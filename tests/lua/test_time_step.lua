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

-- The adaptive step (dt_error_tolerance, docs/method.md "Adaptive step"). A decaying shear wave
-- u_x = U sin(k y) in a fully periodic 2D box of a Newtonian fluid, no gravity: divergence-free, so
-- only the implicit viscosity acts, u^(n+1) = u^n / (1 + lambda dt) per mode, lambda = nu k^2 (to
-- the MPS Laplacian's accuracy). The step report's dt_error is dt |a(n+1/2) - a(n-1/2)| /
-- (dt + dt_prev), rms over the fluid (here per particle: cells of half a spacing), which for this
-- mode is about |u''| dt / 2 = lambda^2 |u| dt / 2.
local function shear_wave(opts)
  local n, rho, eta, U = 16, 1000, 10, 0.01  -- U: m/s
  local L = n * l0
  local o = { dim = 2, spacing = l0, gravity = { 0, 0 }, courant = 1, threads = 1, solver_tolerance = 1e-10,
              periodic = { x = { 0, L }, y = { 0, L } } }
  for k, v in pairs(opts) do o[k] = v end
  local s = scc.scene(o)
  s:material{ name = "w", density = rho, viscosity = eta }
  for j = 0, n - 1 do
    local y = (j + 0.5) * l0
    local row = {}
    for i = 0, n - 1 do row[#row + 1] = { (i + 0.5) * l0, y } end
    s:add_particles("w", row, { velocity = { U * math.sin(2 * math.pi * y / L), 0 } })
  end
  return s, eta / rho * (2 * math.pi / L) ^ 2
end

scc.test("dt_error is the second difference of the velocity, about |u''| dt / 2", function()
  local dt = 2e-3
  local s, lambda = shear_wave{ dt_max = dt, dt_min = dt, dt_error_cell = 0.5, dt_error_tolerance = 1e9 }
  local v = { s:field("velocity", "fluid") }
  local reports = {}
  for k = 1, 3 do
    reports[k] = s:step()
    v[k + 1] = s:field("velocity", "fluid")
  end
  E.equal(reports[1].dt_error, 0, "no step before the first: no estimate")
  local off = shear_wave{ dt_max = dt, dt_min = dt }
  off:step()
  E.equal(off:step().dt_error, 0, "without dt_error_tolerance no estimate is made")
  off:close()
  -- Steps 2 and 3 from the velocities read between the steps.
  for k = 2, 3 do
    local sum = 0
    for i = 1, #v[1] do
      for c = 1, 2 do
        local a1 = (v[k + 1][i][c] - v[k][i][c]) / dt
        local a0 = (v[k][i][c] - v[k - 1][i][c]) / dt
        sum = sum + (a1 - a0) ^ 2
      end
    end
    local expected = 0.5 * math.sqrt(sum / #v[1])
    E.near(reports[k].dt_error, expected, 1e-9 * expected, "step " .. k .. ": the estimate from the fields")
    -- Against the mode: rms |u| of the step before, lambda^2 dt / 2 (backward Euler: over (1 + lambda dt)^2).
    local rms = 0
    for i = 1, #v[k - 1] do rms = rms + v[k - 1][i][1] ^ 2 end
    rms = math.sqrt(rms / #v[k - 1])
    local analytic = rms * lambda ^ 2 * dt / (2 * (1 + lambda * dt) ^ 2)
    E.that(math.abs(reports[k].dt_error / analytic - 1) < 0.15,
           ("step %d: dt_error %.4g against lambda^2 |u| dt / 2 = %.4g"):format(k, reports[k].dt_error, analytic))
  end
  s:close()
end)

scc.test("the controller: the next dt from the estimate, within dt_growth, 0.2 and dt_error_min", function()
  local dt = 2e-3
  -- The estimate of step 2 at a fixed dt (the run above), then the same run with a tolerance of a
  -- quarter of it: the third step takes 0.9 / 4 of dt (above 0.2), and with dt_error_min = 0.5 dt that.
  local s0 = shear_wave{ dt_max = dt, dt_min = dt, dt_error_cell = 0.5, dt_error_tolerance = 1e9 }
  s0:step()
  local e2 = s0:step().dt_error
  s0:close()
  E.that(e2 > 0, "a nonzero estimate")
  for _, case in ipairs{ { tol = e2 / 4, min = 0, next = 0.9 / 4 * dt },
                         { tol = e2 / 4, min = 0.5 * dt, next = 0.5 * dt },
                         { tol = e2 / 100, min = 0, next = 0.2 * dt },
                         { tol = e2 * 100, min = 0, next = dt } } do   -- would grow: dt_max holds it
    local s = shear_wave{ dt_max = dt, dt_error_cell = 0.5, dt_error_tolerance = case.tol, dt_error_min = case.min }
    E.near(s:step().dt, dt, 1e-15, "first step at dt_max")
    local r2 = s:step()
    E.near(r2.dt, dt, 1e-15, "second step at dt_max (the first has no estimate)")
    E.near(r2.dt_error, e2, 1e-9 * e2, "the same estimate as the fixed-step run")
    E.near(s:step().dt, case.next, 1e-12 * dt, ("tolerance %.3g, dt_error_min %.3g"):format(case.tol, case.min))
    s:close()
  end
end)
