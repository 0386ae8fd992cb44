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

return M
