-- Validation (d): stability of the implicit viscosity at time steps far above the explicit limit.
--
--   sccflow scripts/validation/viscous_stability.lua
--   sccflow scripts/validation/viscous_stability.lua --set viscosity=1e4 --set dt=5e-3 --set l0=0.0025
--
-- A 2D block of a very viscous Newtonian fluid (eta = 1000 Pa s, rho = 2300 kg/m^3, W x H =
-- 0.1 m x 0.2 m) collapses under gravity in an open tank 0.6 m long (no-slip walls), a viscous
-- dam break. The time step is fixed at dt = dt_max (the Courant limit courant l0 / |u|max is far
-- larger here, and the minimum dt of the run is what we report) and compared with the explicit
-- viscous limit of the diffusion term
--   dt_visc = rho l0^2 / (2 d eta)      (d = 2, the dimension; the von Neumann limit of forward
--                                        Euler for u_t = nu lap u, dt <= l0^2 / (2 d nu)).
-- (The other usual form, 0.125 l0^2 / nu, is 2 times smaller in 2D; it is printed too.)
-- Checks: min dt / dt_visc >= 50; the run stays bounded: no NaN, max speed below sqrt(2 g H)
-- (free fall from the top of the block), kinetic energy below the initial potential energy
-- M g H / 2 (relative to the floor); and the block does flow (its front advances).
-- The "error" in the CSV row is max speed / sqrt(2 g H).

local scc = require "scc"
local V = require "scc.validation"

local l0 = scc.param("l0", 0.005)
local eta = scc.param("viscosity", 1000)
local rho = scc.param("density", 2300)
local dt = scc.param("dt", 2e-3)
local t_end = scc.param("t_end", 2.0)
local W, Hb, L = 0.1, 0.2, 0.6
local grav = 9.81
local dim = 2

local dt_visc = rho * l0 * l0 / (2 * dim * eta)
local dt_visc2 = 0.125 * l0 * l0 / (eta / rho)
local g = scc.geometry
local clock = V.clock()
local scene = scc.scene{ dim = 2, spacing = l0, gravity = { 0, -grav }, dt_max = dt, courant = 0.5, threads = 1 }
local tank = g.open_box{ min = { 0, 0 }, max = { L, Hb + 0.1 } }
local wall = scene:walls(tank, { name = "tank", layers = 3 })
local mat = scene:material{ name = "viscous", density = rho, model = "newtonian", viscosity = eta }
local nf = scene:fill(g.box{ min = { 0, 0 }, max = { W, Hb } }, mat, { formwork = tank })
local mass = rho * W * Hb                -- kg per metre of depth
local pe0 = mass * grav * Hb / 2         -- J per metre
local vbound = math.sqrt(2 * grav * Hb)

V.header(string.format("Viscous collapse 2D: eta = %g Pa s, rho = %g, l0 = %g m, block %g x %g m, %d fluid + %d wall particles",
  eta, rho, l0, W, Hb, nf, wall.particles))
print(string.format("dt = %g s; explicit viscous limit dt_visc = rho l0^2/(2 d eta) = %.3e s -> dt/dt_visc = %.1f",
  dt, dt_visc, dt / dt_visc))
print(string.format("  (with 0.125 l0^2/nu = %.3e s the ratio would be %.1f)", dt_visc2, dt / dt_visc2))

local vmax, kemax, dtmin, bad, steps = 0, 0, math.huge, nil, 0
local front0 = scene:flow_front{ axis = "x" }
print("      t [s]   dt [s]     max speed [m/s]   kinetic energy [J/m]   front [m]")
local next_print = 0
repeat
  local r = scene:step()
  steps = steps + 1
  if r.max_speed ~= r.max_speed or r.kinetic_energy ~= r.kinetic_energy then bad = "NaN at step " .. r.step break end
  vmax = math.max(vmax, r.max_speed)
  kemax = math.max(kemax, r.kinetic_energy)
  dtmin = math.min(dtmin, r.dt)
  if r.time >= next_print - 1e-12 then
    print(string.format("  %8.3f  %.3e     %.4e        %.4e          %.4f", r.time, r.dt, r.max_speed,
      r.kinetic_energy, scene:flow_front{ axis = "x" }))
    next_print = next_print + t_end / 10
  end
until r.time >= t_end - 1e-12
local front = scene:flow_front{ axis = "x" }
local wall_time = clock()

print(string.format("%d steps, min dt = %.3e s, min dt/dt_visc = %.1f", steps, dtmin, dtmin / dt_visc))
print(string.format("max speed %.4g m/s (bound sqrt(2 g H) = %.4g m/s); max kinetic energy %.4g J/m (bound M g H/2 = %.4g J/m)",
  vmax, vbound, kemax, pe0))
print(string.format("front: %.4f m -> %.4f m   (wall time %.1f s)", front0, front, wall_time))
V.record{ case = "viscous_stability", resolution = Hb / l0, dt = dtmin, error = vmax / vbound, wall_time_s = wall_time }
V.assert(bad == nil, "no NaN" .. (bad and (": " .. bad) or ""))
V.assert(dtmin / dt_visc >= 50, string.format("min dt / dt_visc = %.1f >= 50", dtmin / dt_visc))
V.check("max speed / sqrt(2 g H)", vmax / vbound, 1)
V.check("max kinetic energy / (M g H/2)", kemax / pe0, 1)
V.assert(front > front0 + 2 * l0, string.format("the block flows: front advanced by %.4f m > 2 l0", front - front0))
V.finish("viscous_stability")
