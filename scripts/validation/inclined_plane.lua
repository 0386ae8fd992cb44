-- Validation: the stop of a yield-stress layer on an inclined plane (issue 10).
--
--   sccflow scripts/validation/inclined_plane.lua --quiet
--   sccflow scripts/validation/inclined_plane.lua --quiet --set angles=20,30,45 --set n=10 --set t_end=20
--
-- 2D. The plane is y = 0, gravity is tilted by alpha: g = 9.81 (sin alpha, -cos alpha). A Bingham
-- block (rho, plastic viscosity eta, yield stress tau_y, preyield viscosity `preyield` x eta), 4 h_c
-- long and 3 h_c deep, rests against a back wall at x = 0 and is let go. A uniform layer of depth h
-- carries the bed shear stress rho g sin(alpha) h, so it flows while h exceeds
--   h_c = tau_y / (rho g sin(alpha))
-- and a long deposit stops at that depth. Behind its front the stopped deposit of the lubrication
-- theory (Liu and Mei 1989) obeys rho g h (sin(alpha) - cos(alpha) dh/dx) = tau_y, i.e. it
-- rises from 0 at the front x_f towards h_c upstream along
--   x_f - x = -(h + h_c ln(1 - h / h_c)) / tan(alpha).
-- tau_y is chosen from alpha so that h_c (0.05 m) is the same at every angle, n = h_c / l0 particles deep.
--
-- `--set yield_solver=alg2 --set projection=0 [--set alg2_r=R --set alg2_iter=K]`: the ALG2 yield step
-- (docs/rheology.md "ALG2") in place of the regularised law.
-- With `projection` (default 1) the scene has yield_projection on: connected unyielded fluid moves
-- rigidly and sticks where it touches the plane (engine/src/stages/plugs.cpp); 0 runs the
-- regularised law alone (which creeps: docs/rheology.md, issue 10).
--
-- Printed for each resolution (n = h_c / l0, `resolutions`) and angle: the time to rest, the mean
-- and the largest fluid speed at the end, the plateau depth (the mean column depth between x = h_c
-- and the middle of the deposit) against h_c, its error, and the profile's RMS difference from the
-- lubrication profile pinned at the measured front, over the columns from the middle of the
-- deposit to the front. Diagnostics: `--set fastest=N` (the N fastest particles at the end, with
-- pressure, plug and surface flag), `--set profile=1` (the column depths), `--set trace=1` (the
-- front at every sample).
-- Rest: sampled every `every` s, at rest when the mean fluid speed is below u_rest (1e-4 m/s) and
-- the largest below u_rest_max (1e-3 m/s); the time to rest is the first sample from which that
-- holds to the end; the run ends once it has held for `hold` s (1 s) or at t_end. Not at rest by
-- t_end fails (`--set require_rest=0`: not checked, only printed). Also printed: the
-- mean fluid speed averaged over the samples of the last `window` s (2 s), a steadier figure than
-- the last sample's; `--set mean_max=U` checks it against U (m/s).
-- Depth of a column: the highest fluid particle within l0/2 of x, plus l0/2 (scene:surface_height).
-- Bound: plateau depth within `bound` l0 (default 1, one particle layer: the depth is read from
-- particle centres, so it is known to l0) of h_c, i.e. 10 % at n = 10 and 5 % at n = 20.
local scc = require "scc"
local V = require "scc.validation"
local g = scc.geometry

local rho, eta = 1000, scc.param("eta", 10)
local hc = scc.param("h_c", 0.05)  -- m
local preyield = scc.param("preyield", 1000)
local t_end = scc.param("t_end", 20)
local u_rest = scc.param("u_rest", 1e-4)
local u_rest_max = scc.param("u_rest_max", 1e-3)
local hold = scc.param("hold", 1.0)
local dt_max = scc.param("dt_max", 2e-3)
local every = scc.param("every", 0.25)
local projection = scc.param("projection", 1) ~= 0
local bound_l0 = scc.param("bound", 1.0)
local angles = scc.param_list("angles", "20,30,45")
local resolutions = scc.param_list("resolutions", scc.param("n", "10"))
local trace = scc.param("trace", 0) ~= 0  -- print the front at every sample (every `every` s)
local window = scc.param("window", 2.0)  -- s: the printed mean speed averages the samples of the last window
local mean_max = scc.param("mean_max", 0)  -- m/s: if > 0, that mean must be below it

