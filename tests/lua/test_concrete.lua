-- Two-phase concrete placement (scripts/scc/concrete.lua): CA fraction reached, no lattice point
-- used twice, every CA a rotated copy of its cluster, seeds repeatable, other seeds other packings,
-- DPMP envelopes, and the errors.
local scc = require "scc"
local g = scc.geometry
local concrete = require "scc.concrete"
local gradation = require "scc.gradation"
local paper = require "scc.aggregates.paper"

local fails = require("testutil").fails
local E = scc.expect

local l0 = 0.01
local region = g.box{ min = { 0, 0, 0 }, max = { 0.2, 0.1, 0.1 } }  -- 20 x 10 x 10 = 2000 points
local si_fit = gradation.fit{ aggregate = paper.crushed_stone, l0 = l0, concrete_volume = 0.024 }
local dpmp_fit = gradation.fit{ aggregate = paper.crushed_stone, l0 = l0, concrete_volume = 0.024, method = "dpmp" }

local function build(seed, fit, fraction, tries)
  local scene = scc.scene{ dim = 3, spacing = l0, threads = 1 }
  local tank = g.open_box{ min = { 0, 0, 0 }, max = { 0.2, 0.1, 0.2 } }
  scene:walls(tank, { name = "tank" })
  scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
  scene:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }
  local info = concrete.place(scene, region, { dim = 3, spacing = l0, formwork = tank, mortar = "mortar", aggregate = "ca",
                                               fraction = fraction or 0.342, gradation = fit or si_fit, seed = seed,
                                               tries = tries })
  return scene, info
end

