-- The L-box rest rule as the engine's stop = "steady" (docs/lbox.md, docs/scripting.md): the run
-- stops once, over the last window, the least-squares rates of the watched probe columns (the
-- heights at I-IV and the front) are all below steady_rate. Probe columns that are functions of
-- time stand in for the L-box; the scene is a resting block without gravity, stepped at dt = 10 ms.
local scc = require "scc"
local E = scc.expect

local function scene() return require("testutil").block(scc, { 0, 0 }) end

-- runs to t_end (or steady) with probes front(t) and h1(t) (NaN at II: no concrete there)
local function run(front_of_t, h1_of_t, o, t_end)
  local s = scene()
  local r = s:run{ t_end = t_end, progress = false, stop = "steady", steady_rate = o.speed,
    steady_window = o.window, steady_after = o.after or 0, steady_columns = "h_I,h_II,front",
    probes = { every = 0.1, columns = {
      { "h_I", function(sc) return h1_of_t(sc:time()) end },
      { "h_II", function() return 0 / 0 end },
      { "front", function(sc) return front_of_t(sc:time()) end } } } }
  s:close()
  return r
end

scc.test("a front that advances at 5 mm/s never rests at 1 mm/s", function()
  -- a front that advances at 5 mm/s never rests at 1 mm/s
  do
    local r = run(function(t) return 0.5 + 0.005 * t end, function() return 0.3 end, { speed = 1e-3, window = 2 }, 20)
    E.equal(r.stop_reason, "time", "a 5 mm/s front must not count as rest: " .. r.stop_reason)
    E.that(math.abs(r.steady_rates[3] - 0.005) < 1e-9, "front rate " .. tostring(r.steady_rates[3]))
    E.equal(r.steady_rates[2], 0, "NaN counts as 0")
  end
end)

scc.test("a front that stops at 5 s rests with the first window below 1 mm/s", function()
  -- a front (10 mm/s) that stops at t = 5 s: rest comes with the first window whose least-squares
  -- rate is below 1 mm/s, which may still hold the last few tenths of a second of motion
  do
    local r = run(function(t) return 0.5 + 0.01 * math.min(t, 5) end, function() return 0.3 end,
                  { speed = 1e-3, window = 2 }, 20)
    E.that(r.stop_reason == "steady" and r.time > 6 and r.time < 7.5, "stop at " .. r.time)
    E.that(r.steady_since > 4.5 and r.steady_since < 5.5, "rest since " .. tostring(r.steady_since))
  end
end)

scc.test("a hop of 2.5 mm in a height: at rest once it is far enough back in the window", function()
  -- a hop of 2.5 mm in a height (a particle passing the probe) at t = 3.05 s, watched from 2.5 s: the
  -- least-squares rate of a step H at the fraction f of a window T is 6 H f (1 - f) / T, 1.5 mm/s for
  -- the first window [2.5, 4.5] (f = 0.275): not at rest; at rest once f < 0.157, i.e. from the
  -- window that starts at 2.74 s and ends at 4.74 s. The spread of the values (2.5 mm) alone would
  -- never fall below 2 mm while the hop is in the window.
  do
    local r = run(function() return 0.8 end, function(t) return t < 3.05 and 0.300 or 0.3025 end,
                  { speed = 1e-3, window = 2, after = 2.5 }, 20)
    E.that(r.stop_reason == "steady" and r.time > 4.6 and r.time < 4.9, "stop at " .. r.time)
    E.that(r.steady_since > 2.6 and r.steady_since < 2.9, "rest since " .. tostring(r.steady_since))
  end
end)

scc.test("no decision before `after` + window", function()
  -- nothing before `after`
  do
    local r = run(function() return 0.8 end, function() return 0.3 end, { speed = 1e-3, window = 2, after = 10 }, 11.5)
    E.equal(r.stop_reason, "time", "no decision before `after` + window: " .. r.stop_reason)
  end
end)
