-- ALG2's balanced pair weights (alg2_balanced_weights, engine/src/stages/yield_alg2.cpp,
-- docs/rheology.md "Session 22"). The divergence ALG2 applies to its stress is the negative adjoint
-- of the corrected-gradient strain, and it gives a uniform stress T the force T (A_i + sum_k b_k):
-- zero on a neighbourhood symmetric under point reflection (a lattice), nonzero where rows have
-- slid to unequal offsets, as the rows of a sheared layer do. The step report's
-- alg2_uniform_force is the largest l0 |A_i + sum_k b_k| over the interior fluid. A fully periodic
-- 2D box (no wall, no free surface: every particle interior) with its rows shifted by unequal
-- amounts; one step. Under a second.
local scc = require "scc"
local E = scc.expect

local l0, nx, ny = 0.01, 12, 12

local function uniform_force(balanced, amp)
  local s = scc.scene{ dim = 2, spacing = l0, gravity = { 0, 0 }, dt_max = 1e-3, dt_min = 1e-3, courant = 1, threads = 1,
                       periodic = { x = { 0, nx * l0 }, y = { 0, ny * l0 } }, yield_solver = "alg2",
                       alg2_penalty = 30, alg2_iterations = 2, alg2_balanced_weights = balanced }
  s:material{ name = "b", density = 1000, model = "bingham", yield_stress = 10, plastic_viscosity = 10,
              preyield_viscosity = 1e4 }
  local xy = {}
  for j = 0, ny - 1 do
    local off = amp * l0 * math.sin(2 * math.pi * j / ny) ^ 2 * (j % 3) / 2  -- unequal offsets, row by row
    for i = 0, nx - 1 do xy[#xy + 1] = { (i + 0.5) * l0 + off, (j + 0.5) * l0 } end
  end
  E.equal(s:add_particles("b", xy), nx * ny)
  local r = s:step()
  s:close()
  return r.alg2_uniform_force
end

scc.test("a lattice: no uniform-stress force with or without the balanced weights", function()
  E.that(uniform_force(false, 0) < 1e-12, "plain weights")
  E.that(uniform_force(true, 0) < 1e-12, "balanced weights")
end)

scc.test("rows at unequal offsets: the balanced weights take the uniform-stress force down 10-fold or more", function()
  for _, amp in ipairs{ 0.1, 0.3 } do
    local plain, balanced = uniform_force(false, amp), uniform_force(true, amp)
    E.that(plain > 0.01, ("offsets %.1f l0: the plain weights' force %.3g is there to remove"):format(amp, plain))
    E.that(balanced < 0.1 * plain, ("offsets %.1f l0: balanced %.3g against plain %.3g"):format(amp, balanced, plain))
  end
end)
