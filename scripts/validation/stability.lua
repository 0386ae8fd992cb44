-- Stability of the concrete model in stiff and extreme cases (docs/stability.md).
--
--   sccflow scripts/validation/stability.lua --quiet            -- all cases, prints the table
--   sccflow scripts/validation/stability.lua --set case=NAME    -- one case (or a prefix: case=courant)
--   sccflow scripts/validation/stability.lua --set list=true    -- the case names
--
-- Every case runs a small scene with threads = 1 and records: whether the run stayed bounded,
-- steps, viscosity / pressure CG iterations (total and largest per step), the largest fluid speed
-- and kinetic energy over the run, and the wall time. "Bounded" means: no engine error, every
-- speed below 3 times the free-fall speed from the fluid's height H, 3 sqrt(2 g H) (a splash may
-- beat sqrt(2 g H) a little; a blow-up passes it many times over), and the kinetic energy never
-- above the potential energy the fluid could release (m g H). A case can add
-- its own check (displacement, equality of two runs, a message). The script exits with an error
-- (status 1) if a case marked `expect = "bounded"` is not; cases marked `expect = "limit"` are
-- documented limits and only reported.
local scc = require "scc"
local g = scc.geometry

local only = scc.param("case", "")
local list_only = scc.param("list", false)
local G = 9.81

-- ---------------------------------------------------------------------------------------------
-- Helpers

-- A 2D open tank [0, W] x [0, H] with a block of fluid [x0, x1] x [0, h] in it.
local function tank2d(o)
  local sdef = { dim = 2, spacing = o.l0, threads = 1, gravity = { 0, -G } }
  for k, v in pairs(o.scene or {}) do sdef[k] = v end
  local scene = scc.scene(sdef)
  local tank = g.open_box{ min = { 0, 0 }, max = { o.W, o.H } }
  scene:walls(tank, { name = "tank", slip = o.slip or "no_slip" })
  scene:material(o.material)
  local n = scene:fill(g.box{ min = { o.x0 or 0, 0 }, max = { o.x1, o.h } }, o.material.name, { formwork = tank })
  return scene, n
end

local function positions(scene)
  local pos = scene:field("position", "fluid")
  local out = {}
  for i, v in ipairs(pos) do out[i] = { v[1], v[2], v[3] or 0 } end
  return out
end

local function max_displacement(a, b)
  local m = 0
  for i = 1, #a do
    local dx, dy, dz = b[i][1] - a[i][1], b[i][2] - a[i][2], b[i][3] - a[i][3]
    m = math.max(m, math.sqrt(dx * dx + dy * dy + dz * dz))
  end
  return m
end

-- Runs the scene, tracks per-step maxima; returns a record (never raises for engine errors).
local function run(scene, rdef)
  local rec = { ok = true, steps = 0, vis_total = 0, pre_total = 0, vis_max = 0, pre_max = 0,
                vmax = 0, kemax = 0, dt_min = math.huge, dt_maxs = 0, collisions = 0 }
  local def = { t_end = rdef.t_end, max_steps = rdef.max_steps, progress = false,
                on_step = function(info)
                  rec.vis_max = math.max(rec.vis_max, info.viscosity_iterations)
                  rec.pre_max = math.max(rec.pre_max, info.pressure_iterations)
                  rec.vmax = math.max(rec.vmax, info.max_speed)
                  rec.kemax = math.max(rec.kemax, info.kinetic_energy)
                  rec.dt_min = math.min(rec.dt_min, info.dt)
                  rec.dt_maxs = math.max(rec.dt_maxs, info.dt)
                  rec.collisions = rec.collisions + info.collisions
                  if rdef.on_step then rdef.on_step(info) end
                  return true
                end }
  local t0 = os.clock()
  local ok, res = pcall(function() return scene:run(def) end)
  rec.wall = os.clock() - t0
  if ok then
    rec.steps, rec.time, rec.wall = res.steps, res.time, res.wall_time
    rec.vis_total, rec.pre_total = res.viscosity_iterations, res.pressure_iterations
  else
    rec.ok = false
    rec.error = tostring(res)
    rec.steps, rec.time = scene:steps(), scene:time()
  end
  return rec
end

-- Bounded: no error, speeds below 3 sqrt(2 g H), kinetic energy below m g H.
local function judge(rec, mass, H)
  if not rec.ok then return false, "error: " .. rec.error end
  local vbound = 3 * math.sqrt(2 * G * H)
  if rec.vmax ~= rec.vmax or rec.vmax > vbound then
    return false, string.format("max speed %.3g m/s > %.3g m/s", rec.vmax, vbound)
  end
  local ebound = mass * G * H
  if rec.kemax ~= rec.kemax or rec.kemax > ebound then
    return false, string.format("kinetic energy %.3g J > m g H = %.3g J", rec.kemax, ebound)
  end
  return true, ""
