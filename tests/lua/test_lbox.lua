-- A coarse 2D L-box (SPMP, VGM concrete No. 1, wall slip, rebar restraint) run for 1.5 s of the
-- gate lift: the concrete must pass under the gate and the first rebar, keep its particles, and
-- stand higher in the vertical room than downstream.
local scc = require "scc"
local lbox = require "scc.lbox"
local E = scc.expect

scc.test("a coarse 2D L-box passes the gate and the first rebar in 1.5 s", function()
  local m = scc.materials.table4("concrete_1")
  m.name, m.density = "concrete_1", 2300
  local scene, info = lbox.build(m, { dim = 2, spacing = 0.01,
    wall_slip = { tau_sy = 148, eta_s = 4.36 }, restraint = { a = 1090, b = 1180, gamma_f = 0.76 },
    scene = { dt_max = 2e-3 } })
  E.equal(info.fluid, 1200, "2D vertical room at 10 mm holds 20 x 60 particles, got " .. info.fluid)
  local r = scene:run{ t_end = 1.5, progress = false }
  E.equal(r.stop_reason, "time", r.stop_reason)
  local c = scene:count()
  E.equal(c.fluid, 1200, "particles lost: " .. tostring(c.fluid))
  local front = scene:flow_front{ axis = "x", sign = 1 }
  print(("t = %.2f s, %d steps, front at x = %.3f m"):format(r.time, r.steps, front))
  E.that(front > 0.25, "the concrete did not pass under the gate: front at " .. front)
  local h = lbox.heights(scene, info)
  print(("heights I %.3f II %s"):format(h[1], tostring(h[2])))
  E.that(h[1] < 0.6 and h[1] > 0.2, "vertical-room height " .. h[1])
  E.that(h[2] ~= h[2] or h[2] < h[1], "downstream higher than the vertical room")
  local ps = scene:field("pressure")
  local vmax = 0
  for _, v in ipairs(scene:field("speed") or {}) do vmax = math.max(vmax, v) end
  E.that(vmax < 3, "speed out of bounds: " .. vmax)
  E.that(#ps > 0)
end)
