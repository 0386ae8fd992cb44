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
-- 3. With --set run=: the law's own creep, a thin film (scc.thin_film) of Eqs. 4-7 with theta = 0
--    and the engine's Eq. 18 started from the run's deposit at `from` (3.5 s, the cone clear) and
--    advanced to the run's last frame, against the run: the spread and the rms radius about the
--    plate centre. Options: from (s), film_dt (5e-4 s), film_passes (6), later (s, 0: the film
--    that much further on).
local scc = require "scc"
local slump = require "scc.slump"
local lbox = require "scc.lbox"
local seg = require "scc.segregation"
local tf = require "scc.thin_film"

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

-- The law's own creep (with --set run=): the VGM law of Eqs. 4-7 with the contact angle decayed
-- away (theta = 0: the least stiff the law can be, so the most it can creep) and Eq. 18's slip as
-- the engine regularises it (docs/method.md, step 5), as an axisymmetric thin film
-- (scripts/scc/thin_film.lua) started from the run's deposit at `from` s (annuli of l0 about the
-- plate centre, each with the particles' volume l0^3) and advanced to the run's last frame.
local function vgm_film(m, slip, h, dr)
  local C, t, gf, eta = m.water_cohesion, math.tan(m.friction_angle), m.yield_shear_rate, m.basic_viscosity
  local function rate(tau, sn)
    local ty = C + sn * t
    if tau < ty then return tau * gf / ty end
    if tau < ty + eta * gf then return gf end
    return (tau - ty) / eta
  end
  local vc = 1e-4  -- m/s, the engine's regularisation of Eq. 18
  local function slip_speed(tb)
    if tb <= slip.tau_sy + slip.eta_s * vc then return tb / (slip.eta_s + slip.tau_sy / vc) end
    return (tb - slip.tau_sy) / slip.eta_s
  end
  return tf.new{ dr = dr, h = h, density = m.density, shear_rate = rate, slip = slip_speed,
                 dt_max = scc.param("film_dt", 5e-4), passes = scc.param("film_passes", 6) }
end

