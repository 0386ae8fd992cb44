-- Slump-flow test of the paper's concretes (cone lifted from a steel plate; SF, t500, slump).
-- The JIS A 1150 / EN 12350-8 cone (300 mm high, 200 mm base, 100 mm top), SPMP with the
-- simplified VGM (Table 4) on a steel base plate with wall slip (Eq. 18). The cone is lifted at
-- `lift_speed`; the script prints the slump flow (mean spread diameter), t500 (time to a 500 mm
-- spread) and the slump, and writes the run for ParaView.
-- The paper withholds its measured SL, SF and t500 (Table 2) as an independent check.
--   sccflow scripts/cases/slump_flow.lua --set series=2 --set spacing=0.01 [--set rule=still]
local scc = require "scc"
local lbox = require "scc.lbox"  -- for lbox.paper_concrete
local slump = require "scc.slump"

local series = scc.param("series", 1)
local spacing = scc.param("spacing", 0.02)        -- m
local t_end = scc.param("t_end", 20)              -- s
local lift = scc.param("lift_speed", 0.1)         -- m/s, cone lifted 0.3 m in 3 s
local plate = scc.param("plate", 0.8)             -- m, square base plate
local rim = scc.param("rim", 0.05)                -- m, height of the plate's rim walls
local h_cone = slump.h_cone                        -- m

-- Table 4 (VGM, wall slip) and Table 2 (density) of the series; the plate and the cone take the
-- wall slip (Eq. 18).
local material, slip = lbox.paper_concrete(series)
-- The VGM readings the paper leaves open (docs/rheology.md, "Readings"), Table 4's row keeps the
-- law's defaults: --set preyield_angle=undecayed|decayed, branch_test=shear_rate|stress,
-- cohesion=kept|dropped.
for _, k in ipairs{ "preyield_angle", "branch_test", "cohesion" } do material[k] = scc.param(k, material[k]) end

local scene, info = slump.build{ spacing = spacing, slip = slip, dt_max = scc.param("dt_max", 2e-3), lift_speed = lift,
                                 plate = plate, rim = rim }
local c = info.c
local mat = scene:material(material)
local n = scene:fill(info.inner, mat, { formwork = info.cone })
print(string.format("slump flow, concrete No. %d: %d particles of %.0f mm (cone %.2f L)", series, n, spacing * 1000,
                    slump.volume * 1000))
local spread = slump.spread
local t500
-- The rest rule: "rest" (the mean kinetic energy per unit mass below rest_energy) or "still" (the
-- yield-stress rule of docs/scripting.md: --set still_window=, still_displacement=, still_yielded=)
local rule = scc.param("rule", "rest")
if rule ~= "rest" and rule ~= "still" then error("rule: expected \"rest\" or \"still\", got \"" .. tostring(rule) .. "\"") end
local result = scene:run{
  t_end = t_end, stop = rule, rest_energy = scc.param("rest_energy", 2e-6), rest_min_time = h_cone / lift + 0.5,
  still_window = scc.param("still_window", 1.0), still_displacement = scc.param("still_displacement", 0.1),
  still_yielded = scc.param("still_yielded", 0.01),
  output = scc.output_dir("slump_flow_" .. series .. ".h5"), every = 0.25, case_name = "slump_flow_" .. series,
  on_step = function(info)
    if not t500 and spread(scene) >= 0.5 then t500 = info.time end
    return true
  end,
  probes = { every = 0.1, csv = scc.output_dir("slump_flow_" .. series .. ".csv"), columns = {
    { "spread", spread },
    { "height", function(s) return s:surface_height{ x = c, y = c, radius = 1.5 * spacing } end },
    { "kinetic_energy", function(s) return s:kinetic_energy() end } } },
}
local sf = spread(scene)
local h = scene:surface_height{ x = c, y = c, radius = 1.5 * spacing }
print(string.format("stopped (%s) at t = %.2f s after %d steps; wall time %.1f s", result.stop_reason, result.time,
                    result.steps, result.wall_time))
if result.still_since then
  print(string.format("last rest window from t = %.2f s: largest displacement %.3f l0, yielded share %.4f",
                      result.still_since, result.still_displacement, result.still_yielded))
end
print(string.format("slump flow SF = %.0f mm, t500 = %s, slump SL = %.1f cm (centre height %.0f mm)", sf * 1000,
                    t500 and string.format("%.2f s (from the start of the lift)", t500) or "not reached",
                    (h_cone - (h == h and h or 0)) * 100, (h == h and h or 0) * 1000))
return { spread = sf, t500 = t500, result = result }
