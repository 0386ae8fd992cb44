-- Aggregates: the shape library (scripts/scc/aggregates/shapes.lua) and its errors, the CGAL shape
-- metrics from Lua, DPMP envelopes, Eqs. 1-3 (scripts/scc/shape_index.lua) and the fit
-- (scripts/scc/gradation.lua) on a case with one exact answer.
local scc = require "scc"
local shapes = require "scc.aggregates.shapes"
local dpmp = require "scc.aggregates.dpmp"
local si = require "scc.shape_index"
local gradation = require "scc.gradation"
local rng = require "scc.rng"

local fails = require("testutil").fails
local E = scc.expect
local near = E.near

scc.test("Eq. 1: the shape index", function()
  -- a sphere of 10 mm: SS = 6 / 0.01 = 600 1/m, SI = 6 / (600 * 0.01) = 1
  near(si.shape_index(600, 0.01), 1, 1e-12, "Eq. 1, sphere")
  -- SS = 1000 1/m, d_m = 0.012 m: SI = 6 / 12 = 0.5
  near(si.shape_index(1000, 0.012), 0.5, 1e-12, "Eq. 1")
  fails(function() si.shape_index(-1, 0.01) end, "shape_index.shape_index: ss: expected > 0, got -1")
end)

scc.test("Eq. 2: the specific surface", function()
  -- rho_s 2700, eta_f 0.142 Pa s, rho_f 1400, k 0.01 m/s, e 0.6, C 0.5, g 9.81:
  -- D_r = 2700/1400 = 1.928571; eta rho_f k D_r^2 = 0.142 * 1400 * 0.01 * 3.719388 = 7.394143;
  -- C g / that = 0.5 * 9.81 / 7.394143 = 0.663363; e^3 / (1 + e) = 0.216 / 1.6 = 0.135;
  -- SS_m = sqrt(0.663363 * 0.135) = sqrt(0.0895540) = 0.299256 m^2/kg; SS = 2700 SS_m = 807.99 1/m
  local ss, ssm = si.specific_surface{ rho_s = 2700, eta_f = 0.142, rho_f = 1400, k = 0.01, e = 0.6 }
  near(ssm, 0.299256, 1e-6, "Eq. 2, SS_m")
  near(ss, 807.99, 0.01, "Eq. 2, SS")
  fails(function() si.specific_surface{ rho_s = 2700, eta_f = 0.142, rho_f = 1400, k = 0.01 } end,
        "shape_index.specific_surface: e: expected a number, got nil")
  fails(function() si.specific_surface{ rho_s = 2700, eta_f = 0.142, rho_f = 1400, k = 0.01, e = 0.6, eta = 1 } end,
        "unknown key 'eta'")
end)

scc.test("Eq. 3: the mean diameter", function()
  -- sieves 5, 10, 20 mm, half in each interval: 1/d_m = 0.5 ln2 / 5 + 0.5 ln2 / 10 = 0.1039721,
  -- d_m = 9.617967 mm
  near(si.mean_diameter({ 5, 10, 20 }, { 0.5, 0.5 }), 9.617967, 1e-6, "Eq. 3")
  -- all in one interval [a, b]: d_m = (b - a) / ln(b / a); [10, 20]: 10 / ln 2 = 14.426950
  near(si.mean_diameter({ 5, 10, 20 }, { 0, 1 }), 14.426950, 1e-6, "Eq. 3, one interval")
  fails(function() si.mean_diameter({ 5, 10, 20 }, { 0.5, 0.4 }) end, "fractions: expected a sum of 1, got 0.9")
  fails(function() si.mean_diameter({ 10, 5 }, { 1 }) end, "sieves[2]: expected > sieves[1] = 10 (ascending), got 5")
  fails(function() si.mean_diameter({ 5, 10, 20 }, { 1 }) end, "fractions: expected 2 numbers")
end)

scc.test("aggregate metrics from Lua", function()
  local m = scc.geometry.aggregate_metrics({ { 0, 0, 0 }, { 1, 0, 0 } }, 0.01)
  near(m.volume, 2e-6, 1e-15, "bar volume")
  near(m.surface, 10e-4, 1e-15, "bar surface")
  near(m.short_axis, 0.01, 1e-12, "bar short axis")
  near(m.shape_index, 1.2, 1e-9, "bar SI")
  E.equal(m.particles, 2)
  fails(function() scc.geometry.aggregate_metrics({ { 0, 0, 0 }, { 0, 0, 0 } }, 0.01) end, "EP offset (0, 0, 0) given twice")
  fails(function() scc.geometry.aggregate_metrics({ { 0, 0.5, 0 } }, 0.01) end,
        "scc.geometry.aggregate_metrics: offsets[1]: expected integer lattice steps (offsets in units of l0), got 0.5")
  fails(function() scc.geometry.aggregate_metrics({}, 0.01) end, "offsets: expected at least one {i, j, k} offset, got an empty table")
  fails(function() scc.geometry.aggregate_metrics({ { 0, 0, 0 } }, -1) end, "l0: expected > 0 (m), got -1")
end)

