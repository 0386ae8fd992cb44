-- The paper's L-box with rebars filled with two-phase concrete No. 1 (crushed stone): mortar
-- particles and CA particles, each CA a rigid cluster of EPs (PMS), SI/DPMP (shape library,
-- fitted counts; the default) or DPMP (spherical envelopes), placed at random by a seed
-- (lib.concrete, docs/aggregates.md). Prints the fit, runs to rest (or t_end), and prints the
-- heights I-IV, the CA fraction per zone and layer against Table 8 and Eq. 20's R_e.
--
-- Every particle takes its own material's law and density: the mortar law (Eqs. 8-9, Table 4)
-- for mortar, the CA-assembly law (Table 3) for the EPs (Table 5 densities); in the viscous step
-- the mortar law acts between mortar particles, the CA-assembly law between EPs of different CA,
-- and a mortar particle meets an EP as a no-slip surface (docs/method.md, "Two-phase pairs").
-- Wall slip with the mortar's constants (Table 4), no rebar restraint.
--   sccflow scripts/cases/lbox_sidpmp.lua [--set spacing=0.01] [--set method=dpmp] [--set seed=2]
--                                          [--set checkpoint=FILE [--set checkpoint_wall=600]]
-- Timing a variant of the engine or its options from one state: `--restart FILE --max-steps N
-- [--scene KEY=VALUE]`; the last lines give the cost and the solver iterations per step.
-- At the default spacing of 20 mm (a quick look) every CA is at least 20 mm across, so the 5-10 mm
-- fraction cannot be matched: the fit printed first says how far it lands.
local scc = require "scc"
local lbox = require "scc.lbox"
local concrete = require "scc.concrete"
local gradation = require "scc.gradation"
local seg = require "scc.segregation"
local paper = require "scc.aggregates.paper"

local spacing = scc.param("spacing", 0.02)        -- m (the paper: 0.01)
local method = scc.param("method", "si_dpmp")     -- "si_dpmp" or "dpmp"
local seed = math.tointeger(scc.param("seed", 1)) or error("seed: expected an integer")
local t_end = scc.param("t_end", 30)              -- s, upper bound; the run stops at rest
local rest_speed = scc.param("rest_speed", 1e-3)  -- m/s (docs/lbox.md, "when the flow has stopped")
local rest_window = scc.param("rest_window", 2)   -- s
local out = scc.param("output", scc.output_dir("lbox_sidpmp.h5"))
-- A checkpoint for long runs (the 10 mm runs take hours): written every `checkpoint_wall` s of
-- wall time and at the end; continue with `sccflow scripts/cases/lbox_sidpmp.lua ... --restart FILE`.
local checkpoint = scc.param("checkpoint", "")
local checkpoint_wall = scc.param("checkpoint_wall", 600)  -- s of wall time

local agg = paper.crushed_stone
local fit = gradation.fit{ aggregate = agg, l0 = spacing, concrete_volume = paper.concrete_volume, method = method }
print(string.format("L-box %s, concrete No. 1 (%s), %.0f mm particles, packing seed %d", method == "dpmp" and "DPMP" or "SI/DPMP",
                    agg.name, spacing * 1000, seed))
for _, line in ipairs(gradation.report(fit, { cells = math.floor(paper.concrete_volume / spacing ^ 3 + 0.5) })) do
  if line == "" then break end  -- the target/achieved block only
  print(line)
end

