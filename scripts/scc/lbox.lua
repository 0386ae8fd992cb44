-- The paper's L-box with rebars (section 3.3), shared by the L-box cases.
--
-- What the paper's missing Fig. 9 would have given is chosen here, each as a named parameter that a
-- case may override (docs/lbox.md gives the reasons):
--   h_room        0.2 m    height of the horizontal room and of the gate opening; open top
--   rows_x        0.4, 0.6, 0.8 m  the three rebar rows, 200 mm apart, the last 200 mm before the end
--   bars          vertical round bars, 10 mm, floor to h_room, 3 per row, 42.5 mm clear
--                 (4 x 42.5 + 3 x 10 = 200 mm: gaps wall-bar-bar-bar-wall are all 42.5 mm)
--   positions     heights I-IV at x = 0.125, 0.375, 0.625, 0.875 m on the centre line y = 0.1 m
--   zones         A-D: x in [0, .25], [.25, .5], [.5, .75], [.75, 1.0] m (the vertical room is in A);
--                 upper/lower layer split at half the zone's mean surface height
--   gate          lifted linearly by `gate_lift` = 0.2 m within `gate_time` = 2.5 s, from `gate_start`
--                 = 0 s (a staged case lets the concrete rest first: scripts/cases/lbox_staged.lua)
--   restraint     Eq. 17 acts within reach = r + clear/2 = 26.25 mm of a bar axis: the whole gap
local scc = require "scc"

local M = {}

M.defaults = {
  dim = 3,
  spacing = 0.010,          -- m, the paper's 10 mm particles
  h_room = 0.2,             -- m (see docs/lbox.md: 0.15 overflowed)
  horizontal_top = false,
  rows_x = {0.4, 0.6, 0.8}, -- m
  bar_diameter = 0.010,     -- m
  bar_clear = 0.0425,       -- m
  bars_per_row = 3,
  rebars = true,
  positions = {0.125, 0.375, 0.625, 0.875},  -- m, I-IV
  zones = {{0.0, 0.25}, {0.25, 0.5}, {0.5, 0.75}, {0.75, 1.0}},  -- m, A-D
  gate_lift = 0.2,          -- m
  gate_time = 2.5,          -- s
  gate_start = 0.0,         -- s, the gate is lifted from this time on
  wall_slip = nil,          -- nil: no slip; or {tau_sy =, eta_s =} (Eq. 18)
  bar_slip = nil,
  restraint = nil,          -- nil: none; or {a =, b =, gamma_f =} (Eq. 17)
}

local function merged(opts)
  local o = {}
  for k, v in pairs(M.defaults) do o[k] = v end
  for k, v in pairs(opts or {}) do
    if M.defaults[k] == nil and k ~= "wall_slip" and k ~= "bar_slip" and k ~= "restraint"
       and k ~= "scene" and k ~= "fill" then
      error("lbox: unknown option '" .. tostring(k) .. "'", 3)
    end
    o[k] = v
  end
  return o
end

-- The paper's concrete No. `series` (1: crushed stone, 2: LCA) for SPMP, as three new tables (the
-- caller may change them):
--   material   scc.materials.table4("concrete_<series>") with name = "concrete_<series>" and
--              density; the VGM constants are the engine's Table 4 row (vgm_table4)
--   wall_slip  {tau_sy =, eta_s =} of Eq. 18, for lbox.build's wall_slip or a wall's slip
--   restraint  {a =, b =, gamma_f =} of Eq. 17: scc.materials.restraint (the engine's Table 4 row,
--              rebar_restraint_table)
-- The numbers the engine does not hold, from the paper's tables (../shared/reference/tables/):
--   density    Table 2, concrete_density_kg_m3: 2300 (No. 1), 1876 (No. 2) kg/m^3
--   tau_sy     Table 4, tau_sy_pa: 148 (No. 1), 145 (No. 2) Pa
--   eta_s      Table 4, eta_s_pa_s: 4.36 Pa s (both)
local PAPER_CONCRETE = {
  [1] = { row = "concrete_1", density = 2300, tau_sy = 148, eta_s = 4.36 },
  [2] = { row = "concrete_2", density = 1876, tau_sy = 145, eta_s = 4.36 },
}
function M.paper_concrete(series)
  local c = PAPER_CONCRETE[series]
  if not c then error("lbox.paper_concrete: series: expected 1 or 2, got " .. tostring(series), 2) end
  local material = scc.materials.table4(c.row)
  material.name, material.density = c.row, c.density
  return material, { tau_sy = c.tau_sy, eta_s = c.eta_s }, scc.materials.restraint(c.row)
end

