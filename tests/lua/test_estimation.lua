-- Eqs. 12-15 from Lua: round trips and the error messages.
local m = require("scc").materials
local function close(a, b, tol) return math.abs(a - b) <= tol * math.abs(b) end

-- Eq. 12 forward, then solved for mu_*: the round trip gives the intrinsic viscosity back.
local eta = m.suspension_viscosity{ matrix = 172, phi = 0.34, phi_m = 0.6, mu_star = 2.8 }
assert(close(eta, 172 * (1 - 0.34 / 0.6) ^ (-2.8 * 0.6), 1e-12), "Eq. 12 value " .. eta)
local mu = m.intrinsic_viscosity{ suspension = eta, matrix = 172, phi = 0.34, phi_m = 0.6 }
assert(close(mu, 2.8, 1e-10), "mu_* round trip " .. mu)

-- Eq. 13 forward and back.
local tau = m.suspension_yield_stress{ matrix = 50, phi = 0.34, phi_m = 0.6, tau_star = 7.43 }
assert(close(tau, 50 * math.sqrt((1 - 0.34) * (1 - 0.34 / 0.6) ^ (-7.43 * 0.6)), 1e-12), "Eq. 13 " .. tau)
local ts = m.intrinsic_yield_stress{ suspension = tau, matrix = 50, phi = 0.34, phi_m = 0.6 }
assert(close(ts, 7.43, 1e-10), "tau_* round trip " .. ts)

-- Eqs. 14-15 are Eqs. 13-12 with the CA-assembly fraction.
assert(close(m.ca_plastic_viscosity{ mortar = 172, phi_ca = 0.34, phi_m = 0.6, mu_star = 2.8 }, eta, 1e-12))
assert(close(m.ca_reference_yield_stress{ mortar = 50, phi_ca = 0.34, phi_m = 0.6, tau_star = 7.43 }, tau, 1e-12))

-- Errors name the function and the argument.
local ok, msg = pcall(m.suspension_viscosity, { matrix = 172, phi = 0.7, phi_m = 0.6, mu_star = 2.8 })
assert(not ok and msg:find("scc.materials.suspension_viscosity", 1, true), msg)
print("range error: " .. msg)
ok, msg = pcall(m.intrinsic_viscosity, { suspension = 1, matrix = 1, phi = 0.3 })
assert(not ok and msg:find("phi_m", 1, true), msg)
ok, msg = pcall(m.intrinsic_viscosity, { suspension = 1, matrix = 1, phi = 0.3, phi_m = 0.6, mu = 1 })
assert(not ok and msg:find("unknown key", 1, true), msg)
print("ok")
