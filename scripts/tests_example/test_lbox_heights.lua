-- Example test suite: the L-box heights of the paper's two concretes stay within bounds.
-- A coarse, short run (2D L-box, 20 mm particles, 3 s: the gate is up after 2.5 s) for each mix,
-- checked against what must hold whatever the mix, so that a broken engine or a mistyped material
-- fails it:
--   - no concrete is lost (the particle count) and it has passed the three rebar rows;
--   - the surface falls from the vertical room to the end (h_I >= h_II >= h_III >= h_IV, to one l0);
--   - h_I is above the mean depth over the box (the concrete has not run level in 3 s) and below
--     the initial 0.6 m; h_IV is above 0 (it got there) and below the mean depth;
--   - the heights hold the concrete's area: the area under h_I..h_IV (zones of 0.25 m) is within
--     25 % of the filled 0.2 m x 0.6 m (what the heights miss: the probes read the highest particle
--     within 1.5 l0, and the surface between them).
-- Run it (a few seconds):  sccflow test scripts/tests_example
-- Copy it as the start of your own suite: one scc.test per check, scc.expect.* inside.
local scc = require "scc"
local lbox = require "scc.lbox"

local l0 = scc.param("spacing", 0.02)  -- m
local t_end = scc.param("t_end", 3)    -- s
-- The paper's concretes No. 1 and No. 2: Table 4 (VGM, wall slip, restraint), Table 2 (density).
local mixes = { { row = "concrete_1", series = 1 }, { row = "concrete_2", series = 2 } }

-- Runs the L-box once per mix; later tests of the same mix reuse the result.
local runs = {}
local function run(mix)
  if runs[mix.row] then return runs[mix.row] end
  local m, wall_slip, restraint = lbox.paper_concrete(mix.series)
  local scene, info = lbox.build(m, { dim = 2, spacing = l0, wall_slip = wall_slip, restraint = restraint,
                                      scene = { dt_max = 2e-3 } })
  local result = scene:run{ t_end = t_end }
  local r = { scene = scene, info = info, result = result, h = lbox.heights(scene, info),
              front = scene:flow_front{ axis = "x", sign = 1 }, fluid = scene:count().fluid }
  runs[mix.row] = r
  return r
end

for _, mix in ipairs(mixes) do
  scc.test(mix.row .. ": runs to t_end, keeps its particles, passes the rebars", function()
    local r = run(mix)
    scc.expect.equal(r.result.stop_reason, "time", "stop reason")
    scc.expect.equal(r.fluid, r.info.fluid, "fluid particles at the end")
    scc.expect.between(r.front, 0.8 + l0, 1.0 + l0, "front (m)")
  end)

  scc.test(mix.row .. ": heights I-IV fall along the box, within bounds", function()
    local r = run(mix)
    local h = r.h
    local mean = 0.2 * 0.6 / 1.0  -- m, the filled area over the 1 m floor
    for k = 1, 4 do scc.expect.that(h[k] == h[k], "no concrete at position " .. k .. " (height NaN)") end
    scc.expect.between(h[1], mean, 0.6, "h_I (m)")
    scc.expect.between(h[4], 0, mean, "h_IV (m)")
    for k = 2, 4 do scc.expect.that(h[k] <= h[k - 1] + l0, ("h at %d above h at %d"):format(k, k - 1)) end
  end)

  scc.test(mix.row .. ": the heights hold the concrete's area", function()
    local r = run(mix)
    local area = 0
    for k = 1, 4 do area = area + 0.25 * r.h[k] end
    scc.expect.near(area, 0.2 * 0.6, 0.25 * 0.2 * 0.6, "area under h_I..h_IV (m^2)")
  end)
end