local function lubrication_x(h, alpha) -- distance behind the front at which the deposit is h deep
  return -(h + hc * math.log(1 - h / hc)) / math.tan(alpha)
end
local function lubrication_h(dx, alpha) -- its inverse by bisection, dx >= 0
  local lo, hi = 0, hc * (1 - 1e-12)
  for _ = 1, 200 do
    local mid = 0.5 * (lo + hi)
    if lubrication_x(mid, alpha) < dx then lo = mid else hi = mid end
  end
  return 0.5 * (lo + hi)
end

V.header(string.format("Inclined plane: h_c = %.3g m, eta = %g Pa s, preyield %g eta, yield_projection %s, t_end %g s, rest: mean < %g m/s and max < %g m/s for %g s",
  hc, eta, preyield, tostring(projection), t_end, u_rest, u_rest_max, hold))
for _, n in ipairs(resolutions) do
local l0 = hc / n
for _, deg in ipairs(angles) do
  local alpha = math.rad(deg)
  local gv = 9.81
  local tau_y = rho * gv * math.sin(alpha) * hc
  local length = 24 * hc
  local clock = V.clock()
  local scene = scc.scene{ dim = 2, spacing = l0, gravity = { gv * math.sin(alpha), -gv * math.cos(alpha) },
                           dt_max = dt_max, courant = 0.2, threads = 1,
                           yield_projection = projection, yield_solver = scc.param("yield_solver", "regularised"),
                           alg2_penalty = scc.param("alg2_r", 0), alg2_iterations = scc.param("alg2_iter", 10),
            alg2_stabilisation = scc.param("alg2_theta", 1), alg2_multiplier_projection = scc.param("alg2_proj", false) }
  local tank = g.open_box{ min = { 0, 0 }, max = { length, 5 * hc } }
  scene:walls(tank, { name = "plane", slip = "no_slip" })
  local m = scene:material{ name = "bingham", density = rho, model = "bingham", yield_stress = tau_y,
                            plastic_viscosity = eta, preyield_viscosity = preyield * eta }
  scene:fill(g.box{ min = { 0, 0 }, max = { 4 * hc, 3 * hc } }, m, { formwork = tank })
  local rest_since, t, steps = nil, 0, 0
  local mean_u, max_u = 0, 0
  local samples = {}  -- {t, mean speed} at every sample, for the mean over the last `window` s
  while t < t_end - 1e-9 and not (rest_since and t - rest_since >= hold - 1e-9) do
    local r = scene:run{ t_end = math.min(t + every, t_end), progress = false }
    steps, t = steps + r.steps, scene:time()
    if trace then print(string.format("    t %6.2f s  front %6.1f mm", t, 1e3 * scene:flow_front{ axis = "x", sign = 1 })) end
    local s = scene:box_stats{ min = { -1, -1 }, max = { 2 * length, 2 }, field = "speed" }
    mean_u = s.mean
    samples[#samples + 1] = { t, s.mean }
    local v = scene:field("velocity", "fluid")
    max_u = 0
    for i = 1, #v do max_u = math.max(max_u, math.sqrt(v[i][1] ^ 2 + v[i][2] ^ 2)) end
    if mean_u < u_rest and max_u < u_rest_max then rest_since = rest_since or t else rest_since = nil end
  end
  local xf = scene:flow_front{ axis = "x", sign = 1 }
  -- column depths
  local cols = {}
  for k = 0, math.floor(xf / l0) do
    local x = (k + 0.5) * l0
    local h = scene:surface_height{ x = x, radius = 0.5 * l0 }
    if h == h then cols[#cols + 1] = { x = x, h = h } end
  end
  local mid = 0.5 * xf
  local sum, cnt, e2, ne = 0, 0, 0, 0
  for _, c in ipairs(cols) do
    if c.x >= hc and c.x <= mid then sum, cnt = sum + c.h, cnt + 1 end
    if c.x >= mid then
      local ha = lubrication_h(xf - c.x, alpha)
      e2, ne = e2 + (c.h - ha) ^ 2, ne + 1
    end
  end
  if scc.param("fastest", 0) > 0 then  -- the fastest particles at the end: where is the motion?
    local v, x, plug = scene:field("velocity", "fluid"), scene:field("position", "fluid"), scene:field("plug", "fluid")
    local pr, surf = scene:field("pressure", "fluid"), scene:field("surface", "fluid")
    local idx = {}
    for i = 1, #v do idx[i] = i end
    table.sort(idx, function(a, b) return v[a][1] ^ 2 + v[a][2] ^ 2 > v[b][1] ^ 2 + v[b][2] ^ 2 end)
    for k = 1, math.min(scc.param("fastest", 0), #idx) do
      local i = idx[k]
      -- Against the hydrostatic pressure of its column: rho g cos(alpha) (h(x) - y).
      local hx = scene:surface_height{ x = x[i][1], radius = 0.5 * l0 }
      print(string.format("    fastest: x %7.1f mm  y %6.1f mm  u (%.2e, %.2e) m/s  plug %d  p %7.1f Pa (hydrostatic %7.1f)  surface %d",
        1e3 * x[i][1], 1e3 * x[i][2], v[i][1], v[i][2], plug[i], pr[i], rho * gv * math.cos(alpha) * (hx - x[i][2]), surf[i]))
    end
  end
  if scc.param("profile", 0) ~= 0 then
    for _, c in ipairs(cols) do
      print(string.format("    x %7.1f mm  h %6.1f mm  lubrication %6.1f mm", 1e3 * c.x, 1e3 * c.h, 1e3 * lubrication_h(math.max(xf - c.x, 0), alpha)))
    end
  end
  local plateau = cnt > 0 and sum / cnt or 0 / 0
  local signed = (plateau - hc) / hc
  local err = math.abs(signed)
  local rms = ne > 0 and math.sqrt(e2 / ne) or 0 / 0
  local wall = clock()
  print(string.format("n %d, alpha %4.1f deg: tau_y %7.2f Pa | rest %s | end: mean speed %.2e m/s, max %.2e m/s | front %.1f mm",
    n, deg, tau_y, rest_since and string.format("at %5.1f s", rest_since) or "not reached", mean_u, max_u, 1e3 * xf))
  print(string.format("               plateau depth %.2f mm vs h_c %.2f mm: error %+.1f %% (%+.2f l0) | profile RMS vs lubrication %.2f mm (%.2f l0) | %d steps, %.0f s wall",
    1e3 * plateau, 1e3 * hc, 100 * signed, (plateau - hc) / l0, 1e3 * rms, rms / l0, steps, wall))
  V.record{ case = string.format("inclined_plane_%g", deg), resolution = n, dt = t / steps, error = err, wall_time_s = wall }
  V.check(string.format("plateau depth error at n = %d, %g deg", n, deg), err, bound_l0 / n)
  local wsum, wcnt = 0, 0
  for _, smp in ipairs(samples) do
    if smp[1] > t - window + 1e-9 then wsum, wcnt = wsum + smp[2], wcnt + 1 end
  end
  local mean_window = wcnt > 0 and wsum / wcnt or 0 / 0
  print(string.format("               mean speed over the last %.2f s (%d samples): %.2e m/s", window, wcnt, mean_window))
  if mean_max > 0 then
    V.check(string.format("mean speed over the last %g s at n = %d, %g deg (m/s)", window, n, deg), mean_window, mean_max)
  end
  if scc.param("require_rest", 1) ~= 0 then
    V.check(string.format("at rest by t_end at n = %d, %g deg (1: not)", n, deg), rest_since and 0 or 1, 0.5)
  end
  scene:close()
end
end
V.finish("inclined_plane")
