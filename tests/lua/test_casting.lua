-- Casting through Lua: scene:inlet (a hose whose position and rate are Lua functions of time),
-- scene:outlet, scene:remove_wall, scene:set_inlet between stages, one HDF5 sequence over the stages
-- (append) whose XDMF lists every frame, the scc.casting probes, a restart inside the second stage
-- that ends bit-identical, and the errors on bad input with their messages.
local scc = require "scc"
local casting = require "scc.casting"
local g = scc.geometry

local function fails(fn, expected)
  local ok, err = pcall(fn)
  assert(not ok, expected .. ": expected an error, got none")
  assert(tostring(err):find(expected, 1, true), ("error %q does not contain %q"):format(tostring(err), expected))
end

local dir = os.tmpname() .. "_casting"
os.execute(("mkdir -p %q"):format(dir))

local function base()
  local scene = scc.scene{ dim = 2, spacing = 0.01, threads = 1, dt_max = 0.002 }
  local tank = g.open_box{ min = { 0, 0 }, max = { 0.3, 0.3 } }
  scene:walls(tank, { name = "tank" })
  scene:solid_wall(g.box{ min = { 0.15, 0 }, max = { 0.16, 0.12 } }, { name = "gate", layers = 1 })
  local m = scene:material{ name = "paste", density = 2000, model = "newtonian", viscosity = 1 }
  scene:material{ name = "second", density = 2000, model = "newtonian", viscosity = 1 }
  return scene, tank, m
end

-- ---- errors -------------------------------------------------------------------------------------
do
  local scene, tank, m = base()
  scene:fill(g.box{ min = { 0, 0 }, max = { 0.15, 0.05 } }, m, { formwork = tank })
  scene:initialize()
  fails(function() scene:inlet{ material = m, position = { 0.5, 0.2 }, rate = 1 } end, "lies outside the formwork")
  fails(function() scene:inlet{ material = m, position = { 0.05, 0.012 }, rate = 1, unit = "L/s" } end,
        "points into wall 'tank'")
  fails(function() scene:inlet{ material = m, position = { 0.135, 0.05 }, direction = { 1, 0 }, radius = 0.01, rate = 0.5,
                                unit = "L/s" } end, "points into wall 'gate'")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = -1 } end, "scene:inlet: rate: expected >= 0, got -1")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 0 / 0 } end, "scene:inlet: rate: expected >= 0")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 1, unit = "gal/s" } end,
        "unit: expected one of")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 1, speed = -1 } end, "speed: expected >= 0")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 1 } end, "layers of particles per step")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 20, unit = "L/s", speed = 0.1 } end,
        "needs an exit speed of at least")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 1, radius = 0.001 } end, "radius: expected >= l0/2 = 0.005 m, got 0.001")
  fails(function() scene:inlet{ material = m, position = { 0.2, 0.2 }, rate = 1, colour = "red" } end, "unknown key 'colour'")
  fails(function() scene:inlet{ position = { 0.2, 0.2 }, rate = 1 } end, "scene:inlet: material: expected")
  fails(function() scene:outlet{ min = { 0.2, 0.2 }, max = { 0.1, 0.3 } } end, "min < max")
  fails(function() scene:set_inlet("nozzle", { rate = 1 }) end, "expected an inlet defined with scene:inlet, got 'nozzle'")
  local hose = scene:inlet{ name = "hose", material = m, position = { 0.22, 0.25 }, rate = 2, unit = "L/s" }
  assert(tostring(hose) == "scc.inlet(hose)" and hose.name == "hose")
  fails(function() scene:inlet{ name = "hose", material = m, position = { 0.22, 0.25 }, rate = 2, unit = "L/s" } end,
        "already defined")
  -- changes while a run is going
  fails(function() scene:run{ t_end = 0.01, progress = false,
                              on_step = function() scene:set_inlet(hose, { rate = 0 }) end } end, "not allowed while the scene is running")
  fails(function() scene:run{ t_end = 0.02, progress = false,
                              on_step = function() scene:remove_wall("gate") end } end, "not allowed while the scene is running")
  fails(function() scene:remove_wall("door") end, "got 'door'")
  fails(function() scene:run{ t_end = 0.03, progress = false, append = true, output = dir .. "/x.h5" } end,
        "run.append: the scene's previous run wrote no output file")
end

