-- Two layers cast one after the other with a pause between them: a hose that moves to and fro
-- along a form pours the first layer, the concrete stands `pause` s, then the same hose pours the
-- second layer (another material name of the same concrete, so the layers can be told apart in the
-- output). Three stages in one HDF5 sequence: "layer 1", "pause", "layer 2".
--   sccflow scripts/cases/two_layers.lua --threads 1                  (2D, 10 mm, about a minute)
--   sccflow scripts/cases/two_layers.lua --set dim=3 --set spacing=0.02
-- Prints each layer's volume and mean level, and how much of the second layer went below the
-- first one's top (mixing at the interface).
local scc = require "scc"
local casting = require "scc.casting"
local lbox = require "scc.lbox"  -- for lbox.paper_concrete
local g = scc.geometry

local dim = scc.param("dim", 2)
local l0 = scc.param("spacing", 0.01)            -- m
local length = scc.param("length", 0.6)          -- m, form length (x)
local thickness = scc.param("thickness", 0.2)    -- m, form thickness (y, 3D)
local height = scc.param("height", 0.4)          -- m, form height
local layer = scc.param("layer", 0.12)           -- m, thickness of each layer
local rate = scc.param("rate", 30)               -- L/s (in 2D per metre of form thickness)
local hose_speed = scc.param("hose_speed", 0.2)  -- m/s, along the form
local pause = scc.param("pause", 10)             -- s between the layers
local settle = scc.param("settle", 2)            -- s after the second layer
local out = scc.param("output", scc.output_dir("two_layers.h5"))

local up = dim == 3 and 3 or 2
local scene = scc.scene{ dim = dim, spacing = l0, dt_max = scc.param("dt_max", 2e-3), threads = scc.param("threads", 0) }
local form = dim == 3 and g.open_box{ min = { 0, 0, 0 }, max = { length, thickness, height } }
                       or g.open_box{ min = { 0, 0 }, max = { length, height } }
local concrete, wall_slip = lbox.paper_concrete(1)  -- Table 4 (VGM, wall slip), Table 2 (density)
scene:walls(form, { name = "form", slip = wall_slip })
concrete.name = "layer_1"
scene:material(concrete)
concrete.name = "layer_2"
scene:material(concrete)

-- The hose: 0.1 m above the form, moving between 0.1 m from either end at hose_speed.
local x0, x1 = 0.1, length - 0.1
local function hose_x(t)
  local span = x1 - x0
  local s = (hose_speed * t) % (2 * span)
  return s < span and x0 + s or x1 - (s - span)
end
local z_hose = height + 0.1
local cross = dim == 3 and length * thickness or length            -- m^2 (3D) or m (2D)
local layer_volume = cross * layer                                   -- m^3 (or m^2)
local q = rate * 1e-3                                                 -- m^3/s (or m^2/s)
local t_pour = layer_volume / q
local hose = scene:inlet{ name = "hose", material = "layer_1", rate = rate, unit = "L/s", radius = 0.03, stop = t_pour,
                          position = function(t)
                            if dim == 3 then return hose_x(t), thickness / 2, z_hose end
                            return hose_x(t), z_hose
                          end }
print(string.format("two layers: %dD form %.2f m long, %.2f m high; each layer %.3f m%s in %.1f s at %g L/s; pause %g s",
                    dim, length, height, layer_volume, dim == 3 and "^3" or "^2", t_pour, rate, pause))

local points = {}
for k = 1, 5 do points[k] = { x = length * (k - 0.5) / 5, y = dim == 3 and thickness / 2 or nil, name = tostring(k) } end
local probes = { every = 0.1, csv = scc.output_dir("two_layers_probes.csv"),
                 columns = casting.columns(casting.volumes(), casting.levels(points)) }
local common = { output = out, every = 0.25, probes = probes, case_name = "two_layers" }
local function run(t_end, stage, append)
  local d = { t_end = t_end, stage = stage, append = append }
  for k, v in pairs(common) do d[k] = v end
  return scene:run(d)
end

-- Stage 1: the first layer, poured until its volume is in (the hose stops at t_pour), and 1 s more.
local r1 = run(t_pour + 1.0, "layer 1", false)
local function level()  -- mean of the five fill levels
  local sum, n = 0, 0
  for _, p in ipairs(points) do
    local h = scene:fill_level{ x = p.x, y = p.y }
    if h == h then sum, n = sum + h, n + 1 end
  end
  return n > 0 and sum / n or 0 / 0
end
local top1 = level()
print(string.format("layer 1: %.4f poured by t = %.2f s; level %.1f mm (%d steps)", scene:casting().poured, r1.time,
                    top1 * 1000, r1.steps))

-- Stage 2: the pause.
local r2 = run(r1.time + pause, "pause", true)
local top1_rest = level()
print(string.format("pause: %.1f s, level %.1f mm at its end", r2.time - r1.time, top1_rest * 1000))

-- Stage 3: the second layer, the same hose with the second material, then the concrete settles.
local t2 = r2.time
scene:set_inlet(hose, { material = "layer_2", start = t2, stop = t2 + t_pour })
local r3 = run(t2 + t_pour + settle, "layer 2", true)
local c = scene:casting()
local layer_of = scene:field("material", "fluid")
local pos = scene:field("position", "fluid", { flat = true })
local count, mean, below = { 0, 0 }, { 0, 0 }, 0
for i, m in ipairs(layer_of) do
  local z = pos[dim * (i - 1) + up]
  count[m + 1] = count[m + 1] + 1
  mean[m + 1] = mean[m + 1] + z
  if m == 1 and z < top1_rest - l0 then below = below + 1 end
end
local cell = l0 ^ dim
for k = 1, 2 do
  print(string.format("layer %d: %.4f in place, mean level %.1f mm", k, count[k] * cell,
                      count[k] > 0 and mean[k] / count[k] * 1000 or 0 / 0))
end
print(string.format("final level %.1f mm; %d particles of layer 2 (%.1f %%) lie more than l0 below the first layer's top",
                    level() * 1000, below, count[2] > 0 and 100 * below / count[2] or 0))
print(string.format("poured %.4f, in place %.4f, drained %.4f; steps %d + %d + %d", c.poured, c.in_place, c.drained,
                    r1.steps, r2.steps, r3.steps))
print("sequence written to " .. tostring(r3.output) .. " (stages: layer 1, pause, layer 2)")
return { layer_1 = r1, pause = r2, layer_2 = r3, below = below }
