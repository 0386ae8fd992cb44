-- The paper's L-box as a staged script: the concrete stands `rest` s (the paper's 60 s) in the
-- vertical room with the gate shut, then the gate is lifted (or, with --set gate=remove, taken away
-- at once) and the concrete flows until it stops. One HDF5 sequence holds both stages ("rest",
-- "flow"). SPMP, concrete No. 1 or No. 2 (Table 4: VGM, wall slip, rebar restraint).
--   sccflow scripts/cases/lbox_staged.lua --threads 1                       (2D, 20 mm, 60 s rest)
--   sccflow scripts/cases/lbox_staged.lua --set dim=3 --set spacing=0.025  (3D; about 30 min of rest)
-- The rest changes what the model carries over into the flow: the settled pressure (the normal
-- stress of the laws) and the shear strain of Eq. 17. The laws here have no structural build-up
-- (thixotropy), which is what the paper blames for its zone A error; docs/casting.md says more.
local scc = require "scc"
local lbox = require "scc.lbox"

local series = scc.param("series", 1)
local dim = scc.param("dim", 2)
local spacing = scc.param("spacing", 0.02)
local rest = scc.param("rest", 60)              -- s, the concrete stands before the gate opens
local gate = scc.param("gate", "lift")          -- "lift": as the paper (0.2 m in 2.5 s); "remove": taken away at once
local t_flow = scc.param("t_flow", 30)          -- s after the gate opens, upper bound; stops at rest
local out = scc.param("output", scc.output_dir("lbox_staged_" .. series .. ".h5"))
if gate ~= "lift" and gate ~= "remove" then error("gate: expected \"lift\" or \"remove\", got " .. tostring(gate)) end

-- Table 4 (VGM, slip, restraint) and Table 2 (density) of the series (lbox.paper_concrete).
local material, wall_slip, restraint = lbox.paper_concrete(series)

local scene, info = lbox.build(material, {
  dim = dim, spacing = spacing,
  wall_slip = wall_slip,
  restraint = restraint,
  -- "remove": the gate never moves; it is taken out between the stages
  gate_start = gate == "lift" and rest or 1e30,
  scene = { dt_max = scc.param("dt_max", 2e-3), threads = scc.param("threads", 0) },
})
print(string.format("L-box, staged: %dD, concrete No. %d, %d particles of %.0f mm; %g s rest, then the gate is %s",
                    dim, series, info.fluid, spacing * 1000, rest, gate == "lift" and "lifted" or "taken away"))

local function heights_columns()
  local cols = {}
  for k, name in ipairs({ "h_I", "h_II", "h_III", "h_IV" }) do
    cols[#cols + 1] = { name, function(s) return lbox.heights(s, info)[k] end }
  end
  cols[#cols + 1] = { "front", function(s) return s:flow_front{ axis = "x", sign = 1 } end }
  return cols
end
local probes = { every = 0.1, csv = scc.output_dir("lbox_staged_" .. series .. "_heights.csv"), columns = heights_columns() }

-- Stage 1: the concrete stands in the vertical room.
local r1 = scene:run{ t_end = rest, output = out, every = 1.0, stage = "rest", case_name = "lbox_staged_" .. series,
                      probes = probes }
local top = scene:surface_height(dim == 3 and { x = 0.05, y = 0.1 } or { x = 0.05 })
print(string.format("rest: %d steps to t = %.2f s; the concrete stands %.1f mm high in the vertical room", r1.steps,
                    r1.time, top * 1000))

-- Stage 2: the gate opens; the flow runs until the heights and the front stop.
if gate == "remove" then
  local resting = scene:remove_wall("gate", { release = true })
  print(string.format("gate taken away: %d particles rested on it", resting))
end
local r2 = scene:run{ t_end = r1.time + t_flow, output = out, every = 0.25, stage = "flow", append = true,
                      stop = "steady", steady_rate = 1e-3, steady_window = 2, steady_after = r1.time + 2.5,
                      steady_columns = "h_I,h_II,h_III,h_IV,front", probes = probes }
local h = lbox.heights(scene, info)
print(string.format("flow: %d steps, stopped (%s) at t = %.2f s, %.2f s after the gate opened", r2.steps, r2.stop_reason,
                    r2.time, r2.time - r1.time))
print("heights [mm]  " .. lbox.heights_text(h))
for _, z in ipairs(lbox.zones(scene, info)) do
  print(string.format("zone %s: height %.1f mm, particles upper %d lower %d", z.name, z.height * 1000, z.upper, z.lower))
end
print("sequence written to " .. tostring(r2.output) .. " (stages rest, flow; open the .xmf in ParaView)")
return { rest = r1, flow = r2, heights = h }