local placed
local scene, info = lbox.build(nil, {
  spacing = spacing,
  wall_slip = { tau_sy = 102, eta_s = 2.41 },  -- Table 4, mortar
  scene = { dt_max = scc.param("dt_max", 2e-3), courant = scc.param("courant", 0.2), threads = scc.param("threads", 0),
            solver_tolerance = scc.param("tolerance", 1e-6) },
  fill = function(s, region, lattice)
    s:material(scc.materials.mortar{ name = "mortar", density = paper.mortar_density })
    s:material(scc.materials.table3("crushed_stone", { name = "ca", density = agg.density }))
    placed = concrete.place(s, region, { dim = 3, spacing = spacing, formwork = lattice.formwork, exclude = lattice.exclude,
                                         bars = lattice.bars, mortar = "mortar", aggregate = "ca",
                                         fraction = agg.volume_fraction, gradation = fit, seed = seed })
    return placed.ca_eps + placed.mortar
  end,
})
print(string.format("placed: %d CA of %d EPs and %d mortar particles in %d lattice points (CA fraction %.3f); %s",
                    #placed.bodies, placed.ca_eps, placed.mortar, placed.points, placed.fraction, tostring(scene)))

do
  local m = placed.measures
  print(string.format("placed CA: SI %s, FM %.3f, fractions 5-10 / 10-20 / over 20 mm %.1f / %.1f / %.1f %%",
                      m.shape_index == m.shape_index and string.format("%.3f", m.shape_index) or "-", m.fineness_modulus,
                      100 * m.fractions[1], 100 * m.fractions[2], 100 * m.fractions[3]))
  local csv = scc.output_dir("lbox_sidpmp_bodies.csv")
  concrete.write_bodies(placed, csv)
  print("shape and size of each body (the frames' \"body\" field): " .. csv)
end

local function height(k) return function(s) return lbox.heights(s, info)[k] end end
local result = scene:run{ t_end = t_end, output = out, every = 0.25, case_name = "lbox_sidpmp",
  checkpoint = checkpoint ~= "" and { file = checkpoint, wall_every = checkpoint_wall } or nil,
  stop = "steady", steady_rate = rest_speed, steady_window = rest_window, steady_after = info.options.gate_time,
  probes = { every = 0.1, csv = scc.output_dir("lbox_sidpmp_heights.csv"), columns = {
    { "h_I", height(1) }, { "h_II", height(2) }, { "h_III", height(3) }, { "h_IV", height(4) },
    { "front", function(s) return s:flow_front{ axis = "x", sign = 1 } end } } } }
if result.stop_reason == "steady" then
  print(string.format("flow stopped at t = %.2f s; run ended at %.2f s", result.steady_since, result.time))
else
  print(string.format("flow NOT stopped: run ended at t = %.2f s (t_end or the step limit)", result.time))
end
print(string.format("%d steps; wall time %.1f s", result.steps, result.wall_time))
if result.steps > 0 then
  local per = function(x) return x / result.steps end
  -- (A restarted run's figures include the steps before the checkpoint: the totals let two runs
  -- from one checkpoint be told apart.)
  print(string.format("per step: wall %.3f s (viscosity %.3f, pressure %.3f, neighbours %.3f), iterations viscosity %.1f, pressure %.1f" ..
                      " (totals: wall %.2f s, %d and %d iterations)",
                      per(result.wall_time), per(result.t_viscosity), per(result.t_pressure), per(result.t_neighbours),
                      per(result.viscosity_iterations), per(result.pressure_iterations), result.wall_time,
                      result.viscosity_iterations, result.pressure_iterations))
end
local h = lbox.heights(scene, info)
print("heights [mm]  " .. lbox.heights_text(h))
local zones = seg.zones(seg.particles(scene, 3), seg.lbox_zones(info), { spacing = spacing })
local sim, empty = {}, nil
print("CA volume fraction [%]   total (Table 8)   upper (Table 8)   lower (Table 8)")
for k, z in ipairs(zones) do
  local pct = function(v) return v == v and string.format("%5.1f", 100 * v) or "    -" end
  print(string.format("zone %s                  %s (%4.1f)      %s (%4.1f)      %s (%4.1f)", z.name, pct(z.total), paper.table8.total[k],
                      pct(z.upper), paper.table8.upper[k], pct(z.lower), paper.table8.lower[k]))
  sim[k] = 100 * z.total
  if z.total ~= z.total then empty = empty or z.name end
end
local re
if empty then
  print("R_e (Eq. 20): not evaluated, zone " .. empty .. " holds no concrete (the flow has not got there)")
else
  re = seg.deviation(sim, paper.table8.total)
  print(string.format("R_e (Eq. 20) against Table 8: %.2f %% (paper, Table 9: %.1f %%)", re, paper.table9[1][method]))
end
print("run written to " .. tostring(result.output))
return { fit = fit, placed = placed, zones = zones, deviation = re, result = result }