-- ---- a staged sequence ----------------------------------------------------------------------------
-- stage 1 "rest": fluid behind the gate, the hose off; stage 2 "open": the gate taken away, the hose
-- moves and pours; stage 3 "second": the hose pours the second material, an outlet drains a corner.
-- stop_at: the second stage fails (as a kill would stop it) after that time; restart: a checkpoint.
local function sequence(stop_at, restart)
  local scene, tank, m = base()
  local n1 = scene:fill(g.box{ min = { 0, 0 }, max = { 0.15, 0.08 } }, m, { formwork = tank })
  local hose = scene:inlet{ name = "hose", material = m, radius = 0.02, rate = 40, unit = "L/s", on = false,
                            position = function(t) return 0.2 + 0.3 * (t - 0.04), 0.25 end }
  local whole = casting.region(scene, g.box{ min = { 0, 0 }, max = { 0.3, 0.1 } }, { formwork = tank, name = "low" })
  local probes = { every = 0.01, columns = casting.columns(casting.volumes(), whole:columns(),
                                                           casting.levels{ { x = 0.05, name = "a" }, { x = 0.25, name = "b" } }) }
  local out = dir .. "/seq.h5"
  local ck = { file = dir .. "/seq.ckpt.h5", every = 0.01 }
  local r1 = scene:run{ t_end = 0.04, progress = false, output = out, every = 0.01, stage = "rest", checkpoint = ck,
                        restart = restart, probes = probes }
  assert(scene:remove_wall("gate", { release = true }) >= 0)
  scene:set_inlet(hose, { on = true })
  local r2 = { pcall(scene.run, scene, { t_end = 0.1, progress = false, output = out, every = 0.01, stage = "open",
                                        append = true, checkpoint = ck, probes = probes,
                                        on_step = function(info) if stop_at and info.time > stop_at then error("stopped") end end }) }
  if not r2[1] then return nil, r2[2] end
  scene:set_inlet("hose", { material = "second", rate = function(t) return t < 0.13 and 40 or 0 end, unit = "L/s" })
  scene:outlet{ name = "corner", min = { 0, 0 }, max = { 0.03, 0.02 } }
  local r3 = scene:run{ t_end = 0.16, progress = false, output = out, every = 0.01, stage = "second", append = true,
                        checkpoint = ck, probes = probes }
  return scene, { n1 = n1, r1 = r1, r2 = r2[2], r3 = r3, whole = whole }
end