local function check(scene, info, label)
  E.equal(info.points, 2000, label .. ": 2000 lattice points, got " .. info.points)
  E.equal(info.target, 684, label .. ": target 0.342 * 2000 = 684 EPs, got " .. info.target)
  -- reached within one CA of the target (the largest candidate with a count)
  E.that(math.abs(info.ca_eps - 684) <= 26, label .. ": CA EPs " .. info.ca_eps)
  E.equal(info.ca_eps + info.mortar, 2000, label .. ": every point taken once")
  local pos = scene:field("position", { flat = true, fluid = true })
  local body = scene:field("body", "fluid")
  E.equal(#body, 2000, label .. ": 2000 fluid particles, got " .. #body)
  local seen, members, ca = {}, {}, 0
  for i = 1, #body do
    local k = string.format("%.6f,%.6f,%.6f", pos[3 * i - 2], pos[3 * i - 1], pos[3 * i])
    E.that(not seen[k], label .. ": two particles at " .. k)
    seen[k] = true
    if body[i] > 0 then
      ca = ca + 1
      members[body[i]] = (members[body[i]] or 0) + 1
    end
  end
  E.equal(ca, info.ca_eps, label .. ": CA particles in the scene " .. ca .. " vs placed " .. info.ca_eps)
  E.equal(scene:bodies(), #info.bodies)
  for _, b in ipairs(info.bodies) do
    E.equal(members[b.body], b.eps, label .. ": body " .. b.body .. " has " .. tostring(members[b.body]) .. " EPs, expected " .. b.eps)
  end
  -- the fraction measured on the scene
  local f = ca / #body
  E.that(math.abs(f - info.fraction) < 1e-12)
  return pos, body
end

local s1, i1, p1, b1  -- seed 1: built by the first test, used by the next ones

scc.test("SI/DPMP: fraction reached, each body a turned copy of its cluster", function()
  s1, i1 = build(1)
  p1, b1 = check(s1, i1, "seed 1")
  -- each SI/DPMP body is its candidate's cluster turned by a lattice rotation: same EP count and the
  -- same sorted list of squared pair distances
  local function pair_d2(pos, body, k)
    local pts, d = {}, {}
    for i = 1, #body do if body[i] == k then pts[#pts + 1] = { pos[3 * i - 2], pos[3 * i - 1], pos[3 * i] } end end
    for a = 1, #pts do for c = a + 1, #pts do
      d[#d + 1] = math.floor(((pts[a][1] - pts[c][1]) ^ 2 + (pts[a][2] - pts[c][2]) ^ 2 + (pts[a][3] - pts[c][3]) ^ 2) / l0 ^ 2 + 0.5)
    end end
    table.sort(d)
    return table.concat(d, ",")
  end
  local cand_d2 = {}
  for _, c in ipairs(si_fit.candidates) do
    local d = {}
    for a = 1, #c.cells do for e = a + 1, #c.cells do
      local dx, dy, dz = c.cells[a][1] - c.cells[e][1], c.cells[a][2] - c.cells[e][2], c.cells[a][3] - c.cells[e][3]
      d[#d + 1] = dx * dx + dy * dy + dz * dz
    end end
    table.sort(d)
    cand_d2[c.shape .. "@" .. c.size] = table.concat(d, ",")
  end
  for _, b in ipairs(i1.bodies) do
    E.equal(pair_d2(p1, b1, b.body), cand_d2[b.shape .. "@" .. b.size],
            "body " .. b.body .. " against its cluster " .. b.shape .. ": sorted squared pair distances (l0^2)")
  end
end)

scc.test("the same seed packs the same, another seed differently", function()
  -- the same seed: the same packing; another seed: another
  local s1b, i1b = build(1)
  local p1b, b1b = check(s1b, i1b, "seed 1 again")
  for i = 1, #b1 do E.that(b1[i] == b1b[i] and p1[3 * i] == p1b[3 * i], "seed 1 repeats") end
  local s2, i2 = build(2)
  local p2, b2 = check(s2, i2, "seed 2")
  -- particles come in the order added (bodies, then mortar): compare which points hold CA
  local function ca_points(pos, body)
    local set = {}
    for i = 1, #body do
      if body[i] > 0 then set[string.format("%.6f,%.6f,%.6f", pos[3 * i - 2], pos[3 * i - 1], pos[3 * i])] = true end
    end
    return set
  end
  local c1, c2 = ca_points(p1, b1), ca_points(p2, b2)
  local differ = 0
  for k in pairs(c1) do if not c2[k] then differ = differ + 1 end end
  E.that(differ > 100, "seed 2 packs differently: " .. differ .. " CA points of seed 1 are mortar with seed 2")
end)

scc.test("DPMP: random clusters in spherical envelopes", function()
  -- DPMP: random clusters in spherical envelopes
  local s3, i3 = build(3, dpmp_fit)
  check(s3, i3, "dpmp")
  for _, b in ipairs(i3.bodies) do E.that(b.shape == "DPMP" and (b.eps == 1 or b.eps == 2 or b.eps == 4)) end
end)

scc.test("any solid the lattice accepts: a cylinder", function()
  -- any solid the lattice accepts: a cylinder (radius 60 mm, 100 mm high) in an open box
  do
    local scene = scc.scene{ dim = 3, spacing = l0, threads = 1 }
    local tank = g.open_box{ min = { -0.1, -0.1, 0 }, max = { 0.1, 0.1, 0.2 } }
    scene:walls(tank, { name = "tank" })
    scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
    scene:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 50 }
    local cyl = g.cylinder{ a = { 0, 0, 0 }, b = { 0, 0, 0.1 }, radius = 0.06 }
    local info = concrete.place(scene, cyl, { dim = 3, spacing = l0, formwork = tank, mortar = "mortar", aggregate = "ca",
                                              fraction = 0.342, gradation = si_fit, seed = 5 })
    E.that(info.points > 900 and info.points < 1300, "cylinder points " .. info.points)  -- pi 0.06^2 0.1 / l0^3 = 1131
    E.that(math.abs(info.ca_eps - info.target) <= 26 and info.ca_eps + info.mortar == info.points)
  end
end)

scc.test("the step runs with the placed bodies", function()
  -- the step runs with the placed bodies
  s1:run{ t_end = 0.002, max_steps = 2, progress = false }
end)

scc.test("errors: a fraction not reached, bad definitions", function()
  -- errors
  -- with single EPs in the mixture any fraction fills up; with 2 x 2 x 2 blocks alone random
  -- placement jams long before 90 %
  local blocks = { l0 = l0, method = "si_dpmp", candidates = { { shape = "CO", size = 0.02, eps = 8, count = 1,
    cells = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 }, { 1, 1, 1 } } } } }
  fails(function() build(1, blocks, 0.9, 50) end, "concrete.place: CA fraction 0.9 not reached:")
  local s4, i4 = build(4, si_fit, 0.6)
  E.that(math.abs(i4.fraction - 0.6) <= 26 / 2000, "a higher fraction with the fitted mixture: " .. i4.fraction)
  fails(function() build(1, si_fit, 1.5) end, "concrete.place: fraction: expected in (0, 1), got 1.5")
  local scene = scc.scene{ dim = 3, spacing = l0 }
  scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 50 }
  fails(function() concrete.place(scene, region, { dim = 3, spacing = 0.02, mortar = "mortar", aggregate = "ca", fraction = 0.3, gradation = si_fit }) end,
        "concrete.place: gradation: fitted for l0 = 0.01 m, the scene's spacing is 0.02 m")
  fails(function() concrete.place(scene, region, { dim = 3, spacing = l0, mortar = "mortar", fraction = 0.3, gradation = si_fit }) end,
        "concrete.place: aggregate: expected a material (name or handle), got nil")
  fails(function() concrete.place(scene, region, { dim = 3, spacing = l0, mortar = "mortar", aggregate = "ca", fraction = 0.3, gradation = si_fit, sead = 1 }) end,
        "concrete.place: unknown key 'sead'")
  fails(function() concrete.place(scene, region, { dim = 4, spacing = l0 }) end, "concrete.place: dim: expected 2 or 3")
end)
