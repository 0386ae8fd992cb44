-- The viscosity at the new velocity (docs/method.md, "Viscosity at the new velocity"): on the
-- coarse 2D L-box (l0 = 20 mm, concrete No. 1, wall slip, rebar restraint, gate lifted in 2.5 s)
-- adaptive Picard passes on the viscosity bring h_I at t = 2 s at dt_max = 2 ms close to the
-- small-step result (0.5 ms with the passes), much closer than the lagged viscosity does
-- (docs/benchmarks.md: 344.6 and 313.9 mm against 349.7 mm). 15-20 s on one thread.
local scc = require "scc"
local lbox = require "scc.lbox"
local E = scc.expect

local function h_I(dt, options)
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  local opts = { dt_max = dt, courant = 0.2, threads = 1 }
  for k, v in pairs(options) do opts[k] = v end
  local scene, info = lbox.build(m, { dim = 2, spacing = 0.02, wall_slip = wall_slip, restraint = restraint,
                                      gate_time = 2.5, scene = opts })
  local r = scene:run{ t_end = 2, progress = false }
  local h = lbox.heights(scene, info)[1]
  scene:close()
  return h, r.viscosity_iterations / r.steps
end

scc.test("Picard passes on the viscosity: the L-box at 2 ms nearer the small-step result than lagged", function()
  local picard = { viscosity_passes = 5, viscosity_pass_change = 0.05, viscosity_pass_tolerance = 1e-3 }
  local ref = h_I(0.0005, picard)
  local lagged, it_lagged = h_I(0.002, {})
  local passes, it_passes = h_I(0.002, picard)
  local e_lagged, e_passes = math.abs(lagged - ref), math.abs(passes - ref)
  print(("h_I at 2 s: reference (0.5 ms, passes) %.1f mm; 2 ms lagged %.1f (off by %.1f), with passes %.1f (off by %.1f); viscous iterations per step %.1f / %.1f")
        :format(ref * 1e3, lagged * 1e3, e_lagged * 1e3, passes * 1e3, e_passes * 1e3, it_lagged, it_passes))
  E.that(e_passes < 0.5 * e_lagged, ("the passes should at least halve the 2 ms error: %.1f mm against %.1f"):format(e_passes * 1e3, e_lagged * 1e3))
  E.that(it_passes > it_lagged, "the passes should cost viscous iterations")
end)

scc.test("viscosity_rate and the Picard options are checked", function()
  local function bad(opts, what)
    local ok, err = pcall(scc.scene, opts)
    E.that(not ok and tostring(err):find(what, 1, true), what .. ": " .. tostring(err))
  end
  bad({ dim = 2, viscosity_rate = "newton" }, "viscosity_rate")
  bad({ dim = 2, viscosity_passes = 0 }, "viscosity_passes")
  bad({ dim = 2, viscosity_pass_tolerance = 0.5 }, "viscosity_pass_tolerance")
  bad({ dim = 2, viscosity_pass_change = -1 }, "viscosity_pass_change")
end)
