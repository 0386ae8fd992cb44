-- The yield-stress rest rule, stop = "still" (docs/scripting.md, "When has a flow stopped?"):
-- windows of still_window follow each other from rest_min_time; a window is at rest when no fluid
-- particle moved more than still_displacement (in l0) over it and at most still_yielded of the
-- yield-stress fluid is on its yielded branch at its end.
local scc = require "scc"
local V = require "scc.validation"
local E = scc.expect

-- A 4 x 4 block of 10 mm particles without walls, stepped at dt = 10 ms.
local function block(gravity) return require("testutil").block(scc, gravity) end

scc.test("a resting block is still at the end of its first window", function()
  local s = block({ 0, 0 })
  local r = s:run{ t_end = 5, progress = false, stop = "still", still_window = 0.5, rest_min_time = 0.2 }
  s:close()
  E.equal(r.stop_reason, "still", "stop reason")
  -- the first window starts at the first step at or after rest_min_time (0.2 s) and ends 0.5 s later
  E.between(r.still_since, 0.2, 0.21, "still since (s)")
  E.between(r.time, 0.7, 0.71, "stopped at (s)")
  E.that(r.still_displacement < 1e-6, "largest displacement " .. tostring(r.still_displacement) .. " l0")
  E.equal(r.still_yielded, 0, "no yield-stress fluid: yielded share 0")
end)

scc.test("a falling block is never still; with a loose enough displacement it is", function()
  local s = block(nil)  -- 2D default gravity
  local r = s:run{ t_end = 1, progress = false, stop = "still", still_window = 0.25 }
  s:close()
  E.equal(r.stop_reason, "time", "a block in free fall is not at rest")
  -- the last window judged, [a, a + 0.25 (+ up to a step)]: 0.5 g ((a + 0.25)^2 - a^2) in l0
  local a = r.still_since
  local fall = 0.5 * 9.81 * ((a + 0.25) ^ 2 - a ^ 2) / 0.01
  E.between(r.still_displacement, fall, 1.05 * fall, "free-fall displacement over the last window (l0)")
  s = block(nil)
  r = s:run{ t_end = 1, progress = false, stop = "still", still_window = 0.25, still_displacement = 1e6 }
  s:close()
  E.equal(r.stop_reason, "still", "below a displacement of 1e6 l0 it counts as still")
  E.between(r.time, 0.25, 0.27, "stopped at (s)")
end)

scc.test("yielded Bingham fluid is not still, whatever its displacement", function()
  -- a periodic channel driven by a body force: a Bingham fluid with a small yield stress flows,
  -- sheared across the channel, so most of it is yielded
  local H = 0.02
  local function channel()
    return V.channel{ scc = scc, height = H, ny = 8, nx = 12, body_force = { 5, 0 }, dt_max = 2e-3,
      material = { name = "b", density = 1000, model = "bingham", yield_stress = 1,
                   plastic_viscosity = 1, preyield_viscosity = 1000 } }
  end
  local s = channel()
  local r = s:run{ t_end = 0.4, progress = false, stop = "still", still_window = 0.1, still_displacement = 1e6 }
  s:close()
  E.equal(r.stop_reason, "time", "a yielded flow is not at rest")
  E.that(r.still_yielded > 0.5, "yielded share " .. tostring(r.still_yielded))
  s = channel()
  r = s:run{ t_end = 0.4, progress = false, stop = "still", still_window = 0.1, still_displacement = 1e6,
             still_yielded = 1 }
  s:close()
  E.equal(r.stop_reason, "still", "with every share allowed it is")
end)

scc.test("bad thresholds are refused with the key's name", function()
  local s = block({ 0, 0 })
  local ok, err = pcall(function() return s:run{ t_end = 1, progress = false, stop = "still", still_window = 0 } end)
  E.that(not ok and tostring(err):find("still_window"), "error names still_window: " .. tostring(err))
  ok, err = pcall(function() return s:run{ t_end = 1, progress = false, stop = "still", still_yielded = -1 } end)
  E.that(not ok and tostring(err):find("still_yielded"), "error names still_yielded: " .. tostring(err))
  s:close()
end)

scc.test("a run continued from a checkpoint stops where the uninterrupted run does", function()
  -- a resting block whose first rest window (0.2-0.7 s) is cut by a checkpoint at 0.4 s and a
  -- kill at 0.45 s (an error in the step callback): the restart must carry the window's start and
  -- its anchor positions
  local file = os.tmpname()
  local opts = { t_end = 5, progress = false, stop = "still", still_window = 0.5, rest_min_time = 0.2 }
  local s = block({ 0, 0 })
  local whole = s:run(opts)
  s:close()
  -- the same run killed after 0.45 s (in its first window), its checkpoint at 0.4 s
  s = block({ 0, 0 })
  local cut = {}
  for k, v in pairs(opts) do cut[k] = v end
  cut.checkpoint = { file = file, every = 0.4 }
  cut.on_step = function(info) if info.time > 0.45 then error("killed at " .. info.time) end end
  E.that(not pcall(function() return s:run(cut) end), "the cut run must end with its error")
  s:close()
  s = block({ 0, 0 })
  local again = {}
  for k, v in pairs(opts) do again[k] = v end
  again.restart = file
  local cont = s:run(again)
  s:close()
  os.remove(file)
  E.equal(cont.stop_reason, "still", "stop reason after the restart")
  E.near(cont.time, whole.time, 1e-12, "stop time after the restart (s)")
  E.near(cont.still_since, whole.still_since, 1e-12, "window start after the restart (s)")
end)
