-- Every fill prints the volume it holds against the volume asked (scene:fill, concrete.place), and
-- scene:lattice_points returns both; the slump cone holds its 5.5 L within 3 % at 20, 14 and 10 mm.
local scc = require "scc"
local util = require "testutil"
local E = scc.expect

local tmp = os.tmpname()
local cone_volume = math.pi * 0.3 / 3 * (0.1 ^ 2 + 0.1 * 0.05 + 0.05 ^ 2)  -- m^3, 5.498 L

-- A script that fills the slump cone of scripts/cases/slump_flow.lua at params.spacing, a 0.1 m
-- box at 10 mm in 3D and in 2D, and places two-phase concrete in a box; run by sccflow, its
-- stdout is what a user sees.
local case = tmp .. "_fills.lua"
local script = ([[
local scc = require "scc"
local g = scc.geometry
local l0 = params.spacing
local s = scc.scene{ dim = 3, spacing = l0 }
local inner = g.frustum{ a = { 0.4, 0.4, 0 }, b = { 0.4, 0.4, 0.3 }, radius_a = 0.1, radius_b = 0.05 }
local cone = g.formwork{ cavity = { inner }, openings = {
  g.box{ min = { -1, -1, -1 }, max = { 1.8, 1.8, 0 } }, g.box{ min = { -1, -1, 0.3 }, max = { 1.8, 1.8, 1.3 } } } }
s:fill(inner, s:material{ name = "c" }, { formwork = cone })
if l0 == 0.01 then
  local b = scc.scene{ dim = 3, spacing = 0.01 }
  b:fill(g.box{ min = { 0, 0, 0 }, max = { 0.1, 0.1, 0.1 } }, b:material{ name = "w" })
  local b2 = scc.scene{ dim = 2, spacing = 0.01 }
  b2:fill(g.box{ min = { 0, 0 }, max = { 0.1, 0.05 } }, b2:material{ name = "w" })
  local concrete, gradation = require "scc.concrete", require "scc.gradation"
  local paper = require "scc.aggregates.paper"
  local cs = scc.scene{ dim = 3, spacing = 0.01, threads = 1 }
  cs:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
  cs:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }
  concrete.place(cs, g.box{ min = { 0, 0, 0 }, max = { 0.2, 0.1, 0.1 } }, { dim = 3, spacing = 0.01, mortar = "mortar",
    aggregate = "ca", fraction = 0.342, seed = 1,
    gradation = gradation.fit{ aggregate = paper.crushed_stone, l0 = 0.01, concrete_volume = 0.002 } })
end
]])

-- (the files are made and removed by each test: under `sccflow test` the tests run after the
-- whole file has been loaded)
local function run(l0)
  util.write(case, script)
  local code, out, err = util.run(("%q %q --quiet --set spacing=%s"):format(util.sccflow(), case, l0), tmp)
  for _, p in ipairs{ case, tmp .. ".out", tmp .. ".err" } do os.remove(p) end
  E.equal(code, 0, "sccflow exit code (stderr: " .. tostring(err) .. ")")
  return out
end

-- "<who>: N particles of L0 mm...: F <unit> filled, R <unit> requested (+x.x %)" -> N, F, R, percent
local function parse(line)
  local n, f, u1, r, u2, pc = line:match("(%d+) particles of [%d.]+ mm.-: ([%d.]+) (%S+) filled, ([%d.]+) (%S+) requested %(([-+][%d.]+) %%%)")
  E.that(n, "not a fill line: " .. line)
  E.equal(u1, u2, "the same unit for both volumes")
  return tonumber(n), tonumber(f), tonumber(r), tonumber(pc), u1
end

local function line_of(out, who)
  for line in out:gmatch("[^\n]+") do
    if line:find(who, 1, true) == 1 then return line end
  end
  error(who .. ": no line in the output:\n" .. out)
end

