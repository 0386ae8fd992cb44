-- ALG2's stabilisation (alg2_stabilisation, engine/src/stages/yield_alg2.cpp, docs/rheology.md
-- "ALG2"): the corrected-gradient strain rate is blind to an odd-even velocity mode (rows moving
-- alternately +A and -A: every symmetric stencil's gradient of it is zero), so without the
-- stabilisation only the plastic viscosity's Laplacian damps that mode, however large the yield
-- stress; the jump term s J u, s = theta r, sees it and damps it as a viscosity eta_p + s would. It
-- must also leave a rigid motion alone (J u = 0 for a linear u). A fully periodic 2D box of Bingham
-- fluid, no gravity, one step of fixed dt. Under a second.
local scc = require "scc"
local E = scc.expect

local l0, nx, ny = 0.01, 12, 12
local rho, eta, r, dt = 1000, 10, 30, 1e-3

-- One step from a velocity of u_even on the even rows and u_odd on the odd ones; returns the
-- fluid's positions and velocities.
local function one_step(theta, u_even, u_odd)
  local s = scc.scene{ dim = 2, spacing = l0, gravity = { 0, 0 }, dt_max = dt, dt_min = dt, courant = 1, threads = 1,
                       periodic = { x = { 0, nx * l0 }, y = { 0, ny * l0 } }, yield_solver = "alg2",
                       alg2_penalty = r, alg2_iterations = 5, alg2_stabilisation = theta }
  s:material{ name = "b", density = rho, model = "bingham", yield_stress = 10, plastic_viscosity = eta,
              preyield_viscosity = 1000 * eta }
  for parity, u in ipairs({ u_even, u_odd }) do
    local xy = {}
    for j = parity - 1, ny - 1, 2 do
      for i = 0, nx - 1 do xy[#xy + 1] = { (i + 0.5) * l0, (j + 0.5) * l0 } end
    end
    E.equal(s:add_particles("b", xy, { velocity = u }), nx * ny / 2)
  end
  s:step()
  local pos, vel = s:field("position", "fluid"), s:field("velocity", "fluid")
  s:close()
  return pos, vel
end

local A = 0.01  -- m/s

-- The odd-even amplitude after the step: the mean of u_x (-1)^row, rows read from the positions.
local function amplitude(pos, vel)
  local sum = 0
  for k = 1, #pos do
    local j = math.floor(pos[k][2] / l0)
    sum = sum + vel[k][1] * ((j % 2 == 0) and 1 or -1)
  end
  return sum / #pos
end

scc.test("alg2_stabilisation damps the odd-even mode that the strain rate cannot see", function()
  local a0 = amplitude(one_step(0, { A, 0 }, { -A, 0 }))
  local a1 = amplitude(one_step(1, { A, 0 }, { -A, 0 }))
  print(("odd-even amplitude after one step of %g s: %.4e m/s without, %.4e m/s with the stabilisation (start %.1e)")
    :format(dt, a0, a1, A))
  E.that(a0 > 0 and a0 < A, ("without: the plastic viscosity alone damps it, but not to zero: %.4e"):format(a0))
  -- Implicit damping of one mode: a = A / (1 + dt k nu); with the viscosity eta + theta r = 4 eta
  -- the decrement (A/a - 1) is about 4 times larger (the jump term's eigenvalue on this mode is
  -- the Laplacian's: d_ij = u_j - u_i where G = 0).
  local ratio = (A / a1 - 1) / (A / a0 - 1)
  print(("decrement ratio %.3f (about (eta + r) / eta = %.1f expected)"):format(ratio, (eta + r) / eta))
  E.that(ratio > 3 and ratio < 5, ("the stabilisation should damp the mode as a viscosity of eta + r: ratio %.3f"):format(ratio))
  -- theta above 1 (docs/rheology.md "Session 23": theta = 10 slows the sheared rows' breakup):
  -- the same mode damped as by eta + 10 r.
  local a10 = amplitude(one_step(10, { A, 0 }, { -A, 0 }))
  local ratio10 = (A / a10 - 1) / (A / a0 - 1)
  print(("theta = 10: decrement ratio %.3f (about (eta + 10 r) / eta = %.1f expected)"):format(ratio10, (eta + 10 * r) / eta))
  E.that(math.abs(ratio10 / ((eta + 10 * r) / eta) - 1) < 0.25,
    ("theta = 10 should damp the mode as a viscosity of eta + 10 r: ratio %.3f"):format(ratio10))
end)

scc.test("alg2_stabilisation leaves a rigid translation alone", function()
  local U = { 0.02, -0.01 }
  local _, vel = one_step(1, U, U)
  local worst = 0
  for k = 1, #vel do
    worst = math.max(worst, math.abs(vel[k][1] - U[1]), math.abs(vel[k][2] - U[2]))
  end
  print(("largest change of a uniform velocity in one step: %.2e m/s"):format(worst))
  E.that(worst < 1e-9, ("a rigid translation must not change: %.2e m/s"):format(worst))
end)

-- A free block (no walls, no periodic axes) in rigid rotation u = w x (x - c): J u = 0 for a
-- linear u up to the free surface, where a plain Laplacian of it would not vanish; so the step
-- must give the same velocities with and without the stabilisation. The plastic viscosity is
-- negligible here: the viscous Laplacian of a linear field is not zero at a free surface either,
-- so it would bend the rotation within the step and J would then act on the bend.
local function rotating_block(theta)
  local s = scc.scene{ dim = 2, spacing = l0, gravity = { 0, 0 }, dt_max = dt, dt_min = dt, courant = 1, threads = 1,
                       yield_solver = "alg2", alg2_penalty = r, alg2_iterations = 5, alg2_stabilisation = theta }
  s:material{ name = "b", density = rho, model = "bingham", yield_stress = 10, plastic_viscosity = 1e-6,
              preyield_viscosity = 1000 * eta }
  local w, c = 0.5, 5 * l0  -- rad/s, m
  for j = 0, 9 do
    for i = 0, 9 do
      local x, y = (i + 0.5) * l0, (j + 0.5) * l0
      s:add_particles("b", { { x, y } }, { velocity = { -w * (y - c), w * (x - c) } })
    end
  end
  s:step()
  local vel = s:field("velocity", "fluid")
  s:close()
  return vel
end

scc.test("alg2_stabilisation leaves a rigid rotation alone, free surface included", function()
  local v0, v1 = rotating_block(0), rotating_block(1)
  local worst, scale = 0, 0
  for k = 1, #v0 do
    worst = math.max(worst, math.abs(v1[k][1] - v0[k][1]), math.abs(v1[k][2] - v0[k][2]))
    scale = math.max(scale, math.abs(v0[k][1]), math.abs(v0[k][2]))
  end
  print(("rigid rotation: largest difference with and without the stabilisation %.2e m/s (speeds up to %.2e)"):format(worst, scale))
  E.that(scale > 0.02 and worst < 1e-9 * scale, ("the stabilisation must not act on a rigid rotation: %.2e m/s"):format(worst))
end)

scc.test("alg2_stabilisation: out of range is an error", function()
  E.error(function() scc.scene{ dim = 2, spacing = 0.02, alg2_stabilisation = 101 } end, "alg2_stabilisation", "101")
  E.error(function() scc.scene{ dim = 2, spacing = 0.02, alg2_stabilisation = -1 } end, "alg2_stabilisation", "-1")
end)
