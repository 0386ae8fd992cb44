-- The filled against the requested volume of the slump cone (scripts/cases/slump_flow.lua) and of
-- the L-box's vertical room at several particle sizes, and what the former fill rule (lattice
-- points at least 0.5 l0 inside the cavity) gave: the table of docs/geometry.md.
--   build/sccflow scripts/tools/fill_volumes.lua --quiet
local scc = require "scc"
local g = scc.geometry

local function litres(v) return v * 1e3 end

print("region       l0 (mm)  particles  filled (L)  requested (L)  diff     former 0.5 l0 margin")
local c = 0.4
local cone = g.frustum{ a = { c, c, 0 }, b = { c, c, 0.3 }, radius_a = 0.1, radius_b = 0.05 }
local formwork = g.formwork{ cavity = { cone }, openings = {
  g.box{ min = { -1, -1, -1 }, max = { 1.8, 1.8, 0 } }, g.box{ min = { -1, -1, 0.3 }, max = { 1.8, 1.8, 1.3 } } } }
for _, l0 in ipairs{ 0.02, 0.014, 0.01, 0.007 } do
  local scene = scc.scene{ dim = 3, spacing = l0 }
  local pts, v = scene:lattice_points(cone, { formwork = formwork })
  -- the former rule on the same points: kept only when 0.5 l0 (less 1e-9 m) inside the cone
  local margin = 0
  for k = 1, #pts, 3 do
    if cone:distance(pts[k], pts[k + 1], pts[k + 2]) >= 0.5 * l0 - 1e-9 then margin = margin + 1 end
  end
  print(("slump cone   %7.0f  %9d  %10.3f  %13.3f  %+5.1f %%  %6d, %.3f L (%+.1f %%)"):format(l0 * 1e3, v.count,
    litres(v.filled), litres(v.requested), 100 * (v.filled / v.requested - 1), margin, litres(margin * l0 ^ 3),
    100 * (margin * l0 ^ 3 / v.requested - 1)))
end
-- The former rule in the L-box: 0.5 l0 inside the cavity (the largest distance to the surface of a
-- cavity solid that holds the point, as the fill measured it) and off the gate.
local function former_margin(pts, cavity, gate, l0)
  local n = 0
  for k = 1, #pts, 3 do
    local x, y, z = pts[k], pts[k + 1], pts[k + 2]
    local depth = -1
    for _, s in ipairs(cavity) do
      if s:contains(x, y, z) then depth = math.max(depth, s:distance(x, y, z)) end
    end
    if depth >= 0.5 * l0 - 1e-9 and gate:distance(x, y, z) >= 0.5 * l0 - 1e-9 then n = n + 1 end
  end
  return n
end
for _, l0 in ipairs{ 0.025, 0.02, 0.014, 0.01 } do
  local lb = g.lbox{ spacing = l0 }
  local scene = scc.scene{ dim = 3, spacing = l0 }
  local pts, v = scene:lattice_points(lb.vertical_room, { formwork = lb.formwork, exclude = { lb.gate } })
  local margin = former_margin(pts, lb.formwork:cavity(), lb.gate, l0)
  print(("L-box room   %7.0f  %9d  %10.3f  %13.3f  %+5.1f %%  %6d, %.3f L (%+.1f %%)"):format(l0 * 1e3, v.count,
    litres(v.filled), litres(v.requested), 100 * (v.filled / v.requested - 1), margin, litres(margin * l0 ^ 3),
    100 * (margin * l0 ^ 3 / v.requested - 1)))
end