scc.test("the shape library, user shapes and their errors", function()
  local names = shapes:names()
  E.equal(table.concat(names, " "), "LO TR LA CO PR IR", table.concat(names, " "))
  -- TR at 20 mm on 10 mm: the L of three EPs, SI 9/14
  local tr = shapes:offsets("TR", 0.02, 0.01)
  E.equal(#tr, 3, "TR(2) has 3 EPs, got " .. #tr)
  near(scc.geometry.aggregate_metrics(tr, 0.01).shape_index, 9 / 14, 1e-9, "TR(2) SI")
  E.equal(shapes:offsets("TR", 0.01, 0.01), nil, "TR does not exist at one cell")
  -- every built-in shape is a checked, face-connected cluster of the size asked
  for _, name in ipairs(names) do
    for n = 1, 4 do
      local cells = shapes:offsets(name, n * 0.01, 0.01)
      if cells then
        local mm = scc.geometry.aggregate_metrics(cells, 0.01)
        E.that(mm.breadth <= n * 0.01 + 1e-12, name .. "(" .. n .. ") breadth " .. mm.breadth)
      end
    end
  end
  -- IR is the same cluster every time (its own seed)
  local a1, a2 = shapes:offsets("IR", 0.03, 0.01), shapes:offsets("IR", 0.03, 0.01)
  E.that(#a1 == #a2 and #a1 == 11)
  for e = 1, #a1 do E.that(a1[e][1] == a2[e][1] and a1[e][2] == a2[e][2] and a1[e][3] == a2[e][3]) end

  -- user shapes, in a copy of the library
  local lib = shapes.new()
  lib:define_shape{ name = "ROD", description = "1 x 1 x 3n", offsets = function(size, l0)
    local n, out = shapes.cells_of(size, l0), {}
    for k = 0, 3 * n - 1 do out[#out + 1] = { 0, 0, k } end
    return out
  end }
  E.equal(#lib:offsets("ROD", 0.02, 0.01), 6)
  E.that(#lib:names() == 7 and #shapes:names() == 6, "define_shape on a copy leaves the default library alone")
  lib:define_shape{ name = "FIX", offsets = { [1] = { { 5, 5, 5 } }, [2] = { { 0, 0, 0 }, { 0, 1, 0 } } } }
  local fx = lib:offsets("FIX", 0.01, 0.01)
  E.that(#fx == 1 and fx[1][1] == 0, "fixed offsets shifted to start at 0")
  E.equal(lib:offsets("FIX", 0.03, 0.01), nil)
  fails(function() lib:define_shape{ name = "BAD", offsets = { [1] = { { 0, 0, 0 }, { 2, 0, 0 } } } } end,
        "not one face-connected piece (1 of 2 reached from the first)")
  fails(function() lib:define_shape{ name = "X Y", offsets = {} } end, "name: expected a name of letters, digits and _")
  fails(function() lib:define_shape{ name = "B", offsets = 3 } end, "offsets: expected a function(size, l0) or a table by cells, got number")
  fails(function() lib:define_shape{ name = "B", offset = {} } end, "unknown key 'offset'")
  lib:define_shape{ name = "DUP", offsets = function() return { { 0, 0, 0 }, { 0, 0, 0 } } end }
  fails(function() lib:offsets("DUP", 0.01, 0.01) end, "shapes:offsets: shape DUP at size 0.01 m: offset [2] {0, 0, 0} (shifted to start at 0) given twice")
  lib:define_shape{ name = "FRAC", offsets = function() return { { 0, 0.5, 0 } } end }
  fails(function() lib:offsets("FRAC", 0.01, 0.01) end, "offset [1]: expected integer lattice steps (units of l0), got 0.5")
  lib:define_shape{ name = "BOOM", offsets = function() error("no such size") end }
  fails(function() lib:offsets("BOOM", 0.01, 0.01) end, "shapes:offsets: shape BOOM at size 0.01 m:")
  fails(function() lib:offsets("NONE", 0.01, 0.01) end, "shapes:offsets: unknown shape 'NONE' (defined: LO, TR, LA, CO, PR, IR, ROD")
  fails(function() lib:offsets("LO", -1, 0.01) end, "size: expected > 0 (m), got -1")
end)

scc.test("DPMP envelopes", function()
  -- EP count = round(pi D^3 / (6 l0^3)): D = 20 mm, l0 = 10 mm: 4.19 -> 4; D = 10 mm: 0.52 -> 1
  E.that(dpmp.ep_count(0.02, 0.01) == 4 and dpmp.ep_count(0.01, 0.01) == 1 and dpmp.ep_count(0.03, 0.01) == 14)
  local r = rng.new(5)
  for _ = 1, 50 do
    local cells = dpmp.offsets(0.03, 0.01, r)
    E.equal(#cells, 14)
    shapes.checked(cells, "dpmp cluster")  -- integers, no EP twice, one piece (raises otherwise)
    -- inside the envelope: every EP within D/2 + one cell diagonal of the cluster's mean
    local c = { 0, 0, 0 }
    for _, e in ipairs(cells) do for a = 1, 3 do c[a] = c[a] + e[a] / #cells end end
    for _, e in ipairs(cells) do
      local d = math.sqrt((e[1] - c[1]) ^ 2 + (e[2] - c[2]) ^ 2 + (e[3] - c[3]) ^ 2)
      E.that(d <= 1.5 + math.sqrt(3), "EP outside the envelope: " .. d)
    end
  end
  local r1, r2 = rng.new(9), rng.new(9)
  local c1, c2 = dpmp.offsets(0.025, 0.01, r1), dpmp.offsets(0.025, 0.01, r2)
  for e = 1, #c1 do E.that(c1[e][1] == c2[e][1] and c1[e][2] == c2[e][2] and c1[e][3] == c2[e][3], "dpmp seeded") end
end)

scc.test("NNLS (Lawson-Hanson)", function()
  -- min (x1 - 1)^2 + (x2 + 1)^2 + (x1 + x2)^2, x >= 0: x2 = 0 (its gradient 2 + 2 x1 > 0 there), then
  -- (x1 - 1)^2 + x1^2 is least at x1 = 1/2
  local x = gradation.nnls({ { 1, 0 }, { 0, 1 }, { 1, 1 } }, { 1, -1, 0 }, 2)
  near(x[1], 0.5, 1e-12, "nnls x1")
  E.equal(x[2], 0, "nnls x2 on its bound, got " .. x[2])
  -- unconstrained optimum inside: A = I, b = (2, 3)
  local y = gradation.nnls({ { 1, 0 }, { 0, 1 } }, { 2, 3 }, 2)
  near(y[1], 2, 1e-12, "nnls y1")
  near(y[2], 3, 1e-12, "nnls y2")
end)

scc.test("the gradation fit on cases with one exact answer", function()
  -- Only CO: one EP (breadth 10 mm, 5-10 class, FM 6) and the 2 x 2 x 2 block (8 EPs, 20 mm,
  -- 10-20, FM 7), both SI 1. 800 EPs, half the volume in each class: 400 single EPs and 50 blocks;
  -- FM = 0.5 * 6 + 0.5 * 7 = 6.5.
  local toy = { shape_index = 1.0, fineness_modulus = 6.5, volume_fraction = 0.3, fractions = { 0.5, 0.5, 0 }, shapes = { "CO" } }
  local fit = gradation.fit{ aggregate = toy, l0 = 0.01, ep_total = 800, max_size = 0.02 }
  E.equal(#fit.candidates, 2)
  E.that(fit.candidates[1].eps == 1 and fit.candidates[1].count == 400, "single EPs: " .. fit.candidates[1].count)
  E.that(fit.candidates[2].eps == 8 and fit.candidates[2].count == 50, "blocks: " .. fit.candidates[2].count)
  near(fit.achieved.fineness_modulus, 6.5, 1e-12, "FM")
  near(fit.achieved.shape_index, 1.0, 1e-12, "SI")
  E.that(fit.achieved.eps == 800 and fit.achieved.ca == 450)
  -- SI of a set is the surface-weighted mean of the particles' SI: TR(2) (V 3, S 14, SI 9/14) and
  -- one EP (V 1, S 6, SI 1), one of each: (14 * 9/14 + 6 * 1) / 20 = 15/20 = 0.75
  local toy2 = { shape_index = 0.75, fineness_modulus = 6.75, volume_fraction = 0.3, fractions = { 0.25, 0.75, 0 }, shapes = { "CO", "TR" } }
  local fit2 = gradation.fit{ aggregate = toy2, l0 = 0.01, ep_total = 400, max_size = 0.02, weights = { spread = 0 } }
  local by = {}
  for _, c in ipairs(fit2.candidates) do by[c.shape .. c.eps] = c.count end
  E.that(by.CO1 == 100 and by.TR3 == 100 and (by.CO8 or 0) == 0, ("CO1 %s TR3 %s CO8 %s"):format(by.CO1, by.TR3, by.CO8))
  near(fit2.achieved.shape_index, 0.75, 1e-12, "SI of a mixed set")
  fails(function() gradation.fit{ aggregate = toy, l0 = 0.01 } end, "gradation.fit: concrete_volume: expected > 0 (m^3) or ep_total, got nil")
  fails(function() gradation.fit{ aggregate = { shape_index = 1, fineness_modulus = 6, volume_fraction = 0.3, fractions = { 0.5, 0.6, 0 } }, l0 = 0.01, ep_total = 10 } end,
        "aggregate.fractions: expected a sum of 1, got 1.1")
  fails(function() gradation.fit{ aggregate = toy, l0 = 0.01, ep_total = 10, method = "spmp" } end, "method: expected \"si_dpmp\" or \"dpmp\"")
end)
