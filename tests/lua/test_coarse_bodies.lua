-- coarse_bodies (stages/assembly.cpp, Scene::Impl::coarse_cells): with the two-level preconditioner
-- on, every row of a rigid cluster goes to the coarse cell of the cluster's centre. The cells then
-- never cut a cluster, whose members the viscous step couples rigid_viscosity_factor (1e3) times
-- more stiffly than the rest. The preconditioner changes, the systems do not: the run must give
-- the same motion to the solver tolerance, in fewer viscous iterations.
local scc = require "scc"
local g = scc.geometry
local E = scc.expect

-- A 2D tank of viscous mortar holding 2 x 2 clusters of a denser CA on a 4 l0 grid, offset so
-- that cells of 2 l0 from the origin cut every cluster in two. Returns the scene after `steps`
-- steps and the viscous iterations summed over them.
local function settle(coarse_bodies, steps)
  local l0 = 0.01
  local scene = scc.scene{ dim = 2, spacing = l0, threads = 1, dt_max = 2e-3, solver_tolerance = 1e-10,
                           coarse_rows = 0, coarse_cell = 2, coarse_bodies = coarse_bodies }
  local tank = g.open_box{ min = { 0, 0 }, max = { 0.32, 0.24 } }
  scene:walls(tank, { name = "tank" })
  scene:material{ name = "mortar", density = 2150, model = "newtonian", viscosity = 20 }
  scene:material{ name = "ca", density = 2720, model = "newtonian", viscosity = 20 }
  local pts = scene:lattice_points(g.box{ min = { 0, 0 }, max = { 0.32, 0.24 } }, { formwork = tank })
  local blocks, rest = {}, {}
  for k = 1, #pts, 2 do
    local x, y = pts[k], pts[k + 1]
    local i, j = math.floor(x / l0), math.floor(y / l0)
    -- columns 1-2, 5-6, ... and rows 1-2, 5-6, ...: each block straddles a cell face in x and y
    if i % 4 >= 1 and i % 4 <= 2 and j % 4 >= 1 and j % 4 <= 2 and j < 20 then
      local key = (i // 4) * 1000 + (j // 4)
      blocks[key] = blocks[key] or {}
      table.insert(blocks[key], { x, y })
    else
      rest[#rest + 1] = x
      rest[#rest + 1] = y
    end
  end
  scene:add_particles("mortar", rest)
  local keys = {}
  for key in pairs(blocks) do keys[#keys + 1] = key end
  table.sort(keys)
  for _, key in ipairs(keys) do scene:add_body("ca", blocks[key]) end
  local it_v = 0
  for _ = 1, steps do it_v = it_v + scene:step().viscosity_iterations end
  return scene, it_v, #keys
end

scc.test("clusters kept whole in the coarse cells: the same motion in fewer viscous iterations", function()
  local s1, it1, nb = settle(true, 30)
  local s0, it0 = settle(false, 30)
  print(("%d clusters, 30 steps: viscous iterations %d with coarse_bodies, %d without"):format(nb, it1, it0))
  E.that(nb >= 20, "the test scene holds " .. nb .. " clusters")
  local worst, sank = 0, 0
  for b = 1, nb do
    local c1, c0 = s1:body(b).centre, s0:body(b).centre
    worst = math.max(worst, math.abs(c1[1] - c0[1]), math.abs(c1[2] - c0[2]))
    sank = math.max(sank, -s1:body(b).velocity[2])
  end
  print(("largest difference of a cluster centre: %.3g m; fastest sinking %.3g m/s"):format(worst, sank))
  E.that(sank > 1e-4, "the clusters sink (denser than the mortar): " .. sank .. " m/s")
  E.that(worst < 1e-9, "the two preconditioners give other motions: " .. worst .. " m")
  E.that(it1 < it0, ("coarse_bodies should save viscous iterations: %d against %d"):format(it1, it0))
end)
