-- Slump flow of the paper's two-phase concretes (section 3.2): mortar particles and CA particles,
-- each CA a rigid cluster of EPs, SI/DPMP (shape library, fitted counts; the default) or DPMP
-- (spherical envelopes), placed at random in the cone by a seed (lib.concrete,
-- docs/aggregates.md); the cone of scripts/scc/slump.lua lifted from the steel plate. Prints the
-- fit, SF, t500 and the slump as scripts/cases/slump_flow.lua does, and where the CA went: their
-- volume fraction in the centre (within 100 mm of the axis) and outside it, and in the upper and
-- lower half of the local depth. The paper (section 3.2): in concrete No. 1 (crushed stone) the CA
-- stay in the centre; in No. 2 the light CA (expanded clay, 1680 kg/m^3 against the mortar's
-- 2150) float to the surface.
--
-- Every particle takes its own material's law and density as in scripts/cases/lbox_sidpmp.lua:
-- the mortar law (Eqs. 8-9, Table 4), the CA-assembly law of the series' aggregate (Table 3),
-- wall slip with the mortar's constants (Table 4).
--   sccflow scripts/cases/slump_sidpmp.lua [--set series=2] [--set method=dpmp] [--set seed=2]
--        [--set spacing=0.01 (the paper's; default)] [--set t_end=20]
local scc = require "scc"
local slump = require "scc.slump"
local concrete = require "scc.concrete"
local gradation = require "scc.gradation"
local seg = require "scc.segregation"
local paper = require "scc.aggregates.paper"

local series = math.tointeger(scc.param("series", 1))
if series ~= 1 and series ~= 2 then error("series: expected 1 (crushed stone) or 2 (LCA), got " .. tostring(scc.param("series", 1))) end
local spacing = scc.param("spacing", 0.01)        -- m (the paper's EPs)
local method = scc.param("method", "si_dpmp")     -- "si_dpmp" or "dpmp"
local seed = math.tointeger(scc.param("seed", 1)) or error("seed: expected an integer")
local t_end = scc.param("t_end", 20)              -- s
local rest_energy = scc.param("rest_energy", 2e-6)  -- J/kg, as slump_flow.lua's "rest" rule
local agg = series == 1 and paper.crushed_stone or paper.lca

local fit = gradation.fit{ aggregate = agg, l0 = spacing, concrete_volume = slump.volume, method = method }
print(string.format("slump flow %s, concrete No. %d (%s), %.0f mm particles, packing seed %d",
                    method == "dpmp" and "DPMP" or "SI/DPMP", series, agg.name, spacing * 1000, seed))
for _, line in ipairs(gradation.report(fit, { cells = math.floor(slump.volume / spacing ^ 3 + 0.5) })) do
  if line == "" then break end  -- the target/achieved block only
  print(line)
end

local scene, info = slump.build{ spacing = spacing, slip = { tau_sy = 102, eta_s = 2.41 },  -- Table 4, mortar
                                 dt_max = scc.param("dt_max", 2e-3), threads = scc.param("threads", 0) }
scene:material(scc.materials.mortar{ name = "mortar", density = paper.mortar_density })
scene:material(scc.materials.table3(series == 1 and "crushed_stone" or "lca", { name = "ca", density = agg.density }))
local placed = concrete.place(scene, info.inner, { dim = 3, spacing = spacing, formwork = info.cone, mortar = "mortar",
                                                   aggregate = "ca", fraction = agg.volume_fraction, gradation = fit,
                                                   seed = seed })
print(string.format("placed: %d CA of %d EPs and %d mortar particles (CA fraction %.3f); %s", #placed.bodies,
                    placed.ca_eps, placed.mortar, placed.fraction, tostring(scene)))

-- Where the CA are: the fraction within r_centre of the axis and outside, and by layer.
local r_centre = 0.1  -- m, the cone's base radius
local function where(s)
  local set = seg.particles(s, 3)
  local n_in, c_in, n_out, c_out = 0, 0, 0, 0
  for i = 1, #set.ca do
    local x, y = set.position[3 * i - 2] - info.c, set.position[3 * i - 1] - info.c
    if x * x + y * y <= r_centre * r_centre then
      n_in, c_in = n_in + 1, c_in + (set.ca[i] and 1 or 0)
    else
      n_out, c_out = n_out + 1, c_out + (set.ca[i] and 1 or 0)
    end
  end
  local layers = seg.zones(set, { { name = "all", min = { -1, -1, 0 }, max = { 2, 2, 1 } } }, { spacing = spacing })[1]
  return { centre = n_in > 0 and c_in / n_in or 0 / 0, outside = n_out > 0 and c_out / n_out or 0 / 0,
           n_centre = n_in, n_outside = n_out, upper = layers.upper, lower = layers.lower }
end

local t500
local result = scene:run{
  t_end = t_end, stop = "rest", rest_energy = rest_energy, rest_min_time = info.lift_time + 0.5,
  output = scc.output_dir("slump_sidpmp_" .. series .. ".h5"), every = 0.25, case_name = "slump_sidpmp_" .. series,
  on_step = function(step)
    if not t500 and slump.spread(scene) >= 0.5 then t500 = step.time end
    return true
  end,
  probes = { every = 0.1, csv = scc.output_dir("slump_sidpmp_" .. series .. ".csv"), columns = {
    { "spread", slump.spread },
    { "height", function(s) return slump.height(s, info) end },
    { "kinetic_energy", function(s) return s:kinetic_energy() end } } },
}
local sf, h = slump.spread(scene), slump.height(scene, info)
print(string.format("stopped (%s) at t = %.2f s after %d steps; wall time %.1f s", result.stop_reason, result.time,
                    result.steps, result.wall_time))
print(string.format("slump flow SF = %.0f mm, t500 = %s, slump SL = %.1f cm (centre height %.0f mm)", sf * 1000,
                    t500 and string.format("%.2f s (from the start of the lift)", t500) or "not reached",
                    (slump.h_cone - (h == h and h or 0)) * 100, (h == h and h or 0) * 1000))
local w = where(scene)
print(string.format("CA volume fraction [%%]: placed %.1f; within %.0f mm of the axis %.1f (%d particles), outside %.1f (%d)",
                    100 * placed.fraction, r_centre * 1000, 100 * w.centre, w.n_centre, 100 * w.outside, w.n_outside))
print(string.format("CA volume fraction [%%] by layer (upper / lower half of the local depth): %.1f / %.1f", 100 * w.upper,
                    100 * w.lower))
print("run written to " .. tostring(result.output))
return { spread = sf, t500 = t500, where = w, placed = placed, result = result }
