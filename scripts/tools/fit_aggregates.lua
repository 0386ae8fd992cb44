-- Prints the shape library's metrics and the fit of numerical CA counts (reference paper section
-- 2.2 a-f) for both concretes of the paper, SI/DPMP and DPMP, beside the paper's Tables 5 and 6.
--   sccflow scripts/tools/fit_aggregates.lua --quiet [--set spacing=0.005] [--set shapes_only=1]
--     [--set weight_fractions=1] [--set weight_fm=1] [--set weight_si=1]
-- (or: LUA_CPATH="build/?.so;;" LUA_PATH="scripts/?.lua;;" lua5.4 scripts/tools/fit_aggregates.lua)
local scc = require "scc"
local shapes = require "aggregates.shapes"
local paper = require "aggregates.paper"
local gradation = require "lib.gradation"

local l0 = scc.param("spacing", 0.010)           -- m, EP size (the paper: 10 mm)
local max_size = scc.param("max_size", 0.040)    -- m, largest nominal breadth tried
local shapes_only = scc.param("shapes_only", 0) == 1
-- weights of the fit's objective (lib/gradation.lua; defaults 1, 1, 1; the EP total 100)
local weights = { fractions = scc.param("weight_fractions", 1), fineness_modulus = scc.param("weight_fm", 1),
                  shape_index = scc.param("weight_si", 1) }

local function out(fmt, ...) print(string.format(fmt, ...)) end

out("Shape library (scripts/aggregates/shapes.lua) on l0 = %g mm: union of EP cubes, short axis = breadth", l0 * 1000)
out("%-5s %4s %5s %10s %10s %8s %8s %8s %6s  %s", "shape", "n", "EPs", "V [cm3]", "S [cm2]", "L [mm]", "d [mm]", "t [mm]", "SI", "class")
local n_max = math.floor(max_size / l0 + 1e-9)
for _, name in ipairs(shapes:names()) do
  for n = 1, n_max do
    local cells = shapes:offsets(name, n * l0, l0)
    if cells then
      local m = scc.geometry.aggregate_metrics(cells, l0)
      out("%-5s %4d %5d %10.3f %10.3f %8.1f %8.1f %8.1f %6.3f  %s", name, n, m.particles, m.volume * 1e6, m.surface * 1e4,
          m.length * 1000, m.breadth * 1000, m.thickness * 1000, m.shape_index, gradation.classes[gradation.class_of(m.breadth)].name)
    end
  end
end
if shapes_only then return end

local cells = math.floor(paper.concrete_volume / l0 ^ 3 + 0.5)
for series, agg in ipairs({ paper.crushed_stone, paper.lca }) do
  for _, method in ipairs({ "si_dpmp", "dpmp" }) do
    local fit = gradation.fit{ aggregate = agg, l0 = l0, concrete_volume = paper.concrete_volume, method = method,
                               max_size = max_size, weights = weights }
    print("")
    out("== Concrete No. %d, %s: %s; %s, l0 = %g mm, %g L = %d cells", series, agg.name, method == "si_dpmp" and "SI/DPMP" or "DPMP",
        method == "si_dpmp" and ("shapes " .. table.concat(agg.shapes, " ")) or "spherical envelopes",
        l0 * 1000, paper.concrete_volume * 1000, cells)
    local p5 = paper.table5[series][method]
    local ref = l0 == 0.010 and { ca = p5.ca, eps = p5.eps, mortar = p5.mortar, shapes = method == "si_dpmp" and paper.table6[series] or nil } or nil
    for _, line in ipairs(gradation.report(fit, { cells = cells, paper = ref, names = method == "si_dpmp" and shapes:names() or nil })) do
      print(line)
    end
    out("objective J = %.3g (weights: volume %g, SI %g, FM %g, fractions %g, spread %g)", fit.objective, fit.weights.volume,
        fit.weights.shape_index, fit.weights.fineness_modulus, fit.weights.fractions, fit.weights.spread)
  end
end