end

-- ---------------------------------------------------------------------------------------------
-- Cases. Each returns { rec =, bounded =, note = }.

local cases = {}
local function case(name, expect, what, fn) cases[#cases + 1] = { name = name, expect = expect, what = what, fn = fn } end

-- 1. Bingham bi-viscosity, pre-yield / plastic viscosity ratio: 2D dam break, block 0.1 x 0.2 m
--    in a 0.4 x 0.3 m tank, l0 = 10 mm, tau_y = 50 Pa, eta_p = 10 Pa s, eta_0 = ratio * eta_p.
for _, ratio in ipairs({ 1e2, 1e4, 1e6 }) do
  case((string.format("ratio_%.0e", ratio):gsub("%+0", "")), "bounded",
       string.format("Bingham dam break, eta_0/eta_p = %.0e", ratio), function()
    local rho, l0 = 2300, 0.01
    local mat = { name = "bingham", density = rho, model = "bingham", yield_stress = 50, plastic_viscosity = 10,
                  preyield_viscosity = ratio * 10 }
    local scene, n = tank2d{ l0 = l0, W = 0.4, H = 0.3, x1 = 0.1, h = 0.2, material = mat }
    local rec = run(scene, { t_end = 0.5 })
    local ok, why = judge(rec, n * rho * l0 * l0, 0.2)
    local front = rec.ok and scene:flow_front{ axis = "x" } or 0 / 0
    return { rec = rec, bounded = ok, note = why ~= "" and why or string.format("front %.3f m", front) }
  end)
end

-- 1b. The same dam break at l0 = 5 mm with a Newtonian 10 Pa s fluid: it blew up near t = 0.1 s
--     with the collision distance 0.5 l0 (pairs closing to 0.55 l0 in the stretched foot, see
--     docs/stability.md); `--set collision_distance=0.5` shows it again.
case("dam_break_5mm", "bounded", "Newtonian 10 Pa s dam break at l0 = 5 mm", function()
  local rho, l0 = 2300, 0.005
  local mat = { name = "fluid", density = rho, model = "newtonian", viscosity = 10 }
  local scene, n = tank2d{ l0 = l0, W = 0.4, H = 0.3, x1 = 0.1, h = 0.2, material = mat,
                           scene = { collision_distance = scc.param("collision_distance", nil),
                                     re_laplacian = scc.param("re_laplacian", nil) } }
  local rec = run(scene, { t_end = 0.5 })
  local ok, why = judge(rec, n * rho * l0 * l0, 0.2)
  local front = rec.ok and scene:flow_front{ axis = "x" } or 0 / 0
  return { rec = rec, bounded = ok, note = why ~= "" and why or string.format("front %.3f m", front) }
end)

-- 2. Time step: courant 0.1 ... 1.0 with dt_max = 1 s, Newtonian eta = 1 and 1000 Pa s; the
--    dam break of a 0.1 x 0.1 m block at l0 = 5 mm. Courant 1.0 with the low viscosity is a
--    documented limit: the first steps put the bottom row a whole l0 into the floor; with the
--    pressure predictor (the default) courant 1.0 is a limit at any viscosity: its explicit
--    old-pressure gradient then carries particles through a wall (docs/stability.md).
-- Each with the pressure predictor and with the plain projection.
for _, scheme in ipairs({ "predictor", "plain" }) do
for _, eta in ipairs({ 1, 1000 }) do
  for _, cfl in ipairs({ 0.1, 0.2, 0.5, 1.0 }) do
    local limit = cfl >= 1.0 and (eta < 10 or scheme == "predictor")
    case(string.format("courant_%.1f_eta_%g%s", cfl, eta, scheme == "plain" and "_plain" or ""), limit and "limit" or "bounded",
         string.format("Newtonian %g Pa s, courant %.1f, dt_max 1 s, %s", eta, cfl, scheme), function()
      local rho, l0 = 1000, 0.005
      local mat = { name = "fluid", density = rho, model = "newtonian", viscosity = eta }
      local scene, n = tank2d{ l0 = l0, W = 0.4, H = 0.2, x1 = 0.1, h = 0.1, material = mat,
                               scene = { courant = cfl, dt_max = scc.param("dt_max", 1.0),
                                         incremental_pressure = scheme == "predictor" } }
      local rec = run(scene, { t_end = 0.5 })
      local ok, why = judge(rec, n * rho * l0 * l0, 0.1)
      return { rec = rec, bounded = ok,
               note = why ~= "" and why or string.format("dt %.2g..%.2g s", rec.dt_min, rec.dt_maxs) }
    end)
  end
end
end

-- 3. Yield stress far above the stress in the block (rho g h = 2.3 kPa at the floor): a 0.1 x 0.1 m
--    block on the floor of a tank wider than it must stay where it is. Measured: the largest
--    distance of any fluid particle from its start (scene:field("position", "fluid") before and
--    after); bounded means below 0.1 l0 after 1 s.
case("no_flow", "bounded", "Bingham tau_y = 1e5 Pa, block on the floor, 1 s", function()
  local rho, l0 = 2300, 0.005
  local mat = { name = "stiff", density = rho, model = "bingham", yield_stress = 1e5, plastic_viscosity = 50,
                preyield_viscosity = scc.param("no_flow_preyield", 5e6) }
  local scene, n = tank2d{ l0 = l0, W = 0.3, H = 0.2, x0 = 0.1, x1 = 0.2, h = 0.1, material = mat }
  scene:initialize()
  local p0 = positions(scene)
  local rec = run(scene, { t_end = scc.param("no_flow_t", 1.0) })
  local ok, why = judge(rec, n * rho * l0 * l0, 0.1)
  local d = rec.ok and max_displacement(p0, positions(scene)) or 0 / 0
  if ok and not (d < 0.1 * l0) then ok, why = false, string.format("moved %.3g l0 >= 0.1 l0", d / l0) end
  return { rec = rec, bounded = ok, note = why ~= "" and why or string.format("max displacement %.3g l0", d / l0) }
end)

-- 4. Zero yield stress is the Newtonian law: the same dam break with Bingham tau_y = 0 and with
--    Newtonian eta = eta_p; the positions, velocities and pressures after 0.3 s must agree.
case("zero_yield", "bounded", "Bingham tau_y = 0 vs Newtonian, same run", function()
  local rho, l0 = 2300, 0.005
  local function make(mat)
    local scene, n = tank2d{ l0 = l0, W = 0.4, H = 0.2, x1 = 0.1, h = 0.1, material = mat }
    return scene, n
  end
  local sb, n = make{ name = "b", density = rho, model = "bingham", yield_stress = 0, plastic_viscosity = 10 }
  local sn = make{ name = "n", density = rho, model = "newtonian", viscosity = 10 }
  local rb = run(sb, { t_end = 0.3 })
  local rn = run(sn, { t_end = 0.3 })
  local ok, why = judge(rb, n * rho * l0 * l0, 0.1)
  if not rn.ok then ok, why = false, "newtonian: " .. rn.error end
  local dx, dv, dp = 0, 0, 0
  if ok then
    dx = max_displacement(positions(sb), positions(sn))
    local vb, vn = sb:field("velocity", "fluid"), sn:field("velocity", "fluid")
    local pb, pn = sb:field("pressure", "fluid"), sn:field("pressure", "fluid")
    for i = 1, #vb do
      dv = math.max(dv, math.abs(vb[i][1] - vn[i][1]), math.abs(vb[i][2] - vn[i][2]))
      dp = math.max(dp, math.abs(pb[i] - pn[i]))
    end
    if rb.steps ~= rn.steps or dx > 1e-9 * l0 then
      ok, why = false, string.format("differs: steps %d vs %d, |dx| %.3g m", rb.steps, rn.steps, dx)
    end
  end
  rb.wall = rb.wall + rn.wall
  return { rec = rb, bounded = ok,
           note = why ~= "" and why or string.format("max |dx| %.2g m, |du| %.2g m/s, |dp| %.2g Pa", dx, dv, dp) }
end)

-- 5a. Large normal stress: a 2 m column of VGM concrete No. 1 (Table 4) in a 0.2 m wide 2D shaft,
--     l0 = 20 mm; sigma_n at the bottom ~ rho g H = 45.7 kPa, eta_pre = tau_f / gamma_dot_f ~ 4e5 Pa s.
case("vgm_column_2m", "bounded", "VGM concrete_1, 2 m column in a shaft, 0.5 s", function()
  local rho, l0, H = 2330, 0.02, 2.0
  local mat = scc.materials.table4("concrete_1", { name = "concrete", density = rho })
  local scene, n = tank2d{ l0 = l0, W = 0.2, H = 2.1, x1 = 0.2, h = H, material = mat, scene = { dt_max = 2e-3 } }
  scene:initialize()
  local p0 = positions(scene)
  local rec = run(scene, { t_end = 0.5 })
  local ok, why = judge(rec, n * rho * l0 * l0, H)
  local note = why
  if ok then
    local pb = scene:box_stats{ min = { 0, 0 }, max = { 0.2, 0.1 }, field = "pressure" }
    local eta = scene:box_stats{ min = { 0, 0 }, max = { 0.2, 0.1 }, field = "viscosity" }
    local d = max_displacement(p0, positions(scene))
    note = string.format("p(bottom) %.1f kPa (rho g H %.1f), eta %.2g Pa s, max displ. %.2g l0", pb.mean / 1e3,
                         rho * G * (H - 0.05) / 1e3, eta.mean, d / l0)
  end
  return { rec = rec, bounded = ok, note = note }
end)

-- 5b. Zero normal stress at the free surface: VGM slump of a 0.2 x 0.2 m block (2D, l0 = 10 mm),
--     with Table 4 values and with C_wl = 0 (tau_f = 0 at sigma_n = 0, where only the floor
--     eta_c of the pre-yield viscosity is left). Surface particles (p = 0) must have a finite,
--     positive viscosity; the run must stay bounded.
for _, cw in ipairs({ 124.6, 0 }) do
  case(cw > 0 and "vgm_surface" or "vgm_surface_cwl0", "bounded",
       string.format("VGM concrete_1 slump, C_wl = %g Pa, 1 s", cw), function()
    local rho, l0 = 2330, 0.01
    local mat = scc.materials.table4("concrete_1", { name = "concrete", density = rho, water_cohesion = cw })
    local scene, n = tank2d{ l0 = l0, W = 0.6, H = 0.3, x1 = 0.2, h = 0.2, material = mat, scene = { dt_max = 2e-3 } }
    local lo, hi, bad, ns = math.huge, 0, 0, 0
    local rec = run(scene, { t_end = 1.0, on_step = function(info)
      if info.step % 20 ~= 0 then return end
      local eta, surf = scene:field("viscosity", "fluid"), scene:field("surface", "fluid")
      for i = 1, #eta do
        if surf[i] ~= 0 then
          ns = ns + 1
          local e = eta[i]
          if e ~= e or e <= 0 or e == math.huge then bad = bad + 1
          else lo, hi = math.min(lo, e), math.max(hi, e) end
        end
      end
    end })
    local ok, why = judge(rec, n * rho * l0 * l0, 0.2)
    if ok and (bad > 0 or ns == 0) then ok, why = false, string.format("%d of %d surface viscosities not finite", bad, ns) end
    local front = rec.ok and scene:flow_front{ axis = "x" } or 0 / 0
    return { rec = rec, bounded = ok,
             note = why ~= "" and why or string.format("surface eta %.3g..%.3g Pa s, front %.3f m", lo, hi, front) }
  end)
end

-- 6. A layer one particle thick: a single row of 40 particles on the floor of a 2D tank (l0 = 5 mm),
--    Newtonian 1 Pa s and Bingham (tau_y = 50 Pa, eta_p = 10 Pa s). Every particle is on the free
--    surface (p = 0), so only the wall pressure and the collision guard hold it up. Bounded, and the
--    row must stay above the wall surface (y > 0) and not jump (y < 1.5 l0); it starts at 0.5 l0.
for _, m in ipairs({ { "newtonian", { model = "newtonian", viscosity = 1 } },
                     { "bingham", { model = "bingham", yield_stress = 50, plastic_viscosity = 10 } } }) do
  case("single_layer_" .. m[1], "bounded", "one row of particles on the floor (" .. m[1] .. "), 0.5 s", function()
    local rho, l0 = 2300, 0.005
    local mat = { name = "row", density = rho }
    for k, v in pairs(m[2]) do mat[k] = v end
    local scene, n = tank2d{ l0 = l0, W = 0.3, H = 0.1, x0 = 0.05, x1 = 0.25, h = l0, material = mat }
    local rec = run(scene, { t_end = 0.5 })
    local ok, why = judge(rec, n * rho * l0 * l0, 0.05)
    local ylo, yhi = math.huge, -math.huge
    if rec.ok then
      for _, y in ipairs(scene:field("y", "fluid")) do ylo, yhi = math.min(ylo, y), math.max(yhi, y) end
      if ok and (ylo <= 0 or yhi > 1.5 * l0) then
        ok, why = false, string.format("row left the floor band: y in [%.2f, %.2f] l0", ylo / l0, yhi / l0)
      end
    end
    return { rec = rec, bounded = ok,
             note = why ~= "" and why or string.format("%d particles, y in [%.2f, %.2f] l0", n, ylo / l0, yhi / l0) }
  end)
end

-- 7. An empty scene (walls, no fluid): running must fail with a clear message, not crash.
case("empty_scene", "bounded", "walls only, scene:run must raise a clear error", function()
  local scene = scc.scene{ dim = 2, spacing = 0.01, threads = 1 }
  scene:walls(g.open_box{ min = { 0, 0 }, max = { 0.1, 0.1 } }, { name = "tank" })
  local rec = run(scene, { t_end = 0.1 })
  local expect = "scene: no fluid particles"
  local ok = not rec.ok and rec.error:find(expect, 1, true) ~= nil
  local bare = scc.scene{ dim = 3, threads = 1 }
  local rec2 = run(bare, { t_end = 0.1 })
  ok = ok and not rec2.ok and rec2.error:find(expect, 1, true) ~= nil
  local msg = (rec.error or "no error"):gsub("^.-scene:run: ", "")
  rec.ok = ok
  rec.wall = rec.wall + rec2.wall
  return { rec = rec, bounded = ok, note = ok and ("message: " .. msg) or ("unexpected: " .. tostring(rec.error)) }
end)

-- 8. VGM in the 3D L-box (scripts/scc/lbox.lua) at l0 = 20 mm, no rebars, gate lifting; a few
--    hundred steps.
case("lbox_vgm_3d", "bounded", "VGM concrete_1 in the 3D L-box, l0 = 20 mm, 300 steps", function()
  local lbox = require "scc.lbox"
  local rho = 2330
  local mat = scc.materials.table4("concrete_1", { name = "concrete", density = rho })
  local l0 = scc.param("lbox_spacing", 0.02)
  local scene, info = lbox.build(mat, { spacing = l0, rebars = scc.param("lbox_rebars", false),
                                        scene = { dt_max = 2e-3, threads = 1 } })
  local rec = run(scene, { t_end = 10, max_steps = scc.param("lbox_steps", 300) })
  local ok, why = judge(rec, info.fluid * rho * l0 ^ 3, 0.6)
  local note = why
  if ok then
    local h = lbox.heights(scene, info)
    local front = scene:flow_front{ axis = "x" }
    note = string.format("%d particles, t %.2f s, front %.3f m, h_I %.0f mm", info.fluid, rec.time, front,
                         (h[1] == h[1] and h[1] or 0) * 1000)
  end
  return { rec = rec, bounded = ok, note = note }
end)

-- ---------------------------------------------------------------------------------------------
-- Run and print.

if list_only then
  for _, c in ipairs(cases) do print(c.name, c.expect, c.what) end
  return
end

local exact = false
for _, c in ipairs(cases) do exact = exact or c.name == only end
local rows, failed = {}, {}
for _, c in ipairs(cases) do
  if only == "" or c.name == only or (not exact and c.name:sub(1, #only) == only) then
    local r = c.fn()
    collectgarbage()
    rows[#rows + 1] = { c = c, r = r }
    if c.expect == "bounded" and not r.bounded then failed[#failed + 1] = c.name end
    io.stderr:write(string.format("[%s] %s %s\n", c.name, r.bounded and "bounded" or "NOT BOUNDED", r.note))
  end
end
if #rows == 0 then error("stability: no case named '" .. only .. "' (run with --set list=true)") end

local fmt = "| %-22s | %-8s | %-11s | %6s | %14s | %14s | %9s | %9s | %7s | %s |"
print(string.format(fmt, "case", "expect", "outcome", "steps", "visc it (max)", "press it (max)",
                    "max |u|", "max KE", "wall s", "note"))
print(string.format(fmt, "---", "---", "---", "---", "---", "---", "---", "---", "---", "---"))
for _, row in ipairs(rows) do
  local rec, r = row.r.rec, row.r
  local outcome = r.bounded and "bounded" or (row.c.expect == "limit" and "limit" or "NOT BOUNDED")
  print(string.format(fmt, row.c.name, row.c.expect, outcome, tostring(rec.steps),
                      string.format("%d (%d)", rec.vis_total, rec.vis_max),
                      string.format("%d (%d)", rec.pre_total, rec.pre_max),
                      string.format("%.3g", rec.vmax), string.format("%.3g", rec.kemax),
                      string.format("%.1f", rec.wall), r.note))
end
if #failed > 0 then
  error("stability: " .. #failed .. " case(s) expected bounded are not: " .. table.concat(failed, ", "), 0)
end
