-- A coarse 2D L-box (SPMP, VGM concrete No. 1, wall slip, rebar restraint) run for 1.5 s of the
-- gate lift: the concrete must pass under the gate and the first rebar, keep its particles, and
-- stand higher in the vertical room than downstream.
local scc = require "scc"
local lbox = require "scc.lbox"
local E = scc.expect

scc.test("lbox.paper_concrete: Tables 2 and 4 of concretes No. 1 and No. 2, new tables each call", function()
  -- the paper's values, written out here on purpose: this is where they are checked
  local want = {
    { name = "concrete_1", density = 2300, basic_viscosity = 700, contact_angle = 0.61, tau_sy = 148, eta_s = 4.36,
      a = 1090, b = 1180, gamma_f = 0.76 },
    { name = "concrete_2", density = 1876, basic_viscosity = 430, contact_angle = 0.20, tau_sy = 145, eta_s = 4.36,
      a = 1100, b = 1200, gamma_f = 0.38 },
  }
  for series, w in ipairs(want) do
    local m, slip, r = lbox.paper_concrete(series)
    local what = "series " .. series .. ": "
    E.equal(m.model, "vgm", what .. "model")
    for _, k in ipairs{ "name", "density", "basic_viscosity", "contact_angle" } do E.equal(m[k], w[k], what .. k) end
    E.equal(slip.tau_sy, w.tau_sy, what .. "tau_sy")
    E.equal(slip.eta_s, w.eta_s, what .. "eta_s")
    for _, k in ipairs{ "a", "b", "gamma_f" } do E.equal(r[k], w[k], what .. k) end
  end
  local m1, s1, r1 = lbox.paper_concrete(1)
  m1.density, s1.tau_sy, r1.a = 1, 2, 3
  local m2, s2, r2 = lbox.paper_concrete(1)
  E.equal(m2.density, 2300, "density after a caller changed its copy")
  E.equal(s2.tau_sy, 148, "tau_sy after a caller changed its copy")
  E.equal(r2.a, 1090, "a after a caller changed its copy")
  E.error(function() lbox.paper_concrete(3) end, "lbox.paper_concrete: series: expected 1 or 2, got 3", "series 3")
end)

scc.test("a coarse 2D L-box passes the gate and the first rebar in 1.5 s", function()
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  local scene, info = lbox.build(m, { dim = 2, spacing = 0.01, wall_slip = wall_slip, restraint = restraint,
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
