-- scc.thin_film (scripts/scc/thin_film.lua) against the similarity solution of an axisymmetric
-- Newtonian film of constant volume V (viscosity mu): with k = rho g / (3 mu),
--   h = (4 V / (3 pi R^2)) (1 - (r/R)^2)^(1/3),  R(t) = (V^3 k / C0^3)^(1/8) t^(1/8),
--   C0 = (3 pi / 8) (3/2)^(1/3)   (so R = 0.7143 (rho g V^3 t / (3 mu))^(1/8)),
-- whose rms radius is sqrt(3/7) R; and a Bingham film that stops at the slump bound.
local scc = require "scc"
local tf = require "scc.thin_film"
local slump = require "scc.slump"
local E = scc.expect

local rho, g, mu, V = 1000, 9.81, 10, 1e-3
local C0 = (3 * math.pi / 8) * 1.5 ^ (1 / 3)
local function radius(t) return (V ^ 3 * rho * g / (3 * mu) / C0 ^ 3) ^ 0.125 * t ^ 0.125 end

scc.test("a Newtonian film spreads as the similarity solution", function()
  local t0, t1, dr = 1, 16, 0.002
  local R0 = radius(t0)
  local H0 = 4 * V / (3 * math.pi * R0 ^ 2)
  local h = {}
  for k = 1, math.ceil(R0 / dr) + 2 do
    local r = (k - 0.5) * dr
    h[k] = r < R0 and H0 * (1 - (r / R0) ^ 2) ^ (1 / 3) or 0
  end
  local film = tf.new{ dr = dr, h = h, density = rho, shear_rate = function(tau) return tau / mu end, dt_max = 0.01 }
  local v0 = film:volume()
  film:advance(t1 - t0)
  local rms, exact = film:rms_radius(), math.sqrt(3 / 7) * radius(t1)
  print(("rms radius at t = %g s: %.5f m, similarity %.5f m (error %+.2f %%); R %.4f -> %.4f m; volume %.6e -> %.6e m^3"):format(t1, rms,
    exact, 100 * (rms / exact - 1), R0, radius(t1), v0, film:volume()))
  E.that(math.abs(rms / exact - 1) < 0.01, ("rms radius %.5f against %.5f m"):format(rms, exact))
  E.that(math.abs(film:volume() / v0 - 1) < 1e-9, "the volume is kept")
end)

scc.test("a Bingham film comes to rest at the static bound", function()
  -- Bi-viscous Bingham with a pre-yield viscosity 1e4 times the plastic one: a cylinder of 5.5 L
  -- collapses and slows to the creep of eta_0; its front then lies at the bound of slump.static_spread.
  local tau_y, eta, eta0 = 100, 10, 1e5
  local rate = function(tau) return tau < tau_y and tau / eta0 or tau_y / eta0 + (tau - tau_y) / eta end
  local dr, R0 = 0.005, 0.1
  local H0 = slump.volume / (math.pi * R0 ^ 2)
  local h = {}
  for k = 1, 40 do h[k] = (k - 0.5) * dr < R0 and H0 or 0 end
  local film = tf.new{ dr = dr, h = h, density = 2300, shear_rate = rate, dt_max = 0.005 }
  film:advance(20)
  local sf = 2 * film:front(1e-4)
  local bound = slump.static_spread{ cohesion = tau_y, friction = 0, density = 2300 }
  print(("Bingham film at 20 s: SF %.1f mm, static bound %.1f mm"):format(1e3 * sf, 1e3 * bound))
  E.that(math.abs(sf - bound) < 2 * 2 * dr, ("SF %.4f m against the bound %.4f m (two cells)"):format(sf, bound))
end)
