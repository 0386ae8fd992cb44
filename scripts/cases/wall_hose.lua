-- A reinforced wall cast from a moving hose: a form 1.0 m long, 0.2 m thick and 0.6 m high with a
-- rebar cage (vertical bars on both faces, horizontal bars inside them, 30 mm cover), filled from
-- the top by a hose that moves along the wall at `hose_speed` and pours `rate` until the form's
-- volume is in, then the concrete settles. SPMP, concrete No. 1 (Table 4: VGM, wall slip, rebar
-- restraint). Two stages in one HDF5 sequence: "filling", "settling".
--   sccflow scripts/cases/wall_hose.lua --threads 1   (25 mm particles: about 25-30 min of wall time,
--                                                     results in docs/casting.md)
--   sccflow scripts/cases/wall_hose.lua --set spacing=0.0125 --set rate=10
-- Prints the filling time (when the form's volume had been poured, and when 99 % of the form's
-- lattice points held concrete), the fill level along the wall over time and the unfilled volume at the end.
local scc = require "scc"
local casting = require "scc.casting"
local lbox = require "scc.lbox"  -- for lbox.paper_concrete
local g = scc.geometry

local l0 = scc.param("spacing", 0.025)          -- m
local rate = scc.param("rate", 8)               -- L/s (a pump gives 3-8 L/s)
local hose_speed = scc.param("hose_speed", 0.25)  -- m/s along the wall
-- m/s, exit speed: faster than plug flow (0.8 m/s here), so that the poured layers leave the exit
-- apart; at plug speed the stiff pre-yield concrete hangs from the exit as one rod and blocks it
local exit_speed = scc.param("exit_speed", 2.0)
local settle = scc.param("settle", 2)           -- s after the hose stops
-- m: the hose end is kept `lift` above the mean level of the concrete in place (its volume over
-- the form's, times H), and at least 0.1 m above the form, as a hose is raised while the form fills:
-- with the end fixed 0.1 m above the form (`--set lift=0`) the stiff concrete stood in a column up
-- to the exit from t = 9.8 s and the last 30 L came at 3.6 L/s (docs/casting.md)
local lift = scc.param("lift", 0.35)
local bar_d = scc.param("bar_diameter", 0.012)  -- m
local cover = scc.param("cover", 0.030)         -- m, form face to bar surface
local bar_step = scc.param("bar_spacing", 0.2)  -- m, between bars of a face (both directions)
local out = scc.param("output", scc.output_dir("wall_hose.h5"))
local L, T, H = 1.0, 0.2, 0.6                   -- m: length (x), thickness (y), height (z)

local scene = scc.scene{ dim = 3, spacing = l0, dt_max = scc.param("dt_max", 2e-3), threads = scc.param("threads", 0) }
local form = g.open_box{ min = { 0, 0, 0 }, max = { L, T, H } }
-- concrete No. 1: Table 4 (VGM, wall slip, rebar restraint), Table 2 (density)
local concrete, wall_slip, restraint = lbox.paper_concrete(1)
scene:walls(form, { name = "form", slip = wall_slip })

-- The cage: vertical bars on both faces (centres cover + d/2 from the faces), horizontal bars along
-- x just inside them (cover + 3 d/2), from bar_step / 2 up.
local r = bar_d / 2
local bars = {}
local yv = { cover + r, T - cover - r }
local yh = { cover + 3 * r, T - cover - 3 * r }
local x = bar_step / 2
while x < L do
  for _, y in ipairs(yv) do bars[#bars + 1] = g.bar{ a = { x, y, cover }, b = { x, y, H - cover }, radius = r } end
  x = x + bar_step
end
local z = bar_step / 2
while z < H - cover do
  for _, y in ipairs(yh) do bars[#bars + 1] = g.bar{ a = { cover, y, z }, b = { L - cover, y, z }, radius = r } end
  z = z + bar_step
end
-- The bars slip as the form does (steel, Table 4's wall slip): at 25 mm a bar is a line of
-- particles whose no-slip coupling reaches 2-3 l0, and with the pre-yield viscosity it held the
-- stream falling 1.6 l0 from the top bars until the concrete stood up to the exit (docs/casting.md).
local bar_slip = scc.param("bar_slip", "form")   -- "form" or "none" (no-slip bars)
scene:rebars(bars, { name = "cage", slip = bar_slip == "form" and wall_slip or nil, restraint = restraint })
concrete.name = "concrete"
scene:material(concrete)

-- The form's volume to pour: its lattice points less those in the bars.
local region = g.box{ min = { 0, 0, 0 }, max = { L, T, H } }
local whole = casting.region(scene, region, { formwork = form, bars = bars, name = "form" })
local q = rate * 1e-3
local t_fill = whole.volume / q
-- The hose end 0.1 m above the form (or `lift` above the concrete), across the middle of its thickness, moving to and fro
-- between 0.1 m from either end; a 0.1 m x 0.05 m exit (8 lattice points at 25 mm) pouring
-- straight down between the bars: the top horizontal bars' axes are 0.104 m apart, and the
-- exit's two rows of particles pass them 1.6 l0 from their axes (a row more would land on them).
local x0, x1 = 0.1, L - 0.1
local function hose_x(t)
  local span = x1 - x0
  local s = (hose_speed * t) % (2 * span)
  return s < span and x0 + s or x1 - (s - span)
end
scene:inlet{ name = "hose", material = "concrete", shape = "rectangle", width = 0.1, depth = scc.param("hose_depth", 0.05),
             direction = { 0, 0, -1 }, rate = rate, unit = "L/s", speed = exit_speed,
             position = function(t)
               local z = H + 0.1
               if lift > 0 then z = math.max(z, scene:casting().in_place / whole.volume * H + lift) end
               return hose_x(t), T / 2, z
             end }
print(string.format("wall %.1f x %.1f x %.1f m, %d bars of %.0f mm (cover %.0f mm); %.0f mm particles; %.1f L to pour at %g L/s: %.1f s",
                    L, T, H, #bars, bar_d * 1000, cover * 1000, l0 * 1000, whole.volume * 1000, rate, t_fill))

local points = {}
for k = 1, 5 do points[k] = { x = L * (k - 0.5) / 5, y = T / 2, name = string.format("x%.1f", L * (k - 0.5) / 5) } end
local probes = { every = 0.25, csv = scc.output_dir("wall_hose_probes.csv"),
                 columns = casting.columns(casting.volumes(), casting.levels(points), whole:columns()) }
-- Stage 1 pours until the form's volume is in (a blocked exit pours later than rate x time).
local r1 = scene:run{ t_end = scc.param("t_max", 3 * t_fill), stage = "filling", output = out, every = 0.5, probes = probes,
                      case_name = "wall_hose", on_step = function() return scene:casting().poured < whole.volume end }
scene:set_inlet("hose", { on = false })
local r2 = scene:run{ t_end = r1.time + settle, stage = "settling", output = out, every = 0.5, probes = probes, append = true }

local c = scene:casting()
local t99 = casting.fill_time(r1, "form_filled", 0.99) or casting.fill_time(r2, "form_filled", 0.99)
print(string.format("filling: %.1f L poured by t = %.2f s (%s; rate x time: %.2f s); %d + %d steps", c.poured * 1000,
                    r1.time, r1.stop_reason == "callback" and "the form's volume" or "NOT the form's volume: t_max",
                    t_fill, r1.steps, r2.steps))
print(t99 and string.format("filling time: 99 %% of the form held concrete at t = %.2f s", t99)
          or "filling time: the form never held concrete at 99 % of its points")
print("fill level along the wall [mm] (x in m):")
local series = { t = {} }  -- the probe rows of both stages
for _, r in ipairs({ r1, r2 }) do
  for i, t in ipairs(r.probes.t) do
    if #series.t == 0 or t > series.t[#series.t] then
      series.t[#series.t + 1] = t
      for _, p in ipairs(points) do
        local k = "level_" .. p.name
        series[k] = series[k] or {}
        series[k][#series.t] = r.probes[k][i]
      end
    end
  end
end
local head = "      t"
for _, p in ipairs(points) do head = head .. string.format("  %7s", p.name) end
print(head)
local every = math.max(1, math.floor(#series.t / 16))
for i = 1, #series.t, every do
  local line = string.format("%7.2f", series.t[i])
  for _, p in ipairs(points) do
    local h = series["level_" .. p.name][i]
    line = line .. (h == h and string.format("  %7.1f", h * 1000) or "        -")
  end
  print(line)
end
print(string.format("poured %.1f L, in place %.1f L, went over the top %d particles", c.poured * 1000, c.in_place * 1000,
                    r1.removed + r2.removed))
local h = c.inlets.hose
print(string.format("hose: asked %.1f L, poured %.1f L, owed %.2f L when it stopped; its exit was blocked for %.2f s "
                    .. "(owed at most %.2f L)", h.asked * 1000, h.poured * 1000, h.owed * 1000, h.blocked, h.owed_max * 1000))
print(string.format("unfilled at the end: %.2f L (%.2f %% of the form; lattice points with no concrete within 0.75 l0)",
                    whole:unfilled(scene) * 1000, 100 * (1 - whole:filled(scene))))
print("sequence written to " .. tostring(r2.output) .. " (stages filling, settling)")
return { filling = r1, settling = r2, fill_time = t99, unfilled = whole:unfilled(scene) }