for _, l0 in ipairs{ 0.02, 0.014, 0.01 } do
  scc.test(("the slump cone at %g mm holds 5.5 L within 3 %%, and says so"):format(l0 * 1e3), function()
    local out = run(l0)
    local n, filled, requested, percent, unit = parse(line_of(out, "scene:fill: "))
    E.equal(unit, "L")
    E.near(filled, n * l0 ^ 3 * 1e3, 0.0005 + 1e-9, "filled volume (L) = particles * l0^3")
    E.near(filled, cone_volume * 1e3, 0.03 * cone_volume * 1e3, "filled volume (L)")
    E.near(requested, cone_volume * 1e3, 0.005 * cone_volume * 1e3, "requested volume (L)")
    E.near(percent, 100 * (filled / requested - 1), 0.051, "the printed difference (%)")
  end)
end

scc.test("a box in 3D and 2D: the line with exact volumes; concrete.place prints its own", function()
  local out = run(0.01)
  local lines = {}
  for line in out:gmatch("scene:fill: [^\n]+") do lines[#lines + 1] = line end
  E.equal(#lines, 3, "three scene:fill lines")
  E.equal(lines[2], "scene:fill: 1000 particles of 10 mm: 1.000 L filled, 1.000 L requested (+0.0 %)", "3D box")
  E.equal(lines[3], "scene:fill: 50 particles of 10 mm: 50.0 cm^2 filled, 50.0 cm^2 requested (+0.0 %)", "2D box")
  local n, filled, requested = parse(line_of(out, "concrete.place: "))
  E.equal(n, 2000, "concrete.place: every lattice point of the 20 x 10 x 10 box")
  E.equal(filled, 2.0, "concrete.place: filled (L)")
  E.equal(requested, 2.0, "concrete.place: requested (L)")
end)

scc.test("scene:lattice_points returns the volumes as a second value", function()
  local s = scc.scene{ dim = 3, spacing = 0.01 }
  local region = scc.geometry.cylinder{ a = { 0.1, 0.1, 0 }, b = { 0.1, 0.1, 0.1 }, radius = 0.05 }
  local pts, v = s:lattice_points(region)
  E.equal(v.count, #pts // 3, "count")
  E.near(v.filled, v.count * 1e-6, 1e-12, "filled (m^3)")
  E.near(v.requested, math.pi * 0.05 ^ 2 * 0.1, 0.005 * math.pi * 0.05 ^ 2 * 0.1, "requested (m^3)")
  E.near(v.filled, v.requested, 2 * math.pi * 0.05 * 0.1 * 0.01, "filled within one layer of the side")
end)

scc.test("scripts/tools/fill_volumes.lua (docs/geometry.md's table) runs; its cone rows within 3 %", function()
  local srcdir = assert(os.getenv("SCC_SOURCE_DIR"), "SCC_SOURCE_DIR must name the source directory")
  local code, out, err = util.run(("%q %q --quiet"):format(util.sccflow(), srcdir .. "/scripts/tools/fill_volumes.lua"), tmp)
  for _, p in ipairs{ tmp .. ".out", tmp .. ".err" } do os.remove(p) end
  E.equal(code, 0, "exit code (stderr: " .. tostring(err) .. ")")
  local cones, rooms = 0, 0
  for l0, n, filled, requested in out:gmatch("slump cone%s+(%d+)%s+(%d+)%s+([%d.]+)%s+([%d.]+)") do
    cones = cones + 1
    E.near(tonumber(filled), cone_volume * 1e3, 0.03 * cone_volume * 1e3, "cone at " .. l0 .. " mm: filled (L)")
    E.near(tonumber(filled), tonumber(n) * (tonumber(l0) * 1e-3) ^ 3 * 1e3, 0.0005 + 1e-9, "cone at " .. l0 .. " mm: count * l0^3")
    E.near(tonumber(requested), cone_volume * 1e3, 0.005 * cone_volume * 1e3, "cone at " .. l0 .. " mm: requested (L)")
  end
  for _ in out:gmatch("L%-box room ") do rooms = rooms + 1 end
  E.equal(cones, 4, "cone rows")
  E.equal(rooms, 4, "L-box rows")
end)

os.remove(tmp)  -- (os.tmpname made it; the runs use names beside it)
