-- Eqs. 12-15 from Lua: round trips and the error messages.
local scc = require "scc"
local m = scc.materials
local E = scc.expect
-- |a - b| <= tol |b|
local function close(a, b, tol, what) return E.near(a, b, tol * math.abs(b), what) end

scc.test("Eqs. 12-15: forward values and round trips", function()
  -- Eq. 12 forward, then solved for mu_*: the round trip gives the intrinsic viscosity back.
  local eta = m.suspension_viscosity{ matrix = 172, phi = 0.34, phi_m = 0.6, mu_star = 2.8 }
  close(eta, 172 * (1 - 0.34 / 0.6) ^ (-2.8 * 0.6), 1e-12, "Eq. 12 value")
  local mu = m.intrinsic_viscosity{ suspension = eta, matrix = 172, phi = 0.34, phi_m = 0.6 }
  close(mu, 2.8, 1e-10, "mu_* round trip")

  -- Eq. 13 forward and back.
  local tau = m.suspension_yield_stress{ matrix = 50, phi = 0.34, phi_m = 0.6, tau_star = 7.43 }
  close(tau, 50 * math.sqrt((1 - 0.34) * (1 - 0.34 / 0.6) ^ (-7.43 * 0.6)), 1e-12, "Eq. 13")
  local ts = m.intrinsic_yield_stress{ suspension = tau, matrix = 50, phi = 0.34, phi_m = 0.6 }
  close(ts, 7.43, 1e-10, "tau_* round trip")

  -- Eqs. 14-15 are Eqs. 13-12 with the CA-assembly fraction.
  close(m.ca_plastic_viscosity{ mortar = 172, phi_ca = 0.34, phi_m = 0.6, mu_star = 2.8 }, eta, 1e-12, "Eq. 15")
  close(m.ca_reference_yield_stress{ mortar = 50, phi_ca = 0.34, phi_m = 0.6, tau_star = 7.43 }, tau, 1e-12, "Eq. 14")
end)

scc.test("errors name the function and the argument", function()
  local msg = E.error(function() m.suspension_viscosity{ matrix = 172, phi = 0.7, phi_m = 0.6, mu_star = 2.8 } end,
                      "scc.materials.suspension_viscosity", "phi above phi_m")
  print("range error: " .. msg)
  E.error(function() m.intrinsic_viscosity{ suspension = 1, matrix = 1, phi = 0.3 } end, "phi_m", "phi_m missing")
  E.error(function() m.intrinsic_viscosity{ suspension = 1, matrix = 1, phi = 0.3, phi_m = 0.6, mu = 1 } end,
          "unknown key", "an unknown key")
end)
