-- Validation (c): Bingham plane Poiseuille flow, 2D, periodic in x, driven by a body force f.
--
--   sccflow scripts/validation/bingham_poiseuille.lua                 -- n = 20 across
--   sccflow scripts/validation/bingham_poiseuille.lua --set n=40 --set yield_stress=0.5
--   sccflow scripts/validation/bingham_poiseuille.lua --set yield_solver=alg2 [--set alg2_r=R --set alg2_iter=K]
--     (the ALG2 yield step, docs/rheology.md "ALG2"; r in Pa s, 0: eta_p; K iterations per step)
--
-- Channel of height H = 2a = 0.02 m between no-slip walls, rho = 1000 kg/m^3, plastic viscosity
-- eta = 1 Pa s, yield stress tau_y = 0.5 Pa (regularised: preyield viscosity 1000 eta), body
-- force f = 0.2 m/s^2 (G = rho f = 200 Pa/m), no gravity. The shear stress is tau(d) = G d at the
-- distance d from the centre line, so the analytic solution has a plug of half-width
--   y_p = tau_y / (rho f) = 2.5 mm
-- moving at u_p = G / (2 eta) (a - y_p)^2, and u(d) = u_p - G / (2 eta) (d - y_p)^2 for d > y_p.
-- Run to t = 3 H^2 / nu.
--
-- Measured plug half-width: from the simulated velocity profile. In the sheared zone the
-- shear rate is |du/dy| = (G d - tau_y) / eta, linear in d, and it vanishes at d = y_p. We take
-- the row means of u (rows of height l0), their centred differences give |du/dy| at the row
-- boundaries, and a least-squares line through the points of the sheared zone (|du/dy| above 25 %
-- of its maximum, the wall row excluded) is extrapolated to zero: that zero is the measured y_p.
-- This gives y_p to a fraction of l0 (y_p is only 2.5 l0 at n = 20). Counting the particles of
-- the preyield branch (field "branch", printed too) does not work here: the engine's particle
-- shear rate, a kernel average over re l0, is 3e-3 1/s at the centre line at n = 20, far above the
-- switch rate tau_y / (eta_pre - eta) = 5e-4 1/s, so every particle is on the yielded branch
-- although the plug moves rigidly (its viscosity is ~160 eta there).
-- Measured plug velocity: the mean u of the particles with d < y_p / 2 (inside the plug).
-- Bounds: plug velocity error < 3 %, plug half-width error < 10 %, profile L2 error < 3 %.

local scc = require "scc"
local V = require "scc.validation"

local H, rho, eta = 0.02, 1000, 1.0
local a = H / 2
local tau_y = scc.param("yield_stress", 0.5)
local f = scc.param("body_force", 0.2)
local n = scc.param("n", 20)
local nu = eta / rho
local t_end = scc.param("t_end", 3 * H * H / nu)
local dt_max = scc.param("dt_max", 2e-3)
local G = rho * f
local yp = tau_y / G
local up = G / (2 * eta) * (a - yp) ^ 2
assert(yp < a, "the yield stress stops the flow: tau_y must be below rho f H / 2")

local function analytic(y)
  local d = math.abs(y - a)
  if d <= yp then return up end
  return up - G / (2 * eta) * (d - yp) ^ 2
end

V.header(string.format("Bingham Poiseuille: H = %g m, eta = %g Pa s, tau_y = %g Pa, f = %g m/s^2, n = %d, t_end = %g s",
  H, eta, tau_y, f, n, t_end))
local clock = V.clock()
local scene, info = V.channel{ scc = scc, height = H, ny = n, body_force = { f, 0 }, dt_max = dt_max,
  scene = { yield_solver = scc.param("yield_solver", "regularised"), alg2_penalty = scc.param("alg2_r", 0),
            alg2_iterations = scc.param("alg2_iter", 10),
            alg2_stabilisation = scc.param("alg2_theta", 1), alg2_multiplier_projection = scc.param("alg2_proj", false) },
  material = { name = "bingham", density = rho, model = "bingham", yield_stress = tau_y,
               plastic_viscosity = eta, preyield_viscosity = 1000 * eta } }
local res = scene:run{ t_end = t_end, progress = false }
local l0 = info.l0
local ys, vx, rows = V.profile(scene, info)
local branch = scene:field("branch", "fluid")

