-- Checkpoint and restart from a case script: scene:run{checkpoint = {...}} and sccflow --restart.
-- A case stopped by an error in its second run (as a kill would stop it) and continued from its
-- checkpoint ends with the probe CSV and final state of the case that ran through; bad
-- checkpoint tables and a missing checkpoint file give clear errors.
local scc = require "scc"
local util = require "testutil"
local E = scc.expect
local fails = util.fails
local sccflow = util.sccflow()
local write, read = util.write, util.read

local tmp = os.tmpname()
local function run(args) return util.run(("%q %s"):format(sccflow, args), tmp) end

-- A two-stage case: a 2D Bingham column collapses; the second run's probes go to a CSV, its
-- final fields to a text file; params.fail_at makes the second run fail after that time.
local case = tmp .. "_case.lua"
write(case, [[
local scc = require "scc"
local g = scc.geometry
local dir = params.dir
local scene = scc.scene{ dim = 2, spacing = 0.01, threads = 1 }
local tank = g.open_box{ min = { 0, 0 }, max = { 0.4, 0.3 } }
scene:walls(tank, { name = "tank" })
local m = scene:material{ name = "paste", density = 2300, model = "bingham", yield_stress = 20,
                          plastic_viscosity = 10 }
scene:fill(g.box{ min = { 0, 0 }, max = { 0.12, 0.15 } }, m, { formwork = tank })
local ck = { file = dir .. "/case.ckpt.h5", every = 0.02 }
scene:run{ t_end = 0.03, checkpoint = ck, output = dir .. "/stage1.h5", every = 0.01 }
local fail_at = params.fail_at or math.huge
local r = scene:run{ t_end = 0.08, checkpoint = ck, output = dir .. "/stage2.h5", every = 0.01,
  probes = { every = 0.005, csv = dir .. "/probes.csv",
             columns = { front = function(s) return s:flow_front{ axis = "x", sign = 1 } end } },
  on_step = function(info) if info.time > fail_at then error("stopped at " .. info.time) end end }
local f = assert(io.open(dir .. "/final.txt", "w"))
for _, x in ipairs(scene:field("position", "fluid", { flat = true })) do f:write(("%.17g\n"):format(x)) end
for _, v in ipairs(scene:field("pressure", "fluid")) do f:write(("%.17g\n"):format(v)) end
f:write(("restarted %s steps %d\n"):format(tostring(r.restarted), r.steps))
f:close()
]])

local function stopped_and_restarted(extra)
  local ref, cut = tmp .. "_ref", tmp .. "_cut"
  os.execute(("mkdir -p %q %q"):format(ref, cut))
  local code, _, err = run(("%q --quiet --set dir=%s %s"):format(case, ref, extra))
  E.equal(code, 0, err)
  code, _, err = run(("%q --quiet --set dir=%s --set fail_at=0.065 %s"):format(case, cut, extra))
  E.that(code == 1 and err:find("stopped at", 1, true), "the cut run should fail in its second run: " .. tostring(err))
  E.equal(read(cut .. "/final.txt"), nil, "no final state from the cut run")
  code, _, err = run(("%q --quiet --set dir=%s --restart %s/case.ckpt.h5 %s"):format(case, cut, cut, extra))
  E.equal(code, 0, err)
  -- fail_at was set in the run that wrote the checkpoint and is not now: allowed, and said
  E.that(err:find("note: restart: the case's parameters differ", 1, true) and err:find("fail_at=0.065", 1, true), err)
  local a, b = read(ref .. "/final.txt"), read(cut .. "/final.txt")
  E.that(b:find("restarted true", 1, true), b)
  E.equal(a:gsub("restarted %a+", ""), b:gsub("restarted %a+", ""), "final state after the restart differs")
  E.equal(read(ref .. "/probes.csv"), read(cut .. "/probes.csv"), "probe CSV after the restart differs")
  os.execute(("rm -rf %q %q"):format(ref, cut))
end

scc.test("a case stopped in its second run and restarted ends as the one that ran through", function()
  stopped_and_restarted("")
end)

-- The extrapolated shear rate reads velocity_old (u^(n-1)) and the last dt: the checkpoint must
-- carry both, or the first step after the restart differs (checked: it fails with velocity_old
-- filled from the velocity on reading).
scc.test("the same with viscosity_rate = extrapolated and Picard passes", function()
  stopped_and_restarted("--scene viscosity_rate=extrapolated --scene viscosity_passes=3 --scene viscosity_pass_change=0.05")
end)

-- Renumbered particles (reorder_threshold): the checkpoint holds the order of its step, which the
-- scene built by the script does not have; the restart matches the particles by id.
scc.test("the same with the particles renumbered (reorder_threshold = 0.02)", function()
  stopped_and_restarted("--scene reorder_threshold=0.02")
  for _, p in ipairs{ case, tmp, tmp .. ".out", tmp .. ".err" } do os.remove(p) end
end)

scc.test("bad checkpoint tables and a missing checkpoint file give clear errors", function()
  -- errors
  local scene = scc.scene{ dim = 2, spacing = 0.01 }
  local tank = scc.geometry.open_box{ min = { 0, 0 }, max = { 0.2, 0.2 } }
  scene:walls(tank, { name = "tank" })
  scene:fill(scc.geometry.box{ min = { 0, 0 }, max = { 0.05, 0.05 } },
             scene:material{ name = "w", density = 1000, model = "newtonian", viscosity = 1 }, { formwork = tank })
  fails(function() scene:run{ t_end = 0.01, checkpoint = "x.h5" } end, "checkpoint")
  fails(function() scene:run{ t_end = 0.01, checkpoint = { file = "x.h5", every = -1 } } end, "every")
  fails(function() scene:run{ t_end = 0.01, checkpoint = { file = "x.h5", often = 1 } } end, "often")
  fails(function() scene:run{ t_end = 0.01, restart = tmp .. "_none.h5", progress = false } end,
        "restart: no checkpoint file")
end)
