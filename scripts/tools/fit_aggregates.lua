-- Prints the shape library's metrics and the fit of numerical CA counts (reference paper section
-- 2.2 a-f) for both concretes of the paper, SI/DPMP and DPMP, beside the paper's Tables 5 and 6.
--   sccflow scripts/tools/fit_aggregates.lua --quiet [--set spacing=0.005] [--set shapes_only=1]
--     [--set weight_fractions=1] [--set weight_fm=1] [--set weight_si=1]
-- (or: LUA_CPATH="build/?.so;;" LUA_PATH="scripts/?.lua;;" lua5.4 scripts/tools/fit_aggregates.lua)
local scc = require "scc"
local shapes = require "scc.aggregates.shapes"
local paper = require "scc.aggregates.paper"
local gradation = require "scc.gradation"

local l0 = scc.param("spacing", 0.010)           -- m, EP size (the paper: 10 mm)
local max_size = scc.param("max_size", 0.040)    -- m, largest nominal breadth tried
local shapes_only = scc.param("shapes_only", 0) == 1
-- weights of the fit's objective (scc/gradation.lua; defaults 1, 1, 1; the EP total 100)
local weights = { fractions = scc.param("weight_fractions", 1), fineness_modulus = scc.param("weight_fm", 1),
                  shape_index = scc.param("weight_si", 1) }

local function out(fmt, ...) print(string.format(fmt, ...)) end

out("Shape library (scripts/scc/aggregates/shapes.lua) on l0 = %g mm: union of EP cubes, short axis = breadth", l0 * 1000)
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

-- DPMP clusters as generated: SI and the size classes by their measured short axis (not the
-- nominal envelope D the fit used). Clusters equal up to a lattice rotation share one measurement.
local dpmp = require "scc.aggregates.dpmp"
local rng = require "scc.rng"
local function canonical(cells)
  local best
  local perms = { { 1, 2, 3 }, { 2, 3, 1 }, { 3, 1, 2 }, { 1, 3, 2 }, { 3, 2, 1 }, { 2, 1, 3 } }
  for _, p in ipairs(perms) do
    for sx = -1, 1, 2 do for sy = -1, 1, 2 do for sz = -1, 1, 2 do
      local t, lo = {}, { math.huge, math.huge, math.huge }
      for e, c in ipairs(cells) do
        t[e] = { sx * c[p[1]], sy * c[p[2]], sz * c[p[3]] }
        for a = 1, 3 do lo[a] = math.min(lo[a], t[e][a]) end
      end
      local keys = {}
      for e, c in ipairs(t) do keys[e] = (c[1] - lo[1]) .. "," .. (c[2] - lo[2]) .. "," .. (c[3] - lo[3]) end
      table.sort(keys)
      local k = table.concat(keys, ";")
      if not best or k < best then best = k end
    end end end
  end
  return best
end
local function measure_dpmp(fit, seed)
  local r, cache, raw = rng.new(seed), {}, {}
  local S, W, V, cls = 0, 0, 0, { 0, 0, 0 }
  for _, c in ipairs(fit.candidates) do
    for _ = 1, c.count do
      local cells = dpmp.offsets(c.size, l0, r)
      local keys = {}
      for e, q in ipairs(cells) do keys[e] = q[1] .. "," .. q[2] .. "," .. q[3] end
      table.sort(keys)
      local rk = table.concat(keys, ";")
      local m = raw[rk]
      if not m then
        local key = canonical(cells)
        m = cache[key]
        if not m then m = scc.geometry.aggregate_metrics(cells, l0); cache[key] = m end
        raw[rk] = m
      end
      S, W, V = S + m.surface, W + 6 * m.volume / m.breadth, V + m.volume
      local k = gradation.class_of(m.breadth)
      cls[k] = cls[k] + m.volume
    end
  end
  return W / S, { cls[1] / V, cls[2] / V, cls[3] / V }
end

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
    if method == "dpmp" then
      local si, f = measure_dpmp(fit, 1)
      out("DPMP clusters as generated (seed 1), by their measured short axis: SI %.3f; 5-10 / 10-20 / over 20 mm %.1f / %.1f / %.1f %%",
          si, 100 * f[1], 100 * f[2], 100 * f[3])
    end
    out("objective J = %.3g (weights: volume %g, SI %g, FM %g, fractions %g, spread %g)", fit.objective, fit.weights.volume,
        fit.weights.shape_index, fit.weights.fineness_modulus, fit.weights.fractions, fit.weights.spread)
  end
end