local ref, info = sequence()
local c = ref:casting()
assert(c.inlets.hose.particles > 20, "poured " .. c.inlets.hose.particles)
assert(c.inlets.hose.asked - c.poured < 0.0004 + 1e-12, "owed more than a layer: " .. (c.inlets.hose.asked - c.poured))
assert(math.abs(c.inlets.hose.asked - 0.04 * 0.09) < 0.04 * 0.003, "asked " .. c.inlets.hose.asked)
assert(c.outlets.corner.particles > 0, "the corner drained nothing")
assert(ref:count().fluid == info.n1 + c.inlets.hose.particles - c.outlets.corner.particles)
assert(math.abs(c.in_place - ref:count().fluid * 1e-4) < 1e-12)
assert(info.r1.stage == "rest" and info.r2.stage == "open" and info.r3.stage == "second")
assert(info.r2.poured + info.r3.poured == c.inlets.hose.particles and info.r3.drained == c.outlets.corner.particles)
local second = 0
for _, mat in ipairs(ref:field("material", "fluid")) do if mat == 1 then second = second + 1 end end
assert(second > 0, "no particle of the second material")
-- probes followed the cast
local p = info.r3.probes
assert(p.poured[#p.poured] == c.poured)
local t_low = casting.fill_time(info.r3, "low_filled", 0.5)
assert(t_low == nil or t_low > 0.04)
assert(info.whole:unfilled(ref) >= 0 and info.whole:unfilled(ref) <= info.whole.volume)
assert(p.level_a[1] > 0.07 and p.level_a[1] < 0.1, "level at a: " .. p.level_a[1])

-- the sequence's XDMF lists every frame of the HDF5 file, with changing particle counts
local xmf = assert(io.open(dir .. "/seq.xmf")):read("a")
local frames, counts, times = 0, {}, {}
for n in xmf:gmatch('NumberOfElements="(%d+)"') do frames = frames + 1; counts[n] = true end
for t in xmf:gmatch('<Time Value="([^"]+)"') do times[#times + 1] = tonumber(t) end
assert(frames == info.r3.frames, ("xmf frames %d, run frames %d"):format(frames, info.r3.frames))
for k = 2, #times do assert(times[k] > times[k - 1], "frame times not increasing at " .. k) end
local distinct = 0
for _ in pairs(counts) do distinct = distinct + 1 end
assert(distinct >= 3, "particle count changed " .. distinct .. " times")
-- and the HDF5 library (h5py, when there) reads every frame and the stage names
local py = "/usr/bin/python3"
if os.execute(py .. " -c 'import h5py' 2>/dev/null") then
  local cmd = py .. [[ -c "
import h5py, sys
f = h5py.File(sys.argv[1], 'r')
n = sum(f['frames'][k]['position'].shape[0] > 0 for k in f['frames'])
print(n, ','.join(f['meta/stages'][k].attrs['name'] for k in sorted(f['meta/stages'])))
" ]] .. dir .. "/seq.h5"
  local h = io.popen(cmd)
  local line = h:read("l")
  h:close()
  assert(line == info.r3.frames .. " rest,open,second", "h5py read: " .. tostring(line))
  print("test_casting: h5py read " .. line)
end

-- a wall of bars taken away takes its restraint (Eq. 17) with it: a scene whose restrained bars
-- were removed runs as the one whose bars had none, bit for bit; with the bars in place the
-- restraint changes the normal stress (so the comparison can fail)
do
  local function bars(restraint, remove)
    local s = scc.scene{ dim = 2, spacing = 0.01, threads = 1, dt_max = 0.002 }
    local tank = g.open_box{ min = { 0, 0 }, max = { 0.12, 0.1 } }
    s:walls(tank, { name = "tank", slip = { tau_sy = 148, eta_s = 4.36 } })
    local bar = g.bar{ center = { 0.06, 0.03 }, radius = 0.003 }
    s:rebars(bar, { name = "bar", restraint = restraint and scc.materials.restraint("concrete_1") or nil })
    local c = scc.materials.table4("concrete_1")
    c.name = "concrete"
    local m = s:material(c)
    s:fill(g.box{ min = { 0, 0 }, max = { 0.12, 0.06 } }, m, { formwork = tank, bars = { bar } })
    if remove == "before" then s:remove_wall("bar", { release = true }) end
    s:run{ t_end = 0.02, progress = false }
    if remove == "between" then s:remove_wall("bar", { release = true }) end
    s:run{ t_end = 0.06, progress = false }
    return s
  end
  local function same(a, b, name)
    local x, y = a:field(name, "fluid", { flat = true }), b:field(name, "fluid", { flat = true })
    if #x ~= #y then return false end
    for k = 1, #x do if x[k] ~= y[k] then return false end end
    return true
  end
  assert(not same(bars(true), bars(false), "normal_stress"), "the restraint did not act on the bars in place")
  local gone, none = bars(true, "before"), bars(false, "before")
  for _, f in ipairs({ "normal_stress", "velocity", "position" }) do
    assert(same(gone, none, f), f .. ": the restraint of a removed wall of bars still acts")
  end
  -- removed between stages: from then on no particle counts a restraint strain (it would go on)
  local function strained(s)
    local n = 0
    for _, v in ipairs(s:field("restraint_strain", "fluid")) do n = n + (v ~= 0 and 1 or 0) end
    return n
  end
  assert(strained(bars(true)) > 0, "no particle counts a restraint strain with the bars in place")
  local later = strained(bars(true, "between"))
  assert(later == 0, later .. " particles count a restraint strain after their bars were taken away")
  print("test_casting: a removed wall of bars leaves no restraint")
end

-- stopped inside the second stage, continued from its checkpoint: the same end, bit for bit
local _, err = sequence(0.071)
assert(tostring(err):find("stopped", 1, true), tostring(err))
local again = sequence(nil, dir .. "/seq.ckpt.h5")
local a, b = ref:field("position", "fluid", { flat = true }), again:field("position", "fluid", { flat = true })
assert(#a == #b, ("fluid after the restart: %d vs %d"):format(#a, #b))
for k = 1, #a do assert(a[k] == b[k], ("position %d differs after the restart: %.17g vs %.17g"):format(k, a[k], b[k])) end
assert(again:casting().poured == c.poured and again:casting().drained == c.drained)
os.execute(("rm -rf %q"):format(dir))
print("test_casting: ok")
