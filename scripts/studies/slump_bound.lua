-- How much of the slump-flow gap is the model? (issue 10; docs/slump_flow.md, "The model's
-- largest spread")
--
--   sccflow scripts/studies/slump_bound.lua
--   sccflow scripts/studies/slump_bound.lua --set run=out/slump_flow_1.h5 --set series=1 --set spacing=0.02
--
-- 1. The static bound: the largest spread at which the concrete of each series (Table 4's VGM
--    constants, Table 2's density, the 5.5 L cone) can rest, from the inertia-free shallow-layer
--    profile of slump.static_spread (scripts/scc/slump.lua): rho g h |dh/dr| = tau_y at the base,
--    with Eq. 6's yield stress tau_yc = sigma_n tan(theta + phi_c) + C_wl at the hydrostatic
--    sigma_n = rho g h, on a no-slip plate and on the case's slip plate (Eq. 18: the base holds up
--    to tau_sy of Table 4). Four yield stresses, from the least Eq. 6 allows to the fresh concrete's:
--      decayed     theta = 0 (the contact angle decayed away, gamma_i -> infinity): the least
--                  yield stress a deposit with the hydrostatic sigma_n can have, so the model's
--                  largest spread
--      sigma_n = 0 C_wl alone (the friction term lost: what a deposit whose particles carry no
--                  pressure has), the pancake of Roussel and Coussot (2005)
--      C_wl dropped the reading cohesion = "dropped", theta = 0 (friction alone: a cone)
--      fresh       theta = theta_f (Eq. 5, no strain), the smallest
-- 2. With --set run=<a finished slump run's .h5>: its last frame, against what the bound
--    assumes: the spread (the fluid particles' extents along x and y, centres + l0, as
--    slump.spread), the deposit's thickness, and the normal stress sigma_n the law read against
--    the hydrostatic rho g (h - z) of the particle's column (h the column's highest particle + l0/2,
--    columns of 1.5 l0), summed over the fluid and over its bottom layer (z < l0), and the share
--    of fluid particles on the free surface (p = 0).
local scc = require "scc"
local slump = require "scc.slump"
local lbox = require "scc.lbox"
local seg = require "scc.segregation"

local g = 9.81
print("Static bound (shallow layer, inertia-free) on the slump flow of the 5.5 L cone: spread SF and centre height H (mm)")
print("on a no-slip plate and on the case's plate with Eq. 18's slip (tau_sy, Table 4)")
print("series | yield stress                                    | no-slip: SF / H / H/R  | slip: SF / H / H/R")
local bounds = {}
for series = 1, 2 do
  local m, slip = lbox.paper_concrete(series)
  local rows = {
    { "decayed", m.water_cohesion, m.friction_angle, "C_wl + sigma_n tan(phi_c)" },
    { "sigma_n = 0", m.water_cohesion, 0, "C_wl (Roussel-Coussot)" },
    { "C_wl dropped", 0, m.friction_angle, "sigma_n tan(phi_c)" },
    { "fresh", m.water_cohesion, m.contact_angle + m.friction_angle, "C_wl + sigma_n tan(theta_f + phi_c)" },
  }
  bounds[series] = {}
  for _, r in ipairs(rows) do
    local sf, H = slump.static_spread{ cohesion = r[2], friction = r[3], density = m.density }
    local sf_s, H_s = slump.static_spread{ cohesion = r[2], friction = r[3], density = m.density, wall_yield = slip.tau_sy }
    bounds[series][r[1]] = { sf, sf_s }
    print(("  No. %d | %-12s %-35s| %5.1f / %5.1f / %4.2f | %5.1f / %5.1f / %4.2f"):format(series, r[1], r[4], 1e3 * sf, 1e3 * H,
      2 * H / sf, 1e3 * sf_s, 1e3 * H_s, 2 * H_s / sf_s))
  end
  print(("  No. %d: rho %g kg/m^3, C_wl %g Pa, phi_c %g rad, theta_f %g rad, tau_sy %g Pa (Tables 2, 4)"):format(series, m.density,
    m.water_cohesion, m.friction_angle, m.contact_angle, slip.tau_sy))
end
print("EN 206 slump-flow class SF1 starts at 550 mm.")

local run = scc.param("run", "")
if run ~= "" then
  local series = scc.param("series", 1)
  local l0 = scc.param("spacing", 0.02)
  local m = lbox.paper_concrete(series)
  local files = seg.frame_files(run)
  if #files == 0 then error("slump_bound: " .. run .. " holds no frames") end
  local f = scc.read_frame(files[#files], { "position", "kind", "pressure", "normal_stress" })
  local pos, kind, pr, sn = f.fields.position, f.fields.kind, f.fields.pressure, f.fields.normal_stress
  local cell = 1.5 * l0
  local top = {}
  local function key(i) return math.floor(pos[3 * i - 2] / cell) .. ":" .. math.floor(pos[3 * i - 1] / cell) end
  local x0, x1, y0, y1 = math.huge, -math.huge, math.huge, -math.huge
  local fluid = 0
  for i = 1, f.count do
    if kind[i] == 0 then
      fluid = fluid + 1
      local k = key(i)
      top[k] = math.max(top[k] or -math.huge, pos[3 * i])
      x0, x1 = math.min(x0, pos[3 * i - 2]), math.max(x1, pos[3 * i - 2])
      y0, y1 = math.min(y0, pos[3 * i - 1]), math.max(y1, pos[3 * i - 1])
    end
  end
  local s_all, h_all, s_bed, h_bed, surface, zmax = 0, 0, 0, 0, 0, 0
  for i = 1, f.count do
    if kind[i] == 0 then
      local z = pos[3 * i]
      local hyd = m.density * g * (top[key(i)] + 0.5 * l0 - z)
      s_all, h_all = s_all + sn[i], h_all + hyd
      if z < l0 then s_bed, h_bed = s_bed + sn[i], h_bed + hyd end
      if pr[i] == 0 then surface = surface + 1 end
      zmax = math.max(zmax, z)
    end
  end
  local sf = ((x1 - x0) + (y1 - y0)) / 2 + l0
  print(("run %s, last frame t = %.2f s: %d fluid particles of %.0f mm, concrete No. %d"):format(run, f.time, fluid, 1e3 * l0, series))
  print(("  spread %.0f mm (bound on the slip plate: decayed %.0f mm, sigma_n = 0 %.0f mm); thickest column %.0f mm (%.1f particles)"):format(1e3 * sf,
    1e3 * bounds[series]["decayed"][2], 1e3 * bounds[series]["sigma_n = 0"][2], 1e3 * (zmax + 0.5 * l0), (zmax + 0.5 * l0) / l0))
  print(("  sigma_n / hydrostatic: %.3f over the fluid, %.3f over its bottom layer; %.0f %% of the fluid on the free surface (p = 0)"):format(
    s_all / h_all, s_bed / math.max(h_bed, 1e-300), 100 * surface / fluid))
end
