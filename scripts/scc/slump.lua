-- The slump-flow test's geometry and its readings, shared by the slump-flow cases (SPMP:
-- scripts/cases/slump_flow.lua; two-phase: scripts/cases/slump_sidpmp.lua).
-- The JIS A 1150 / EN 12350-8 cone (300 mm high, 200 mm base, 100 mm top, 5.5 L) on a square steel
-- plate with a low rim; the cone is lifted at `lift_speed`. Plate and cone take the wall slip
-- given (Eq. 18).
--
--   local slump = require "scc.slump"
--   local scene, info = slump.build{ spacing = 0.02, slip = {tau_sy =, eta_s =}, dt_max = 2e-3,
--                                    lift_speed = 0.1, plate = 0.8, rim = 0.05, threads = 0 }
--   -- fill info.inner (the frustum) with { formwork = info.cone } ...
--   slump.spread(scene), slump.height(scene, info)
local scc = require "scc"

local M = {}

M.h_cone, M.r_base, M.r_top = 0.3, 0.1, 0.05  -- m
M.volume = math.pi * M.h_cone / 3 * (M.r_base ^ 2 + M.r_base * M.r_top + M.r_top ^ 2)  -- m^3 (5.50 L)

-- opts: spacing (m), slip ({tau_sy =, eta_s =} or nil: no slip), dt_max (s, default 2e-3),
-- lift_speed (m/s, 0.1), plate (m, 0.8), rim (m, 0.05), threads (0). Returns the scene (no fluid
-- yet) and info {c = plate centre (m), inner = the frustum, cone = the cone's formwork,
-- lift_time = h_cone / lift_speed (s)}.
function M.build(opts)
  local allowed = { spacing = 1, slip = 1, dt_max = 1, lift_speed = 1, plate = 1, rim = 1, threads = 1 }
  for k in pairs(opts) do
    if not allowed[k] then error("slump.build: unknown option '" .. tostring(k) .. "'", 2) end
  end
  local plate, rim, lift = opts.plate or 0.8, opts.rim or 0.05, opts.lift_speed or 0.1
  local c = plate / 2
  local scene = scc.scene{ dim = 3, spacing = opts.spacing, dt_max = opts.dt_max or 2e-3, threads = opts.threads or 0 }
  local base = scc.geometry.open_box{ min = { 0, 0, 0 }, max = { plate, plate, rim } }
  scene:walls(base, { name = "plate", slip = opts.slip })
  -- The cone: walls sampled outside the frustum (3 layers), open at the top and at the base.
  local inner = scc.geometry.frustum{ a = { c, c, 0 }, b = { c, c, M.h_cone }, radius_a = M.r_base, radius_b = M.r_top }
  local cone = scc.geometry.formwork{ cavity = { inner }, openings = {
    scc.geometry.box{ min = { -1, -1, -1 }, max = { plate + 1, plate + 1, 0 } },
    scc.geometry.box{ min = { -1, -1, M.h_cone }, max = { plate + 1, plate + 1, M.h_cone + 1 } } } }
  scene:walls(cone, { name = "cone", slip = opts.slip })
  scene:moving_wall("cone", { displacement = function(t) return 0, 0, lift * t end })
  return scene, { c = c, inner = inner, cone = cone, lift_time = M.h_cone / lift, spacing = opts.spacing }
end

-- Spread: the mean of the concrete's extents along x and y (particle centres + l0), m.
function M.spread(s)
  local x1, x0 = s:flow_front{ axis = "x", sign = 1 }, s:flow_front{ axis = "x", sign = -1 }
  local y1, y0 = s:flow_front{ axis = "y", sign = 1 }, s:flow_front{ axis = "y", sign = -1 }
  return ((x1 - x0) + (y1 - y0)) / 2
end

-- The concrete's height at the plate centre (m; NaN where none is left).
function M.height(s, info)
  return s:surface_height{ x = info.c, y = info.c, radius = 1.5 * info.spacing }
end