local run = scc.param("run", "")
if run ~= "" then
  local series = scc.param("series", 1)
  local l0 = scc.param("spacing", 0.02)
  local m, slip = lbox.paper_concrete(series)
  local files = seg.frame_files(run)
  if #files == 0 then error("slump_bound: " .. run .. " holds no frames") end
  -- The plate centre: the centroid of the concrete in the cone, the run's first frame.
  local cx, cy
  do
    local f0 = scc.read_frame(files[1], { "position", "kind" })
    local sx, sy, nf = 0, 0, 0
    for i = 1, f0.count do
      if f0.fields.kind[i] == 0 then
        sx, sy, nf = sx + f0.fields.position[3 * i - 2], sy + f0.fields.position[3 * i - 1], nf + 1
      end
    end
    cx, cy = sx / nf, sy / nf
  end
  -- A frame's spread (as slump.spread: extents along x and y, centres + l0), its radial profile
  -- (annuli of l0 about the centre, each particle l0^3) and its rms radius about the centre.
  local function extent_and_profile(fr)
    local p, kd = fr.fields.position, fr.fields.kind
    local a0, a1, b0, b1 = math.huge, -math.huge, math.huge, -math.huge
    local count, r2, nf = {}, 0, 0
    for i = 1, fr.count do
      if kd[i] == 0 then
        local x, y = p[3 * i - 2], p[3 * i - 1]
        a0, a1, b0, b1 = math.min(a0, x), math.max(a1, x), math.min(b0, y), math.max(b1, y)
        local d2 = (x - cx) ^ 2 + (y - cy) ^ 2
        local k = math.floor(math.sqrt(d2) / l0) + 1
        count[k] = (count[k] or 0) + 1
        r2, nf = r2 + d2, nf + 1
      end
    end
    local h, kmax = {}, 0
    for k in pairs(count) do kmax = math.max(kmax, k) end
    for k = 1, kmax do h[k] = (count[k] or 0) * l0 ^ 3 / (math.pi * l0 ^ 2 * (k ^ 2 - (k - 1) ^ 2)) end
    return ((a1 - a0) + (b1 - b0)) / 2 + l0, h, math.sqrt(r2 / nf), nf
  end
  local f = scc.read_frame(files[#files], { "position", "kind", "pressure", "normal_stress" })
  local sf, _, rms1, fluid = extent_and_profile(f)
  local pos, kind, pr, sn = f.fields.position, f.fields.kind, f.fields.pressure, f.fields.normal_stress
  local cell = 1.5 * l0
  local top = {}
  local function key(i) return math.floor(pos[3 * i - 2] / cell) .. ":" .. math.floor(pos[3 * i - 1] / cell) end
  for i = 1, f.count do
    if kind[i] == 0 then
      local k = key(i)
      top[k] = math.max(top[k] or -math.huge, pos[3 * i])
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
  print(("run %s, last frame t = %.2f s: %d fluid particles of %.0f mm, concrete No. %d"):format(run, f.time, fluid, 1e3 * l0, series))
  print(("  spread %.0f mm (bound on the slip plate: decayed %.0f mm, sigma_n = 0 %.0f mm); thickest column %.0f mm (%.1f particles)"):format(1e3 * sf,
    1e3 * bounds[series]["decayed"][2], 1e3 * bounds[series]["sigma_n = 0"][2], 1e3 * (zmax + 0.5 * l0), (zmax + 0.5 * l0) / l0))
  print(("  sigma_n / hydrostatic: %.3f over the fluid, %.3f over its bottom layer; %.0f %% of the fluid on the free surface (p = 0)"):format(
    s_all / h_all, s_bed / math.max(h_bed, 1e-300), 100 * surface / fluid))
  -- The law's creep from `from` s to the last frame, against the run's.
  local from = scc.param("from", 3.5)
  local first
  for _, file in ipairs(files) do
    local fr = scc.read_frame(file, { "position", "kind" })
    if fr.time >= from - 1e-9 then first = fr break end
  end
  if not first then error("slump_bound: no frame at or after from = " .. from .. " s") end
  local sf0, h0, rms0 = extent_and_profile(first)
  -- Cells of l0 / 4 (each annulus's mean height on its four), the front where h falls below l0 / 20.
  local sub, h_min = 4, 0.05 * l0
  local hf = {}
  for k = 1, #h0 do for _ = 1, sub do hf[#hf + 1] = h0[k] end end
  local film = vgm_film(m, slip, hf, l0 / sub)
  local front0, frms0 = 2 * film:front(h_min), film:rms_radius()
  film:advance(f.time - first.time)
  local front1, frms1 = 2 * film:front(h_min), film:rms_radius()
  print(("  from t = %.2f s to %.2f s: the run's SF %.0f -> %.0f mm (%+.0f mm); the law alone (thin film, theta = 0, from the run's profile)"
    .. " %.0f -> %.0f mm (%+.0f mm)"):format(first.time, f.time, 1e3 * sf0, 1e3 * sf, 1e3 * (sf - sf0), 1e3 * front0, 1e3 * front1,
    1e3 * (front1 - front0)))
  print(("  rms radius: the run's %.1f -> %.1f mm (%+.1f mm), the law's %.1f -> %.1f mm (%+.1f mm)"):format(1e3 * rms0, 1e3 * rms1,
    1e3 * (rms1 - rms0), 1e3 * frms0, 1e3 * frms1, 1e3 * (frms1 - frms0)))
  -- --set later=T: the law alone T s further on (slow: minutes per 10 s of film at 10 mm).
  local later = scc.param("later", 0)
  if later > 0 then
    film:advance(f.time - first.time + later)
    print(("  the law alone %g s later: SF %.0f mm, rms radius %.1f mm (the yield-stress bound on the slip plate %.0f mm)"):format(later,
      1e3 * 2 * film:front(h_min), 1e3 * film:rms_radius(), 1e3 * bounds[series]["decayed"][2]))
  end
end
