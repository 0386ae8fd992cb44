-- Shape index of a real aggregate from the particle permeability test (Li 2014; reference paper
-- section 2.3): Eq. 1 (shape index), Eq. 2 (specific surface from the permeability coefficient)
-- and Eq. 3 (mean diameter from a sieve analysis, Teranishi and Tanigawa 2007). SI units
-- throughout except where a unit is named; Eq. 3 returns d_m in the unit of the sieve sizes.
local M = {}

local function need(t, key, where, positive)
  local v = t[key]
  if type(v) ~= "number" or v ~= v then
    error(where .. ": " .. key .. ": expected a number, got " .. tostring(v), 3)
  end
  if positive and not (v > 0) then error(where .. ": " .. key .. ": expected > 0, got " .. tostring(v), 3) end
  return v
end

-- Eq. 1: SI = 6 / (SS d_m). ss: surface per volume of the particles (m^2/m^3, > 0); d_m: their
-- mean diameter (m, > 0). A sphere of diameter d has SS = 6/d and SI = 1.
function M.shape_index(ss, d_m)
  local where = "shape_index.shape_index"
  need({ ss = ss }, "ss", where, true)
  need({ d_m = d_m }, "d_m", where, true)
  return 6 / (ss * d_m)
end

-- Eq. 2: SS = rho_s SS_m, SS_m = sqrt(C g / (eta_f rho_f k D_r^2) e^3 / (1 + e)), D_r = rho_s / rho_f.
-- def = { rho_s = dry density of the aggregate (kg/m^3), eta_f = viscosity of the test fluid
-- (Pa s; the paper's water glass: 0.142), rho_f = density of the fluid (kg/m^3), k = permeability
-- coefficient from the test (m/s), e = void ratio of the particle bed (-), C = 0.5 (spherical
-- particles), g = 9.81 (m/s^2) }. Returns SS (m^2/m^3) and SS_m (m^2/kg).
function M.specific_surface(def)
  local where = "shape_index.specific_surface"
  if type(def) ~= "table" then error(where .. ": expected a definition table, got " .. type(def), 2) end
  local allowed = { rho_s = true, eta_f = true, rho_f = true, k = true, e = true, C = true, g = true }
  for key in pairs(def) do
    if not allowed[key] then error(where .. ": unknown key '" .. tostring(key) .. "' (allowed: rho_s, eta_f, rho_f, k, e, C, g)", 2) end
  end
  local rho_s, eta_f = need(def, "rho_s", where, true), need(def, "eta_f", where, true)
  local rho_f, k, e = need(def, "rho_f", where, true), need(def, "k", where, true), need(def, "e", where, true)
  local C = def.C == nil and 0.5 or need(def, "C", where, true)
  local g = def.g == nil and 9.81 or need(def, "g", where, true)
  local d_r = rho_s / rho_f
  local ss_m = math.sqrt(C * g / (eta_f * rho_f * k * d_r * d_r) * e ^ 3 / (1 + e))
  return rho_s * ss_m, ss_m
end

-- Eq. 3: d_m = 1 / sum_n (ln D_{n+1} - ln D_n) V_n / (D_{n+1} - D_n). sieves: nominal openings
-- D_1 < D_2 < ... < D_{n+1} (any one unit, > 0); fractions: V_1..V_n, the volume share retained
-- between D_n and D_{n+1} (>= 0, summing to 1 within 1e-6). The term is the mean of 1/D over the
-- interval, so d_m is the volume-weighted harmonic mean diameter, the one for which SS = 6/d_m
-- holds for spheres.
function M.mean_diameter(sieves, fractions)
  local where = "shape_index.mean_diameter"
  if type(sieves) ~= "table" or #sieves < 2 then
    error(where .. ": sieves: expected an array of at least 2 openings, got " .. (type(sieves) == "table" and #sieves .. " entries" or type(sieves)), 2)
  end
  if type(fractions) ~= "table" or #fractions ~= #sieves - 1 then
    error(("%s: fractions: expected %d numbers (one per interval between the %d sieves), got %s"):format(
          where, #sieves - 1, #sieves, type(fractions) == "table" and #fractions or type(fractions)), 2)
  end
  local sum, total = 0, 0
  for n = 1, #sieves - 1 do
    local a, b, v = sieves[n], sieves[n + 1], fractions[n]
    if type(a) ~= "number" or not (a > 0) then error(where .. ": sieves[" .. n .. "]: expected > 0, got " .. tostring(a), 2) end
    if type(b) ~= "number" or not (b > a) then
      error(where .. ": sieves[" .. (n + 1) .. "]: expected > sieves[" .. n .. "] = " .. a .. " (ascending), got " .. tostring(b), 2)
    end
    if type(v) ~= "number" or not (v >= 0) then error(where .. ": fractions[" .. n .. "]: expected >= 0, got " .. tostring(v), 2) end
    sum = sum + (math.log(b) - math.log(a)) * v / (b - a)
    total = total + v
  end
  if math.abs(total - 1) > 1e-6 then
    error(where .. ": fractions: expected a sum of 1, got " .. string.format("%.6g", total), 2)
  end
  return 1 / sum
end

return M
