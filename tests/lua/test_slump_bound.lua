-- slump.static_spread (scripts/scc/slump.lua): the largest spread at which a yield-stress
-- material with tau_y = c + sigma_n tan(phi) can rest, from the static shallow-layer profile
-- |dh/dr| = tan(phi) + c / (rho g h). Checked against its two closed-form limits.
local scc = require "scc"
local slump = require "scc.slump"
local E = scc.expect

scc.test("static_spread without friction is the pancake of Roussel and Coussot (2005)", function()
  for _, case in ipairs{ { c = 124.6, rho = 2300 }, { c = 88.9, rho = 1876 }, { c = 20, rho = 2000, V = 0.01 } } do
    local V = case.V or slump.volume
    local sf, H = slump.static_spread{ cohesion = case.c, friction = 0, density = case.rho, volume = V }
    -- tau_y = 225 rho g V^2 / (128 pi^2 R^5)
    local exact = 2 * (225 * case.rho * 9.81 * V ^ 2 / (128 * math.pi ^ 2 * case.c)) ^ 0.2
    print(("c %.1f Pa, rho %g: SF %.4f mm, closed form %.4f mm, centre height %.1f mm"):format(case.c, case.rho, 1e3 * sf, 1e3 * exact, 1e3 * H))
    E.that(math.abs(sf / exact - 1) < 1e-5, ("SF %.6f m against %.6f m"):format(sf, exact))
    -- its centre: H^2 = 2 c R / (rho g)
    E.that(math.abs(H / math.sqrt(case.c * sf / (case.rho * 9.81)) - 1) < 1e-5, "centre height of the pancake")
  end
end)

scc.test("static_spread without cohesion is a cone of slope tan(phi)", function()
  for _, phi in ipairs{ 0.1, 0.15, 0.76 } do
    local sf, H = slump.static_spread{ cohesion = 0, friction = phi, density = 2300 }
    local R = (3 * slump.volume / (math.pi * math.tan(phi))) ^ (1 / 3)
    print(("phi %.2f rad: SF %.4f mm, cone %.4f mm"):format(phi, 1e3 * sf, 2e3 * R))
    E.that(math.abs(sf / (2 * R) - 1) < 1e-5, ("SF %.6f m against %.6f m"):format(sf, 2 * R))
    E.that(math.abs(H / (math.tan(phi) * R) - 1) < 1e-5, "cone height")
  end
end)

scc.test("static_spread with a slip wall: the pancake of tau_sy where the wall is the weaker", function()
  -- No friction, tau_sy < c: the wall's slope b / h everywhere, the pancake of tau_sy.
  local sf = slump.static_spread{ cohesion = 124.6, friction = 0, density = 2300, wall_yield = 100 }
  local exact = 2 * (225 * 2300 * 9.81 * slump.volume ^ 2 / (128 * math.pi ^ 2 * 100)) ^ 0.2
  print(("tau_sy 100 Pa < c: SF %.4f mm, pancake of tau_sy %.4f mm"):format(1e3 * sf, 1e3 * exact))
  E.that(math.abs(sf / exact - 1) < 1e-5, ("SF %.6f m against %.6f m"):format(sf, exact))
  -- A wall stronger than the material everywhere changes nothing.
  local free = slump.static_spread{ cohesion = 124.6, friction = 0.15, density = 2300 }
  local strong = slump.static_spread{ cohesion = 124.6, friction = 0.15, density = 2300, wall_yield = 1e6 }
  E.that(math.abs(strong / free - 1) < 1e-5, ("a wall of 1 MPa: %.6f m against %.6f m"):format(strong, free))
  -- Between: No. 1's wall (148 Pa) is the weaker where the deposit is more than 7 mm thick, the
  -- material at its edge. The slope min(t + a/h, b/h) is below each of the two and above
  -- min(a, b) / h, so the spread is above the material's bound and the pancake of tau_sy, and
  -- below the pancake of min(c, tau_sy).
  local slip = slump.static_spread{ cohesion = 124.6, friction = 0.15, density = 2300, wall_yield = 148 }
  local function pancake(tau) return 2 * (225 * 2300 * 9.81 * slump.volume ^ 2 / (128 * math.pi ^ 2 * tau)) ^ 0.2 end
  print(("No. 1 with tau_sy 148 Pa: SF %.1f mm (material alone %.1f, pancake of 148 Pa %.1f, of 124.6 Pa %.1f)"):format(1e3 * slip,
    1e3 * free, 1e3 * pancake(148), 1e3 * pancake(124.6)))
  E.that(slip > free and slip > pancake(148) and slip < pancake(124.6),
    "the slip wall's bound lies above the material's and tau_sy's pancake, below that of min(c, tau_sy)")
end)

scc.test("static_spread: both terms spread less than either alone", function()
  local both = slump.static_spread{ cohesion = 124.6, friction = 0.15, density = 2300 }
  local c_only = slump.static_spread{ cohesion = 124.6, friction = 0, density = 2300 }
  local phi_only = slump.static_spread{ cohesion = 0, friction = 0.15, density = 2300 }
  print(("No. 1: both %.1f mm, cohesion alone %.1f mm, friction alone %.1f mm"):format(1e3 * both, 1e3 * c_only, 1e3 * phi_only))
  E.that(both < c_only and both < phi_only, "a larger yield stress everywhere must give a smaller spread")
end)

scc.test("static_spread: bad input is an error naming the field", function()
  E.error(function() slump.static_spread{ cohesion = -1, friction = 0.1, density = 2300 } end, "cohesion")
  E.error(function() slump.static_spread{ cohesion = 10, friction = 2, density = 2300 } end, "friction")
  E.error(function() slump.static_spread{ cohesion = 10, friction = 0.1 } end, "density")
  E.error(function() slump.static_spread{ cohesion = 0, friction = 0, density = 2300 } end, "both 0")
  E.error(function() slump.static_spread{ cohesion = 10, friction = 0.1, density = 2300, wall_yield = 0 } end, "wall_yield")
end)
