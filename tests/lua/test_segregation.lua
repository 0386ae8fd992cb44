-- Segregation probes (scripts/scc/segregation.lua) on a constructed particle set with answers by
-- hand, the scene wrapper, and Eq. 20.
local scc = require "scc"
local seg = require "scc.segregation"

local E = scc.expect
local near = E.near
local fails = require("testutil").fails

-- Lattice l0 = 10 mm: x (i + 1/2) l0, i = 0..9; y j = 0..1; z k = 0..5 (columns 60 mm deep), except
-- the two columns at i = 9, which stop at k = 4 (50 mm).
-- Zone A (x < 50 mm): CA at k < 3 where i is even (i = 0, 2, 4).
-- Zone B (x > 50 mm): CA at k >= 3.
local l0 = 0.01
local set = { dim = 3, position = {}, ca = {} }
for i = 0, 9 do
  for j = 0, 1 do
    for k = 0, (i == 9 and 4 or 5) do
      local p = set.position
      p[#p + 1], p[#p + 2], p[#p + 3] = (i + 0.5) * l0, (j + 0.5) * l0, (k + 0.5) * l0
      set.ca[#set.ca + 1] = (i < 5 and k < 3 and i % 2 == 0) or (i >= 5 and k >= 3)
    end
  end
end
local zones = { { name = "A", min = { 0, 0, 0 }, max = { 0.05, 0.02, 1 } }, { name = "B", min = { 0.05, 0, 0 }, max = { 0.1, 0.02, 1 } } }
-- A: 10 columns of 6; lower half (k < 3) 30 particles, 18 of them CA (3 of 5 x-columns): 0.6;
-- upper none; total 18 / 60 = 0.3; depth 60 mm
scc.test("zones: lower, upper and total CA fractions and depths by hand", function()
  local z = seg.zones(set, zones, { spacing = l0 })
  near(z[1].lower, 0.6, 1e-12, "A lower")
  near(z[1].upper, 0.0, 1e-12, "A upper")
  near(z[1].total, 0.3, 1e-12, "A total")
  near(z[1].depth, 0.06, 1e-12, "A depth")
  E.that(z[1].name == "A" and z[1].count == 60)
  -- B: 8 columns of 6 (split at 30 mm: 3 lower, 3 upper CA) and 2 of 5 (split at 25 mm: k = 0, 1
  -- lower, k = 2 exactly at the split counts half to each layer, k = 3, 4 upper CA).
  -- upper weight 8*3 + 2*2.5 = 29, CA 8*3 + 2*2 = 28: 28/29; lower 0;
  -- total (8*3 + 2*2) / (8*6 + 2*5) = 28/58; depth (8 * 60 + 2 * 50) / 10 = 58 mm
  near(z[2].upper, 28 / 29, 1e-12, "B upper")
  near(z[2].lower, 0.0, 1e-12, "B lower")
  near(z[2].total, 28 / 58, 1e-12, "B total")
  near(z[2].depth, 0.058, 1e-12, "B depth")
  -- a box: the lower 30 mm everywhere: 60 particles, the 18 CA of A
  local f, c, n = seg.fraction_in_box(set, { 0, 0, 0 }, { 0.1, 0.02, 0.03 })
  E.that(c == 18 and n == 60)
  near(f, 0.3, 1e-12, "box")
  local f0 = seg.fraction_in_box(set, { 2, 2, 2 }, { 3, 3, 3 })
  E.that(f0 ~= f0, "an empty box gives NaN")
end)

scc.test("Eq. 20 and the errors", function()
  -- Eq. 20 against Table 8's measured totals A-D (33.9, 35.5, 34.1, 32.3 %) for simulated 33, 36, 34, 31:
  -- differences -0.9, 0.5, -0.1, -1.3; squares 0.81 + 0.25 + 0.01 + 1.69 = 2.76; sqrt(2.76 / 4) = 0.830662
  near(seg.deviation({ 33, 36, 34, 31 }, { 33.9, 35.5, 34.1, 32.3 }), 0.830662, 1e-6, "Eq. 20")
  fails(function() seg.deviation({ 1, 2 }, { 1 }) end, "segregation.deviation: expected two arrays of the same length >= 1, got 2 numbers and 1 numbers")
  fails(function() seg.deviation({ 1, 0 / 0 }, { 1, 2 }) end, "simulated[2]: expected a number, got")
  fails(function() seg.zones(set, zones) end, "segregation.zones: spacing: expected > 0 (m), got nil")
  fails(function() seg.fraction_in_box({ dim = 3, position = { 1, 2 }, ca = { true } }, { 0, 0, 0 }, { 1, 1, 1 }) end,
        "particle set: 2 position numbers for 1 particles in 3D")
end)

scc.test("from a scene: the particles of rigid bodies are CA", function()
  -- from a scene: the particles of rigid bodies are CA
  local scene = scc.scene{ dim = 2, spacing = l0 }
  scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
  scene:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }
  scene:add_body("ca", { { 0.005, 0.005 }, { 0.015, 0.005 } })
  scene:add_particles("mortar", { 0.005, 0.015, 0.015, 0.015 })
  local s2 = seg.particles(scene, 2)
  local zz = seg.zones(s2, { { name = "all", min = { 0, 0 }, max = { 0.02, 0.02 } } }, { spacing = l0 })
  near(zz[1].total, 0.5, 1e-12, "scene total")
  near(zz[1].lower, 1.0, 1e-12, "scene lower")
  near(zz[1].upper, 0.0, 1e-12, "scene upper")
end)

scc.test("from a frame file (scc.read_frame): the same set as from the scene, walls left out", function()
  local dir = os.getenv("TMPDIR") or "/tmp"
  local out = ("%s/scc_test_seg_frame_%d.h5"):format(dir, os.time())
  local scene = scc.scene{ dim = 2, spacing = l0, dt_max = 1e-3 }
  local tank = scc.geometry.open_box{ min = { 0, 0 }, max = { 0.06, 0.06 } }
  scene:walls(tank, { name = "tank" })
  scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
  scene:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }
  scene:add_body("ca", { { 0.015, 0.015 }, { 0.025, 0.015 } })
  scene:add_particles("mortar", { 0.005, 0.005, 0.015, 0.005, 0.025, 0.005, 0.035, 0.005, 0.035, 0.015 })
  local r = scene:run{ t_end = 0.003, output = out, every = 0.001, progress = false }
  local files = seg.frame_files(out)
  E.equal(#files, r.frames, "segregation.frame_files: every frame the run wrote")
  local frame = scc.read_frame(files[#files], { "position", "kind", "body" })
  near(frame.time, r.time, 1e-12, "the last frame is the final state")
  E.equal(frame.fields.velocity, nil, "only the fields asked for are read")
  E.equal(frame.components.position, 3, "positions have three components, also in 2D")
  local a, b = seg.frame_particles(frame, 2), seg.particles(scene, 2)
  E.equal(#a.ca, 7, "fluid particles in the frame (walls left out)")
  E.equal(#a.ca, #b.ca)
  for i = 1, #b.ca do E.that(a.ca[i] == b.ca[i], "CA flag of fluid particle " .. i) end
  for k = 1, #b.position do near(a.position[k], b.position[k], 1e-15, "position number " .. k) end
  fails(function() scc.read_frame(out) end, "not an sccflow frame")
  fails(function() scc.read_frame(out .. ".missing") end, "no such file")
  fails(function() seg.frame_particles({ fields = { position = {} } }, 2) end, "expected a frame from scc.read_frame")
  fails(function() scc.read_frame(("%s.frames/00000.h5"):format(out:gsub("%.h5$", "")), { "nope" }) end,
        "no field nope (the frame holds: body id kind")
  os.remove(out)
  os.remove((out:gsub("%.h5$", ".xmf")))
end)

-- docs/data/paper_table8.csv (read by scripts/plot/table8.py) holds the same Table 8 means as
-- scripts/scc/aggregates/paper.lua, which the Lua probes and R_e use.
scc.test("docs/data/paper_table8.csv agrees with paper.table8", function()
  local paper = require "scc.aggregates.paper"
  local src = assert(os.getenv("SCC_SOURCE_DIR"), "SCC_SOURCE_DIR must name the source directory")
  local fh = assert(io.open(src .. "/docs/data/paper_table8.csv", "r"))
  local seen, header = 0, nil
  for line in fh:lines() do
    if not line:match("^#") then
      if not header then
        header = line
        E.equal(header, "zone,layer,test1,test2,test3,mean,deviation", "paper_table8.csv header")
      else
        local zone, layer, a, b, c, mean = line:match("^(%u),(%a+),([%d.]+),([%d.]+),([%d.]+),([%d.]+),")
        assert(zone, "paper_table8.csv: unreadable row: " .. line)
        local k = zone:byte() - 64
        near(tonumber(mean), paper.table8[layer][k], 1e-12, "Table 8 mean " .. zone .. " " .. layer)
        E.that(tonumber(a) > 0 and tonumber(b) > 0 and tonumber(c) > 0, "three tests in row " .. line)
        seen = seen + 1
      end
    end
  end
  fh:close()
  E.equal(seen, 12, "rows of paper_table8.csv (4 zones x 3 layers)")
end)