-- Builds the scene: walls, gate, rebars, and `material` filling the vertical room.
-- Returns scene and a table with the geometry and the probes. With opts.fill = function(scene,
-- region, lattice_opts) -> count, that function fills the vertical room instead (two-phase
-- concrete, lib.concrete: it defines its own materials; `material` is then nil) with
-- lattice_opts = {formwork =, exclude =, bars =} for scene:lattice_points.
function M.build(material, opts)
  local o = merged(opts)
  local l0 = o.spacing
  local scene_def = { dim = o.dim, spacing = l0 }
  for k, v in pairs(o.scene or {}) do scene_def[k] = v end
  local scene = scc.scene(scene_def)
  local box = scc.geometry.lbox{ dim = o.dim, spacing = l0, h_room = o.h_room, horizontal_top = o.horizontal_top }
  scene:walls(box.formwork, { name = "formwork", slip = o.wall_slip or "no_slip" })
  -- In 3D the gate's side faces lie against the side walls: not surfaces (covered), so that the
  -- gate's particles next to the side walls face the fluid, not the wall (docs/geometry.md).
  scene:solid_wall(box.gate, { name = "gate", slip = o.wall_slip or "no_slip", hidden_region = box.gate_slot,
                               covered = o.dim == 3 and { "-y", "+y" } or nil })
  local lift, T, t0 = o.gate_lift, o.gate_time, o.gate_start
  scene:moving_wall("gate", { displacement = function(t)
    local z = lift * math.min(math.max(t - t0, 0.0) / T, 1.0)
    if o.dim == 3 then return 0, 0, z else return 0, z end
  end })
  local bars
  if o.rebars then
    if o.dim == 3 then
      bars = scc.geometry.rebar_rows{ axis = "z", along = "y", count = o.bars_per_row, diameter = o.bar_diameter,
                                      clear_spacing = o.bar_clear, center = 0.1, from = 0, to = o.h_room, rows = o.rows_x }
    else
      -- 2D: one bar of each row crosses the plane (a disc); the clear gap is kept above it.
      local list = {}
      for _, x in ipairs(o.rows_x) do
        list[#list + 1] = scc.geometry.bar{ center = { x, o.h_room - o.bar_clear - o.bar_diameter / 2 }, radius = o.bar_diameter / 2 }
      end
      bars = list
    end
    local r
    if o.restraint then
      r = { a = o.restraint.a, b = o.restraint.b, gamma_f = o.restraint.gamma_f,
            reach = o.bar_diameter / 2 + o.bar_clear / 2 }
    end
    scene:rebars(bars, { name = "rebars", slip = o.bar_slip or "no_slip", restraint = r })
  end
  local mat, n
  local lattice = { formwork = box.formwork, exclude = { box.gate }, bars = bars }
  if o.fill then
    n = o.fill(scene, box.vertical_room, lattice)
  else
    mat = scene:material(material)
    n = scene:fill(box.vertical_room, mat, lattice)
  end
  local info = { box = box, bars = bars, options = o, fluid = n, material = mat }
  return scene, info
end

-- Surface heights at I-IV (m above the floor), NaN where no concrete is.
function M.heights(scene, info)
  local o, h = info.options, {}
  local r = o.spacing * 1.5
  for k, x in ipairs(o.positions) do
    if o.dim == 3 then h[k] = scene:surface_height{ x = x, y = 0.1, radius = r }
    else h[k] = scene:surface_height{ x = x, radius = r } end
  end
  return h
end

-- A length (m, or a speed in m/s) as printed text in mm (mm/s), format fmt ("%.1f"); "--" for
-- a value that is not there (nil, or NaN: a probe with no concrete at it yet).
function M.mm_text(x, fmt)
  if x == nil or x ~= x then return "--" end
  return string.format(fmt or "%.1f", x * 1000)
end

-- The heights of M.heights as printed text, mm: "I 265.3  II 208.2  III 80.3  IV --".
function M.heights_text(h)
  local out = {}
  for k, name in ipairs({ "I", "II", "III", "IV" }) do out[k] = name .. " " .. M.mm_text(h[k]) end
  return table.concat(out, "  ")
end

-- Per zone: particle count in the upper and lower layer (split at half the zone's mean height),
-- and the mean of `field` there. For SPMP the counts show where the concrete went; with CA
-- particles (DPMP) the same probe per material gives the CA fraction.
function M.zones(scene, info, material)
  local o, out = info.options, {}
  local up = o.dim == 3 and 3 or 2
  for k, z in ipairs(o.zones) do
    local x0, x1 = z[1], z[2]
    local lo, hi = { x0, -1, -1 }, { x1, 1, 1 }
    if o.dim == 2 then lo, hi = { x0, -1, -1 }, { x1, 2, 1 } else hi = { x1, 1, 2 } end
    local xs = (x0 + x1) / 2
    local H = (o.dim == 3) and scene:surface_height{ x = xs, y = 0.1, radius = (x1 - x0) / 2 }
                            or scene:surface_height{ x = xs, radius = (x1 - x0) / 2 }
    if H ~= H then H = 0 end
    local split = H / 2
    local lower_hi, upper_lo = { hi[1], hi[2], hi[3] }, { lo[1], lo[2], lo[3] }
    lower_hi[up] = split
    upper_lo[up] = split
    local lower = scene:box_stats{ min = lo, max = lower_hi, field = "count", material = material }
    local upper = scene:box_stats{ min = upper_lo, max = hi, field = "count", material = material }
    out[k] = { name = string.char(64 + k), height = H, lower = lower.count, upper = upper.count }
  end
  return out
end

-- The state of the flow: how many concrete particles are in the viscoplastic branch of their law
-- (above the failure stress; the rest creep on the pre-yield branch), and the largest speed.
function M.flow_state(scene)
  local yielded, vmax = 0, 0
  for _, b in ipairs(scene:field("branch", "fluid")) do
    if b == 2 then yielded = yielded + 1 end
  end
  for _, v in ipairs(scene:field("velocity", "fluid")) do
    vmax = math.max(vmax, math.sqrt(v[1] * v[1] + v[2] * v[2] + (v[3] or 0) ^ 2))
  end
  return { yielded = yielded, max_speed = vmax }
end


-- Eq. 19: R_e = sqrt(sum_i (H_s^i - H_t^i)^2 / 4) over I-IV, in the unit of the heights given.
function M.height_deviation(simulated, reference)
  local sum, n = 0, 0
  for i = 1, 4 do
    local d = simulated[i] - reference[i]
    if d ~= d then d = reference[i] end  -- no concrete at a position: the whole reference height
    sum, n = sum + d * d, n + 1
  end
  return math.sqrt(sum / n)
end

return M
