-- A suite with a failing expectation, run by tests/lua/test_suite_runner.lua through `sccflow test`:
-- the run must print one line per test, the failure with its message and place, and exit 1.
local scc = require "scc"

scc.test("a scene runs two steps", function()
  local s = scc.scene{ dim = 2, spacing = 0.01 }
  s:material{ name = "water" }
  s:add_particles("water", { 0.005, 0.005, 0.015, 0.005 })
  local r = s:run{ t_end = 1, max_steps = 2, progress = false }
  scc.expect.equal(r.steps, 2, "steps")
end)

scc.test("free fall is slower than it is", function()
  local g, t = 9.81, 0.5
  scc.expect.near(0.5 * g * t * t, 1.0, 0.01, "fall height (m)")   -- 1.22625 m: fails
end)

scc.test("a bad scene is an error", function()
  scc.expect.error(function() scc.scene{ spacing = -1 } end, "spacing: expected > 0", "scc.scene")
end)