-- The largest spread a yield-stress material can come to rest at: the static shallow-layer
-- (lubrication, inertia-free) pancake. A deposit stops once the shear stress at its base,
-- rho g h |dh/dr|, is down to the yield stress there; with a yield stress
--   tau_y = c + sigma_n tan(phi),  sigma_n = rho g (h - z) (hydrostatic)
-- (Eq. 6 with the contact angle decayed to theta and phi = theta + phi_c; c = C_wl) the base is the
-- most loaded depth while |dh/dr| > tan(phi), and the critical slope is tan(phi) + a / h, a = c /
-- (rho g). A slip wall (Eq. 18) holds the base only up to its slip yield stress tau_sy, slope b / h
-- with b = tau_sy / (rho g); the deposit rests only where both hold, so its critical slope is
--   |dh/dr| = s(h) = min(tan(phi) + a / h, b / h).
-- With r(h) = R - f(h), f(h) = int_0^h dh' / s(h') (f = (h - (a/t) ln(1 + t h / a)) / t, t = tan(phi),
-- on the material's part, (h^2 - h0^2) / (2 b) on the wall's, above h0 = (b - a) / t), the volume
-- V = pi int_0^H r(h)^2 dh (H the height at r = 0, f(H) = R) fixes R. A flow that stops as soon as
-- its stress falls to the yield stress cannot end flatter, so 2 R bounds its spread from above
-- (the flow's inertia, small for a concrete, aside). Without friction and slip it is the pancake of
-- Roussel and Coussot (J. Rheol. 49 (2005) 705), tau_y = 225 rho g V^2 / (128 pi^2 R^5); without
-- cohesion and slip a cone of slope t.
-- opts: cohesion (c, Pa, >= 0), friction (phi, rad, in [0, pi/2)), density (kg/m^3), wall_yield
-- (tau_sy, Pa, > 0; nil: a no-slip base), volume (m^3, default the cone's), g (9.81). c and phi not
-- both 0. Returns the spread 2 R (m) and the centre height H (m).
function M.static_spread(opts)
  local c, phi, rho = opts.cohesion, opts.friction or 0, opts.density
  local V, g, tsy = opts.volume or M.volume, opts.g or 9.81, opts.wall_yield
  if type(c) ~= "number" or c < 0 then error("slump.static_spread: cohesion: expected a number >= 0 (Pa), got " .. tostring(c), 2) end
  if type(phi) ~= "number" or phi < 0 or phi >= math.pi / 2 then
    error("slump.static_spread: friction: expected an angle in [0, pi/2) (rad), got " .. tostring(phi), 2)
  end
  if type(rho) ~= "number" or rho <= 0 then error("slump.static_spread: density: expected a number > 0 (kg/m^3), got " .. tostring(rho), 2) end
  if tsy ~= nil and (type(tsy) ~= "number" or tsy <= 0) then
    error("slump.static_spread: wall_yield: expected a number > 0 (Pa) or nil, got " .. tostring(tsy), 2)
  end
  if c == 0 and phi == 0 then error("slump.static_spread: cohesion and friction are both 0: no yield stress, no bound", 2) end
  local a, t = c / (rho * g), math.tan(phi)
  local b = tsy and tsy / (rho * g) or math.huge
  -- h0: below it the material's slope is the smaller one, above it the wall's.
  local h0 = b <= a and 0 or (t > 0 and (b - a) / t or math.huge)
  local function material(h)
    if h == 0 then return 0 end
    if t == 0 then return h * h / (2 * a) end
    if a == 0 then return h / t end
    return (h - (a / t) * math.log(1 + t * h / a)) / t
  end
  local f0 = h0 < math.huge and material(h0) or 0
  local function f(h)
    if h <= h0 then return material(h) end
    return f0 + (h * h - h0 * h0) / (2 * b)
  end
  -- x >= 0 with F(x) = target, F increasing from F(0) <= target: bracketed by doubling, bisected.
  local function invert(F, target, passes)
    local lo, hi = 0, 1
    while F(hi) < target do hi = 2 * hi end
    for _ = 1, passes do
      local m = 0.5 * (lo + hi)
      if F(m) < target then lo = m else hi = m end
    end
    return 0.5 * (lo + hi)
  end
  local function volume(R)  -- Simpson's rule over h, up to H with f(H) = R
    local H, n, sum = invert(f, R, 200), 4000, 0
    for k = 0, n do
      local w = (k == 0 or k == n) and 1 or (k % 2 == 1 and 4 or 2)
      sum = sum + w * (R - f(H * k / n)) ^ 2
    end
    return math.pi * sum * H / (3 * n), H
  end
  local R = invert(function(x) return (volume(x)) end, V, 100)
  local _, H = volume(R)
  return 2 * R, H
end

return M