-- profile L2 error and plug velocity
local e2, n2, plug_sum, plug_n = 0, 0, 0, 0
for i = 1, #ys do
  local ua = analytic(ys[i])
  e2, n2 = e2 + (vx[i] - ua) ^ 2, n2 + ua ^ 2
  if math.abs(ys[i] - a) < 0.5 * yp then plug_sum, plug_n = plug_sum + vx[i], plug_n + 1 end
end
local l2 = math.sqrt(e2 / n2)
local up_sim = plug_sum / plug_n
local up_err = math.abs(up_sim - up) / up

-- shear rate at row boundaries, both halves folded onto d = |y - a|
local pts, gmax = {}, 0
for j = 1, n - 1 do
  local yb = j * l0
  local g = math.abs(rows[j + 1] - rows[j]) / l0
  pts[#pts + 1] = { d = math.abs(yb - a), g = g, wall = (j == 1 or j == n - 1) }
  gmax = math.max(gmax, g)
end
local sx, sy, sxx, sxy, m = 0, 0, 0, 0, 0
for _, p in ipairs(pts) do
  if not p.wall and p.g > 0.25 * gmax then
    sx, sy, sxx, sxy, m = sx + p.d, sy + p.g, sxx + p.d * p.d, sxy + p.d * p.g, m + 1
  end
end
assert(m >= 2, "bingham_poiseuille: too few sheared points to fit the shear-rate line")
local slope = (m * sxy - sx * sy) / (m * sxx - sx * sx)
local icept = (sy - slope * sx) / m
local yp_sim = -icept / slope
local yp_err = math.abs(yp_sim - yp) / yp

-- preyield branch: which branch value marks the plug? (the most common value near the centre)
local count = {}
for i = 1, #ys do
  if math.abs(ys[i] - a) < l0 then count[branch[i]] = (count[branch[i]] or 0) + 1 end
end
local plug_branch, best = nil, -1
for b, c in pairs(count) do if c > best then plug_branch, best = b, c end end
local npre = 0
for i = 1, #ys do if branch[i] == plug_branch then npre = npre + 1 end end
local yp_branch = 0.5 * (npre / info.nx) * l0
local wall = clock()

print(string.format("l0 = %.4g m, %d fluid particles, %d steps, dt = %.3g s", l0, info.fluid, res.steps, res.time / res.steps))
print("     y [m]      u_sim [m/s]   u_exact [m/s]")
for j = 1, n do
  local y = (j - 0.5) * l0
  print(string.format("  %9.5f   %11.6f   %11.6f", y, rows[j], analytic(y)))
end
print(string.format("shear-rate fit over %d points: |du/dy| = %.4g d %+.4g (exact: %.4g d %+.4g)",
  m, slope, icept, G / eta, -tau_y / eta))
print(string.format("plug half-width: measured %.4f mm (shear-rate zero), exact tau_y/(rho f) = %.4f mm, error %.2f %%",
  1e3 * yp_sim, 1e3 * yp, 100 * yp_err))
print(string.format("  (preyield branch %s: %d particles = %.2f rows, half-width %.3f mm, resolution one row = %.3f mm)",
  tostring(plug_branch), npre, npre / info.nx, 1e3 * yp_branch, 1e3 * l0))
print(string.format("plug velocity: measured %.6f m/s, exact %.6f m/s, error %.2f %%", up_sim, up, 100 * up_err))
print(string.format("profile L2 error %.2f %%   (wall time %.1f s)", 100 * l2, wall))

local dt = res.time / res.steps
V.record{ case = "bingham_plug_velocity", resolution = n, dt = dt, error = up_err, wall_time_s = wall }
V.record{ case = "bingham_plug_halfwidth", resolution = n, dt = dt, error = yp_err, wall_time_s = wall }
V.record{ case = "bingham_profile_l2", resolution = n, dt = dt, error = l2, wall_time_s = wall }
V.check("plug velocity error", up_err, scc.param("bound_velocity", 0.03))
V.check("plug half-width error", yp_err, scc.param("bound_width", 0.10))
V.check("profile L2 error", l2, scc.param("bound_l2", 0.03))
V.finish("bingham_poiseuille")
