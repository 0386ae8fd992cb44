-- Validation (b): Newtonian plane Poiseuille flow, 2D, periodic in x, driven by a body force.
--
--   sccflow scripts/validation/poiseuille.lua                 -- resolutions 10, 20, 40 across
--   sccflow scripts/validation/poiseuille.lua --set n=20      -- one resolution
--
-- Channel of height H = 0.02 m between no-slip walls at y = 0 and y = H, water-like density
-- rho = 1000 kg/m^3, viscosity eta = 1 Pa s, body force f along x chosen for a centre-line speed
-- of 0.01 m/s, no gravity. Analytic steady profile: u(y) = f / (2 nu) y (H - y), nu = eta / rho.
-- Run to t = 3 H^2 / nu (the slowest transient decays as exp(-pi^2 nu t / H^2) ~ 1e-13).
-- Error: the L2 norm over the fluid particles, sqrt(sum (u_i - u(y_i))^2 / sum u(y_i)^2).
-- Bound: < 2 % at n = 20 and finer (n = 10 is reported, not checked: about 3 %); the error must
-- fall from the coarsest to the finest resolution run, and the observed order is printed.

local scc = require "scc"
local V = require "scc.validation"

local H, rho, eta, umax = 0.02, 1000, 1.0, 0.01
local nu = eta / rho
local f = 8 * nu * umax / (H * H)              -- m/s^2
local t_end = scc.param("t_end", 3 * H * H / nu)
local dt_max = scc.param("dt_max", 2e-3)
local nx = scc.param("nx", 16)
local bound = scc.param("bound", 0.02)

local list = {}
local n_one = scc.param("n", 0)
if n_one > 0 then list = { n_one } else list = { 10, 20, 40 } end

local function analytic(y) return f / (2 * nu) * y * (H - y) end

V.header(string.format("Poiseuille (Newtonian): H = %g m, eta = %g Pa s, rho = %g, f = %g m/s^2, t_end = %g s",
  H, eta, rho, f, t_end))

local errors = {}
for _, n in ipairs(list) do
  local clock = V.clock()
  local scene, info = V.channel{ scc = scc, height = H, ny = n, nx = nx, body_force = { f, 0 },
    dt_max = dt_max, material = { name = "fluid", density = rho, model = "newtonian", viscosity = eta } }
  local res = scene:run{ t_end = t_end, progress = false }
  local ys, vx, rows = V.profile(scene, info)
  local e2, n2 = 0, 0
  for i = 1, #ys do
    local ua = analytic(ys[i])
    e2 = e2 + (vx[i] - ua) ^ 2
    n2 = n2 + ua ^ 2
  end
  local err = math.sqrt(e2 / n2)
  local wall = clock()
  print(string.format("n = %d across: l0 = %.4g m, %d fluid + %d wall particles, %d steps, dt = %.3g s",
    n, info.l0, info.fluid, info.wall.particles, res.steps, res.time / res.steps))
  print("     y [m]      u_sim [m/s]   u_exact [m/s]")
  local stride = math.max(1, n // 10)
  for j = 1, n, stride do
    local y = (j - 0.5) * info.l0
    print(string.format("  %9.5f   %11.6f   %11.6f", y, rows[j], analytic(y)))
  end
  print(string.format("L2 relative error at n = %d: %.4f %%", n, 100 * err))
  V.record{ case = "poiseuille", resolution = n, dt = res.time / res.steps, error = err, wall_time_s = wall }
  if n >= 20 then V.check(string.format("Poiseuille L2 error (n = %d)", n), err, bound) end
  errors[#errors + 1] = { n = n, e = err }
  scene:close()
end

if #errors > 1 then
  print("resolution   L2 error    observed order")
  for i, r in ipairs(errors) do
    local order = i > 1 and string.format("%.2f", V.order(errors[i - 1].e, errors[i - 1].n, r.e, r.n)) or "-"
    print(string.format("  %4d       %.4f %%   %s", r.n, 100 * r.e, order))
  end
  local first, last = errors[1], errors[#errors]
  print(string.format("overall order %d -> %d: %.2f", first.n, last.n, V.order(first.e, first.n, last.e, last.n)))
  V.assert(last.e < first.e, "error decreases with resolution")
end
V.finish("poiseuille")
