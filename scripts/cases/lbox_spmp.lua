-- The paper's L-box with rebars, SPMP, concrete No. 1 or No. 2 (--set series=1|2, spacing=...).
-- One concrete particle kind (simplified VGM, Eqs. 4-7), wall slip (Eq. 18) and rebar restraint
-- (Eq. 17) with the Table 4 constants of concrete No. 1 or No. 2.
-- Runs until the flow stops (or t_end); prints the heights at I-IV, the flow time and the wall time.
--   sccflow scripts/cases/lbox_spmp.lua --set series=2 --set spacing=0.01
local scc = require "scc"
local lbox = require "scc.lbox"

local series = scc.param("series", 1)            -- 1: crushed stone, 2: LCA
local spacing = scc.param("spacing", 0.02)        -- m (the paper: 0.01; 0.02 runs in minutes)
local t_end = scc.param("t_end", 30)              -- s, upper bound; the run stops at rest
-- The flow has stopped when, over the last `rest_window` seconds, the front and every height at
-- I-IV move at less than rest_speed (least-squares rates; docs/lbox.md, "when the flow has stopped").
local rest_speed = scc.param("rest_speed", 1e-3)  -- m/s
local rest_window = scc.param("rest_window", 2)   -- s
local out = scc.param("output", scc.output_dir("lbox_spmp_" .. series .. ".h5"))
-- A checkpoint to continue from (sccflow ... --restart FILE), every checkpoint_every s of flow.
local checkpoint = scc.param("checkpoint", "")
local checkpoint_every = scc.param("checkpoint_every", 1.0)   -- s

-- Table 4 (VGM, slip, restraint) and Table 2 (density) of the series (lbox.paper_concrete).
local material, wall_slip, restraint = lbox.paper_concrete(series)
-- The VGM readings the paper leaves open (docs/rheology.md, "Readings"), Table 4's row keeps the
-- law's defaults: --set preyield_angle=undecayed|decayed, branch_test=shear_rate|stress,
-- cohesion=kept|dropped.
for _, k in ipairs{ "preyield_angle", "branch_test", "cohesion" } do material[k] = scc.param(k, material[k]) end

local scene, info = lbox.build(material, {
  spacing = spacing,
  wall_slip = wall_slip,
  restraint = restraint,
  scene = { dt_max = scc.param("dt_max", 2e-3), courant = scc.param("courant", 0.2), threads = scc.param("threads", 0),
            solver_tolerance = scc.param("tolerance", 1e-6), pressure_solver = scc.param("pressure_solver", "cg"),
            viscosity_solver = scc.param("viscosity_solver", "cg") },
})
print(string.format("L-box SPMP, concrete No. %d: %d particles of %.0f mm, %s", series, info.fluid,
                    spacing * 1000, tostring(scene)))

-- The probe columns of one sample share one evaluation of the heights and of the flow state.
local function per_sample(fn)
  local at, value
  return function(s)
    if s:time() ~= at then at, value = s:time(), fn(s) end
    return value
  end
end
local heights = per_sample(function(s) return lbox.heights(s, info) end)
local flow_state = per_sample(lbox.flow_state)

-- The rest rule is the engine's stop = "steady" on the probe rows (so a run continued from a
-- checkpoint stops where the run never stopped would); --set rule=still takes the yield-stress
-- rule instead (docs/scripting.md, "When has a flow stopped?"; --set still_window=,
-- still_displacement=, still_yielded=), from the gate's lift.
local rule = scc.param("rule", "steady")
if rule ~= "steady" and rule ~= "still" then error("rule: expected \"steady\" or \"still\", got \"" .. tostring(rule) .. "\"") end
local result = scene:run{
  t_end = t_end, stop = rule, steady_rate = rest_speed, steady_window = rest_window,
  steady_after = info.options.gate_time, steady_columns = "h_I,h_II,h_III,h_IV,front",
  rest_min_time = info.options.gate_time, still_window = scc.param("still_window", 1.0),
  still_displacement = scc.param("still_displacement", 0.1), still_yielded = scc.param("still_yielded", 0.01),
  output = out, every = 0.25, case_name = "lbox_spmp_" .. series,
  checkpoint = checkpoint ~= "" and { file = checkpoint, every = checkpoint_every } or nil,
  probes = { every = 0.1, csv = scc.output_dir("lbox_spmp_" .. series .. "_heights.csv"),
             columns = {
               { "h_I", function(s) return heights(s)[1] end },
               { "h_II", function(s) return heights(s)[2] end },
               { "h_III", function(s) return heights(s)[3] end },
               { "h_IV", function(s) return heights(s)[4] end },
               { "front", function(s) return s:flow_front{ axis = "x", sign = 1 } end },
               { "kinetic_energy", function(s) return s:kinetic_energy() end },
               { "yielded", function(s) return flow_state(s).yielded end },
               { "max_speed", function(s) return flow_state(s).max_speed end },
             } },
}
local h = lbox.heights(scene, info)
local mm = lbox.mm_text
if result.stop_reason == "steady" then
  print(string.format("flow stopped at t = %.2f s (front and heights below %.3g m/s over %.3g s); run ended at %.2f s",
                      result.steady_since, rest_speed, rest_window, result.time))
elseif rule == "still" then
  local w = result.still_since and string.format("last rest window from t = %.2f s: largest displacement %.3f l0, yielded share %.3f",
                                                 result.still_since, result.still_displacement, result.still_yielded)
                              or "no rest window ended"
  print(string.format("%s at t = %.2f s; %s", result.stop_reason == "still" and "flow stopped" or "flow NOT stopped",
                      result.time, w))
else
  local r = result.steady_rates or {}
  -- "--": the run ended before a full window, or no concrete has reached that probe yet
  print(string.format("flow NOT stopped by t_end = %.2f s: rates over the last %.3g s [mm/s] I %s II %s III %s IV %s front %s",
                      result.time, rest_window, mm(r[1], "%.2f"), mm(r[2], "%.2f"), mm(r[3], "%.2f"), mm(r[4], "%.2f"),
                      mm(r[5], "%.2f")))
end
print(string.format("%d steps; wall time %.1f s", result.steps, result.wall_time))
print("heights [mm]  " .. lbox.heights_text(h) .. " (--: no concrete at the probe)")
print(string.format("front %.1f mm (the furthest particle along x)", scene:flow_front{ axis = "x", sign = 1 } * 1000))
for _, z in ipairs(lbox.zones(scene, info)) do
  print(string.format("zone %s: height %.1f mm, particles upper %d lower %d", z.name, z.height * 1000, z.upper, z.lower))
end
print("run written to " .. tostring(result.output) .. " (open the .xmf beside it in ParaView)")
return { heights = h, result = result, flow_time = result.steady_since or result.still_since }
