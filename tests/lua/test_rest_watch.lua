-- The L-box rest rule (lbox.rest_watch, docs/lbox.md): the flow is at rest when, over the last
-- window, the least-squares rates of the heights at I-IV and of the front are all below the speed.
-- A stand-in scene gives heights and a front as functions of time.
local lbox = require "scc.lbox"

local function fake(front_of_t, h1_of_t)
  local s = { t = 0 }
  function s:surface_height(o)
    if math.abs(o.x - 0.125) < 1e-9 then return h1_of_t(self.t) end
    return 0 / 0  -- no concrete at II-IV
  end
  function s:flow_front() return front_of_t(self.t) end
  return s
end
local info = { options = { dim = 3, spacing = 0.025, positions = { 0.125, 0.375, 0.625, 0.875 } } }

-- runs the watch on a scene stepped by dt; returns the watch and the time it said stop (or nil)
local function run(scene, o, t_end)
  local w = lbox.rest_watch(scene, info, o)
  local dt = 0.01
  for k = 1, math.floor(t_end / dt + 0.5) do
    scene.t = k * dt
    if not w.on_step({ time = scene.t }) then return w, scene.t end
  end
  return w, nil
end

-- a front that advances at 5 mm/s never rests at 1 mm/s
do
  local w, stop = run(fake(function(t) return 0.5 + 0.005 * t end, function() return 0.3 end),
                      { speed = 1e-3, window = 2 }, 20)
  assert(stop == nil, "a 5 mm/s front must not count as rest")
  assert(math.abs(w.rates[5] - 0.005) < 1e-9, "front rate " .. tostring(w.rates[5]))
  assert(math.abs(w.last_rate - 0.005) < 1e-9)
end

-- a front (10 mm/s) that stops at t = 5 s: rest comes with the first window whose least-squares
-- rate is below 1 mm/s, which may still hold the last few tenths of a second of motion
do
  local w, stop = run(fake(function(t) return 0.5 + 0.01 * math.min(t, 5) end, function() return 0.3 end),
                      { speed = 1e-3, window = 2 }, 20)
  assert(stop and stop > 6 and stop < 7.5, "stop at " .. tostring(stop))
  assert(w.rest_since > 4.5 and w.rest_since < 5.5, "rest since " .. tostring(w.rest_since))
  assert(w.last_rate < 1e-3)
end

-- a hop of 2.5 mm in a height (a particle passing the probe) at t = 3.05 s, watched from 2.5 s: the
-- least-squares rate of a step H at the fraction f of a window T is 6 H f (1 - f) / T, 1.5 mm/s for
-- the first window [2.5, 4.5] (f = 0.275): not at rest; at rest once f < 0.157, i.e. from the
-- window that starts at 2.74 s and ends at 4.74 s. The spread of the values (2.5 mm) alone would
-- never fall below 2 mm while the hop is in the window.
do
  local w, stop = run(fake(function() return 0.8 end, function(t) return t < 3.05 and 0.300 or 0.3025 end),
                      { speed = 1e-3, window = 2, after = 2.5 }, 20)
  assert(stop and stop > 4.6 and stop < 4.9, "stop at " .. tostring(stop))
  assert(w.rest_since > 2.6 and w.rest_since < 2.9, "rest since " .. tostring(w.rest_since))
end

-- nothing before `after`
do
  local w = lbox.rest_watch(fake(function() return 0.8 end, function() return 0.3 end), info,
                            { speed = 1e-3, window = 2, after = 10 })
  for k = 1, 500 do assert(w.on_step({ time = k * 0.01 }), "no decision before `after`") end
end
print("ok")
