-- reorder_threshold (stages/neighbours.cpp, Scene::Impl::reorder_particles): the particles are
-- renumbered in the neighbour grid's cell order between steps. Every field moves with its
-- particle, the walls' and bodies' members follow, a particle keeps its id; only the order of
-- the sums changes, so a run with it matches the run without it to round-off amplified by the
-- solvers' tolerance, particle by particle (matched by id).
local scc = require "scc"
local lbox = require "scc.lbox"
local g = scc.geometry
local E = scc.expect

-- id -> position (all particles, boundary included), and whether the ids are out of order
local function by_id(scene)
  local ids, pos = scene:field("id"), scene:field("position")
  local t, shuffled = {}, false
  for i, id in ipairs(ids) do
    t[id] = pos[i]
    if i > 1 and id < ids[i - 1] then shuffled = true end
  end
  return t, shuffled, #ids
end

local function largest_difference(a, b)
  local worst, count = 0, 0
  for id, x in pairs(a) do
    local y = assert(b[id], "particle id " .. id .. " missing from the other run")
    local d = 0
    for k = 1, #x do d = d + (x[k] - y[k]) ^ 2 end
    worst = math.max(worst, math.sqrt(d))
    count = count + 1
  end
  return worst, count
end

scc.test("a 2D L-box with a lifting gate, rebars and wall slip runs the same renumbered", function()
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  local l0 = 0.025
  local function run(every)
    local scene = lbox.build(m, { dim = 2, spacing = l0, wall_slip = wall_slip, restraint = restraint,
      scene = { dt_max = 2e-3, threads = 1, reorder_threshold = every, solver_tolerance = 1e-10 } })
    local r = scene:run{ t_end = 0.4, progress = false }
    E.equal(r.rejected, 0)
    return scene, r
  end
  local s0, r0 = run(0)
  local s1, r1 = run(0.02)
  local a, shuffled_a, n_a = by_id(s0)
  local b, shuffled_b, n_b = by_id(s1)
  E.that(not shuffled_a, "without reorder_threshold the ids stay in order")
  E.that(shuffled_b, "with reorder_threshold = 0.02 the particles were renumbered")
  E.equal(n_a, n_b)
  E.equal(r0.steps, r1.steps)
  local worst, count = largest_difference(a, b)
  print(("%d particles after %d steps: largest position difference %.3g m (%.3g l0)"):format(count, r1.steps, worst, worst / l0))
  -- The concrete has moved (the gate is lifting): the comparison means something.
  local moved = largest_difference(a, (by_id(lbox.build(m, { dim = 2, spacing = l0, wall_slip = wall_slip,
    restraint = restraint, scene = { threads = 1 } }))))
  E.that(moved > 0.5 * l0, "the concrete moved " .. moved .. " m")
  E.that(worst < 1e-8 * l0, "renumbered run differs by " .. worst .. " m")
end)

scc.test("a settling aggregate keeps its shape and path renumbered", function()
  local l0 = 0.01
  local function run(every)
    local scene = scc.scene{ dim = 2, spacing = l0, threads = 1, reorder_threshold = every, solver_tolerance = 1e-10 }
    local tank = g.open_box{ min = { 0, 0 }, max = { 0.2, 0.2 } }
    scene:walls(tank, { name = "tank" })
    scene:material{ name = "mortar", density = 2000, model = "newtonian", viscosity = 5 }
    scene:material{ name = "ca", density = 2700, model = "newtonian", viscosity = 5 }
    local pts = scene:lattice_points(g.box{ min = { 0, 0 }, max = { 0.2, 0.2 } }, { formwork = tank })
    local agg, rest = require("testutil").split_box(pts, { 0.08, 0.12 }, { 0.12, 0.15 })
    scene:add_particles("mortar", rest)
    scene:add_body("ca", agg)
    scene:run{ t_end = 0.1, progress = false }
    return scene
  end
  local s0, s1 = run(0), run(0.01)
  local c0, c1 = s0:body(1).centre, s1:body(1).centre
  print(("body centre y: %.9f m (fixed order), %.9f m (renumbered)"):format(c0[2], c1[2]))
  E.that(c0[2] < 0.135 - 1e-4, "the aggregate sinks: y = " .. c0[2])
  E.that(math.abs(c0[1] - c1[1]) + math.abs(c0[2] - c1[2]) < 1e-9, "body centres differ")
  local _, shuffled = by_id(s1)
  E.that(shuffled, "renumbered")
  -- the members are the body's: the body field of the renumbered run marks the same ids
  local function members(s)
    local ids, body, t = s:field("id", "fluid"), s:field("body", "fluid"), {}
    for i, b in ipairs(body) do if b == 1 then t[#t + 1] = ids[i] end end
    table.sort(t)
    return table.concat(t, ",")
  end
  E.equal(members(s0), members(s1))
end)
