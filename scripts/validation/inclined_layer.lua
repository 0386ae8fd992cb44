-- Validation: a Bingham layer on an incline, 2D, periodic along the plane (issue 10).
--
--   sccflow scripts/validation/inclined_layer.lua --quiet                      -- n = 10, 20 deg, 0.8 h_c
--   sccflow scripts/validation/inclined_layer.lua --set depth=1.4 --set t_end=3   -- a flowing layer
--
-- A uniform layer of depth h on a no-slip plane inclined at alpha, periodic along it, with the
-- yield stress tau_y = rho g sin(alpha) h_c of the inclined-plane case (h_c = 0.05 m, n = h_c / l0
-- particles across h_c). The bed shear stress of a layer at rest is rho g sin(alpha) h = (h/h_c)
-- tau_y, so a layer with h < h_c must stay at rest from t = 0: the exact velocity is zero
-- everywhere. Unlike the inclined plane (a dam break that comes to rest), there is no front and
-- no transient: what moves is made by the scheme. Unlike validation (c)'s channel, the layer has a
-- free surface and a hydrostatic pressure the PPE must carry.
-- Printed: the mean and largest speed at every sample (with the viscous step's iterations per
-- step: the u-step's CG iterations summed over the iterations of ALG2) and at the end, and the mean downslope
-- displacement over the run (the integral of the mean downslope velocity). Checked: the mean
-- speed of the last sample below `mean_max` (default 1e-4 m/s, the rest rule's mean of
-- docs/validation.md (i)).
-- With depth > 1 the layer flows: steady Bingham open-channel flow, a plug of depth h_c above a
-- sheared layer, u_p = rho g sin(alpha) (h - h_c)^2 / (2 eta); checked: the plug's mean velocity
-- at t_end within `plug_max` (5 %) of u_p. `yield_scale` (1) scales tau_y; 0 makes the fluid
-- Newtonian (u_p the surface speed rho g sin(alpha) h^2 / (2 eta)), the viscous scheme alone.
-- Options: n (10), angle (deg, 20), depth (h/h_c, 0.8), t_end (s, 2), every (s, 0.25),
-- dt_max (s, 2e-3), projection (1: yield_projection on), yield_scale (1), mean_max, plug_max;
-- yield_solver ("regularised" or "alg2", docs/rheology.md "ALG2"), alg2_r (Pa s), alg2_iter,
-- alg2_theta (alg2_stabilisation), alg2_proj (alg2_multiplier_projection, 0/1); nx (20, particles
-- along the period); rows, rows_from (the per-row print below); normal_gravity (1).

local scc = require "scc"
local V = require "scc.validation"
local g = scc.geometry

local rho, eta, hc, gv = 1000, 10, 0.05, 9.81
local n = scc.param("n", 10)
local deg = scc.param("angle", 20)
local depth = scc.param("depth", 0.8)
local t_end = scc.param("t_end", 2)
local every = scc.param("every", 0.25)
local projection = scc.param("projection", 1) ~= 0
local mean_max = scc.param("mean_max", 1e-4)
local l0 = hc / n
local ny = math.max(1, math.floor(depth * n + 0.5))
local h = ny * l0
local nx = scc.param("nx", 20)  -- particles along the period
local L = nx * l0
local alpha = math.rad(deg)
local normal_gravity = scc.param("normal_gravity", 1)  -- a diagnostic: scales gravity's normal component (0: no hydrostatic load)
local yield_scale = scc.param("yield_scale", 1)  -- tau_y in units of rho g sin(alpha) h_c; 0: Newtonian
local tau_y = yield_scale * rho * gv * math.sin(alpha) * hc
local hy = yield_scale * hc  -- the depth a yield stress holds (h_c with yield_scale = 1)

V.header(string.format("Inclined layer: n = %d, alpha = %g deg, h = %.3g m = %.2f h_c, tau_y = %.4g Pa, yield_projection %s, t_end %g s",
  n, deg, h, h / hc, tau_y, tostring(projection), t_end))
local clock = V.clock()
local scene = scc.scene{ dim = 2, spacing = l0, gravity = { gv * math.sin(alpha), -normal_gravity * gv * math.cos(alpha) },
                         periodic = { x = { 0, L } }, dt_max = scc.param("dt_max", 2e-3), courant = 0.2, threads = 1,
                         yield_projection = projection, yield_solver = scc.param("yield_solver", "regularised"),
                         alg2_penalty = scc.param("alg2_r", 0), alg2_iterations = scc.param("alg2_iter", 10),
            alg2_stabilisation = scc.param("alg2_theta", 1), alg2_multiplier_projection = scc.param("alg2_proj", false) }
local big = 100 * (L + h)
local fw = g.formwork{
  cavity = { g.box{ min = { 0, 0 }, max = { L, 4 * h } } },
  openings = { g.box{ min = { -big, -big }, max = { 0, big } }, g.box{ min = { L, -big }, max = { L + big, big } },
               g.box{ min = { -big, 4 * h }, max = { big, big } } } }
scene:walls(fw, { name = "plane", slip = "no_slip", layers = 3 })
local m = yield_scale > 0
    and scene:material{ name = "bingham", density = rho, model = "bingham", yield_stress = tau_y,
                        plastic_viscosity = eta, preyield_viscosity = 1000 * eta }
    or scene:material{ name = "newtonian", density = rho, viscosity = eta }
local count = scene:fill(g.box{ min = { 0, 0 }, max = { L, h } }, m, { formwork = fw })
if count ~= nx * ny then error(string.format("inclined_layer: expected %d fluid particles, got %d", nx * ny, count)) end

-- `--set rows=1`: at every sample from `rows_from` s on, per particle row (floor(y / l0)) the
-- count, the y range, the mean downslope velocity, the rms of the normal velocity and, with ALG2,
-- the mean shear component of the multiplier (lambda_xy, Pa; the plug's stress, tau_y where yielded).
local rows, rows_from = scc.param("rows", 0) ~= 0, scc.param("rows_from", 0)
local function print_rows()
  local pos, vx, vy = scene:field("position", "fluid"), scene:field("vx", "fluid"), scene:field("vy", "fluid")
  local lam = scene:field("yield_multiplier_s", "fluid")
  local acc = {}
  for i = 1, #pos do
    local k = math.floor(pos[i][2] / l0)
    local a = acc[k] or { n = 0, u = 0, v2 = 0, l = 0, lo = math.huge, hi = -math.huge }
    acc[k] = a
    a.n, a.u, a.v2, a.l = a.n + 1, a.u + vx[i], a.v2 + vy[i] ^ 2, a.l + lam[i][1]
    a.lo, a.hi = math.min(a.lo, pos[i][2]), math.max(a.hi, pos[i][2])
  end
  for k = -1, 2 * ny do
    local a = acc[k]
    if a then
      print(string.format("      row %2d: %3d particles, y %.2f-%.2f mm, u %.4e m/s, v rms %.2e m/s, lambda_xy %.2f Pa",
        k, a.n, 1e3 * a.lo, 1e3 * a.hi, a.u / a.n, math.sqrt(a.v2 / a.n), a.l / a.n))
    end
  end
end

local t, steps, drift, mean_u, max_u = 0, 0, 0, 0, 0
while t < t_end - 1e-9 do
  local t0 = t
  local uniform = 0  -- ALG2: the largest uniform-stress force figure of the interval's steps
  local vits = 0     -- viscous (ALG2: u-step CG) iterations of the interval
  local r = scene:run{ t_end = math.min(t + every, t_end), progress = false,
                       on_step = function(info)
                         uniform = math.max(uniform, info.alg2_uniform_force)
                         vits = vits + info.viscosity_iterations
                         return true
                       end }
  steps, t = steps + r.steps, scene:time()
  local v = scene:field("velocity", "fluid")
  local sum, sx = 0, 0
  max_u = 0
  for i = 1, #v do
    local s = math.sqrt(v[i][1] ^ 2 + v[i][2] ^ 2)
    sum, sx, max_u = sum + s, sx + v[i][1], math.max(max_u, s)
  end
  mean_u = sum / #v
  drift = drift + (t - t0) * sx / #v
  print(string.format("    t %5.2f s  mean speed %.3e m/s  max %.3e m/s  %.1f viscous it./step%s", t, mean_u, max_u,
    vits / math.max(r.steps, 1), uniform > 0 and string.format("  uniform-stress force l0|A+sum b| max %.3f", uniform) or ""))
  if rows and t >= rows_from - 1e-9 then print_rows() end
end
if h > hy then
  -- Flowing layer (h > yield_scale h_c): steady open-channel flow. The stress rho g sin(alpha) (h - y)
  -- exceeds tau_y below y_s = h - hy, where eta du/dy = rho g sin(alpha) (y_s - y), so
  --   u(y) = rho g sin(alpha) / eta (y_s y - y^2 / 2) for y < y_s, and the plug above moves at
  --   u_p = u(y_s) = rho g sin(alpha) y_s^2 / (2 eta)
  -- (Newtonian, yield_scale = 0: y_s = h, u_p the surface speed). Measured: the mean downslope
  -- velocity of the particles above y_s (or of the top row), and the profile's L2 error.
  local ys = h - hy
  local k = rho * gv * math.sin(alpha) / eta
  local function exact(y) y = math.min(y, ys) return k * (ys * y - 0.5 * y * y) end
  local up = exact(ys)
  local pos, vx = scene:field("position", "fluid"), scene:field("vx", "fluid")
  local sum, cnt, e2, n2 = 0, 0, 0, 0
  local top = math.min(ys + 0.5 * l0, h - l0)
  for i = 1, #pos do
    local y = pos[i][2]
    if y > top then sum, cnt = sum + vx[i], cnt + 1 end
    e2, n2 = e2 + (vx[i] - exact(y)) ^ 2, n2 + exact(y) ^ 2
  end
  local um = sum / cnt
  local l2 = math.sqrt(e2 / n2)
  print(string.format("flowing layer: top (y > %.1f mm) mean u %.4e m/s, exact %.4e m/s, error %+.2f %%; profile L2 error %.2f %%",
    1e3 * top, um, up, 100 * (um - up) / up, 100 * l2))
  V.record{ case = "inclined_layer_flow_" .. deg, resolution = n, dt = t / steps, error = math.abs(um - up) / up, wall_time_s = clock() }
  V.check("plug velocity error", math.abs(um - up) / up, scc.param("plug_max", 0.05))
  V.finish("inclined_layer")
  return
end
print(string.format("inclined layer, n %d, %g deg, h %.2f h_c: end mean speed %.3e m/s, max %.3e m/s, mean downslope displacement %.3e m (%.3g l0) | %d steps, %.0f s wall",
  n, deg, h / hc, mean_u, max_u, drift, drift / l0, steps, clock()))
V.record{ case = "inclined_layer_" .. deg, resolution = n, dt = t / steps, error = mean_u, wall_time_s = clock() }
V.check("mean speed at the end (m/s)", mean_u, mean_max)
V.finish("inclined_layer")
