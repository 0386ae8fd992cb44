-- Does a yield-stress layer stay at rest? (issue 10, the stop of a yield-stress flow.) 2D, a uniform
-- Bingham layer of depth frac h_c on a plane inclined by deg degrees (gravity tilted, periodic along
-- the plane, no-slip bed), h_c = tau_y / (rho g sin(alpha)) = 10 l0, so a layer with frac < 1 must
-- not move. The particles start on the lattice or jittered by jitter l0 (uniform in each
-- coordinate, seed 7), at rest or with a speed u0 along the plane. Printed at 0.5, 1, 2, 4 and 8 s:
-- mean speed, largest speed, mean shear rate, mean viscosity, mean downslope velocity of the layer
-- and the share of its particles in plugs (yield_projection: `projection`, default 0).
--   sccflow scripts/studies/yield_layer.lua --quiet [--set frac=0.8] [--set deg=30] [--set pre=1000]
--        [--set jitter=0] [--set u0=0] [--set projection=1]
--   (pre: preyield viscosity / plastic viscosity; frac > 1: a layer that must flow; its uniform
--    flow has a plug of depth h_c on a sheared layer of depth H - h_c moving at the surface with
--    rho g sin(alpha) (H - h_c)^2 / (2 eta_p), printed as "uniform flow")
local scc = require "scc"
local g = scc.geometry
local l0 = 0.005
local hc = 10 * l0
local frac = scc.param("frac", 0.8)
local deg = scc.param("deg", 30)
local pre = scc.param("pre", 1000)
local a = math.rad(deg)
local tau = 1000 * 9.81 * math.sin(a) * hc
local L = 20 * l0
local H = math.floor(frac * hc / l0 + 0.5) * l0
local scene = scc.scene{ dim = 2, spacing = l0, gravity = { 9.81 * math.sin(a), -9.81 * math.cos(a) },
  periodic = { x = { 0, L } }, dt_max = 2e-3, courant = 0.2, threads = 1,
  yield_projection = scc.param("projection", 0) ~= 0 }
local big = 10
local fw = g.formwork{ cavity = { g.box{ min = { 0, 0 }, max = { L, 5 * hc } } },
  openings = { g.box{ min = { -big, -big }, max = { 0, big } }, g.box{ min = { L, -big }, max = { L + big, big } },
               g.box{ min = { -big, 4 * hc }, max = { big, big } } } }
scene:walls(fw, { name = "plane", slip = "no_slip", layers = 3 })
local m = scene:material{ name = "b", density = 1000, model = "bingham", yield_stress = tau, plastic_viscosity = 10, preyield_viscosity = pre * 10 }
local jit = scc.param("jitter", 0) * l0
local pts = {}
math.randomseed(7)
for ix = 0, math.floor(L / l0 + 0.5) - 1 do
  for iy = 0, math.floor(H / l0 + 0.5) - 1 do
    pts[#pts + 1] = { (ix + 0.5) * l0 + jit * (2 * math.random() - 1), (iy + 0.5) * l0 + jit * (2 * math.random() - 1) }
  end
end
scene:add_particles(m, pts, { velocity = { scc.param("u0", 0), 0 } })
if H > hc then
  print(string.format("uniform flow: plug speed %.4e m/s", 1000 * 9.81 * math.sin(a) * (H - hc) ^ 2 / (2 * 10)))
end
for _, t in ipairs{ 0.5, 1, 2, 4, 8 } do
  scene:run{ t_end = t, progress = false }
  local s = scene:box_stats{ min = { -1, -1 }, max = { 2, 2 }, field = "speed" }
  local sr = scene:box_stats{ min = { -1, -1 }, max = { 2, 2 }, field = "shear_rate" }
  local vis = scene:box_stats{ min = { -1, -1 }, max = { 2, 2 }, field = "viscosity" }
  local vx = scene:box_stats{ min = { -1, -1 }, max = { 2, 2 }, field = "vx" }
  local plug = scene:field("plug", "fluid")
  local inplug, vmax = 0, 0
  local v = scene:field("velocity", "fluid")
  for i = 1, #v do vmax = math.max(vmax, math.sqrt(v[i][1] ^ 2 + v[i][2] ^ 2)) end
  for i = 1, #plug do if plug[i] > 0 then inplug = inplug + 1 end end
  print(string.format("H %.0f mm (%.2f h_c) t %4.1f  mean speed %.3e  max %.3e  mean shear rate %.3e  mean visc %.3e  mean vx %.3e  in plugs %.2f",
    H*1e3, H/hc, t, s.mean, vmax, sr.mean, vis.mean, vx.mean, inplug / #plug))
end
