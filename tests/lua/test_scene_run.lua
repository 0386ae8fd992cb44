-- A tiny scene runs a few steps; probes, the result table, the HDF5 output and the probe CSV.
local scc = require "scc"

local E = scc.expect
local function close(a, b, tol) return math.abs(a - b) <= tol end

-- a temporary directory for the output
local tmp = os.tmpname()
os.remove(tmp)
local out = tmp .. "_scc/run.h5"
local csv = tmp .. "_scc/probes.csv"

local l0 = 0.01
local scene, info  -- the 2D block of the first test; its first step (the next tests go on with them)

scc.test("a 2D block: scene, material, particles, fields", function()
  E.that(type(scc.version) == "string" and scc.version:match("^%d+%.%d+"), "scc.version")

  -- A 2D block of 8 x 8 particles (l0 = 1 cm) in free fall: no walls needed.
  scene = scc.scene{ dim = 2, spacing = l0, dt_max = 1e-3, threads = 1 }
  E.equal(tostring(scene), "scc.scene(dim=2, particles=0, t=0)", tostring(scene))
  local water = scene:material{ name = "water", density = 1000, viscosity = 1e-3 }
  E.that(water.name == "water" and water.id == 0 and water.model == "newtonian")
  E.equal(tostring(water), "scc.material(water, newtonian)")
  local pts = {}
  for i = 0, 7 do
    for j = 0, 7 do pts[#pts + 1] = { (i + 0.5) * l0, (j + 0.5) * l0 } end
  end
  E.equal(scene:add_particles(water, pts), 64)
  local c = scene:count()
  E.that(c.fluid == 64 and c.boundary == 0 and c.total == 64)
  E.equal(#scene:field("pressure"), 64)
  local xs = scene:field("x")
  E.near(xs[1], 0.005, 1e-12, "xs[1]")
  local pos = scene:field("position")
  E.that(#pos == 64 and #pos[1] == 2, "2D positions come as {x, y}")
end)

scc.test("probes before running, n0 and lambda", function()
  -- probes before running
  E.near(scene:flow_front{ axis = "x", sign = 1 }, 0.08, 1e-9, "flow front = last particle + l0/2")
  E.near(scene:flow_front{ axis = "x", sign = -1 }, 0.0, 1e-9, "scene:flow_front{ axis = \"x\", sign = -1 }")
  E.near(scene:surface_height{ x = 0.035 }, 0.08, 1e-9, "surface = top particle + l0/2")
  local nan = scene:surface_height{ x = 0.5 }
  E.that(nan ~= nan, "no fluid there: NaN")
  local st = scene:box_stats{ min = { 0, 0 }, max = { 0.04, 0.08 }, field = "vy" }
  E.that(st.count == 32 and st.mean == 0, ("box_stats count %d"):format(st.count))

  -- n0 and lambda (initializes the scene)
  local n0, n0_lap = scene:n0()
  E.that(n0 > 0 and n0_lap > n0, "n0 of the Laplacian radius is larger")
  E.that(scene:lambda() > 0)
end)

scc.test("one step, then a run with output, on_step and probes", function()
  -- one step
  info = scene:step()
  E.that(info.step == 1 and info.dt > 0 and close(info.time, info.dt, 1e-15))
  E.that(info.kinetic_energy > 0, "free fall gains kinetic energy")
  E.that(close(scene:time(), info.time, 1e-15) and scene:steps() == 1)

  -- a run of 5 steps with output, on_step and probes
  local seen = 0
  local r = scene:run{
    t_end = 1, max_steps = 5, output = out, every = 1e-3, progress = false, case_name = "tiny",
    parameters = { note = "unit test", l0 = l0 },
    on_step = function(i) seen = seen + 1; E.that(i.step >= 2) end,
    probes = { every = 1e-3, csv = csv, columns = {
      { "front", function(s) return s:flow_front{ axis = "y", sign = -1 } end },
      { "ke", function(s) return s:kinetic_energy() end },
    } },
  }
  E.equal(r.steps, 5, "steps " .. r.steps)
  E.equal(r.stop_reason, "steps", r.stop_reason)
  E.equal(seen, 5, "on_step called each step")
  E.that(r.time > info.time and close(r.time, scene:time(), 1e-15))
  E.that(r.frames >= 1 and r.output == out, "frames " .. tostring(r.frames))
  E.that(r.wall_time >= 0 and r.pressure_iterations >= 0)
  for _, k in ipairs{ "t_neighbours", "t_rheology", "t_viscosity", "t_pressure", "t_other" } do
    E.that(type(r[k]) == "number" and r[k] >= 0, k)
  end
  local f = assert(io.open(out, "rb"), "HDF5 file written")
  E.equal(f:read(8), "\137HDF\r\n\26\n", "HDF5 signature")
  f:close()
  -- probe series: t first, one row at the start, then every 1 ms; the fluid falls
  local p = r.probes
  E.that(#p.t >= 2 and #p.t == #p.front and #p.t == #p.ke)
  E.that(p.front[#p.front] < p.front[1], "the block falls (bottom moves down)")
  E.that(p.ke[#p.ke] > p.ke[1])
  local lines = {}
  for line in io.lines(csv) do lines[#lines + 1] = line end
  E.equal(lines[1], "t,front,ke", lines[1])
  E.equal(#lines, #p.t + 1)
end)

scc.test("on_step returning false stops the run; t_end; probe columns as a map", function()
  -- on_step returning false stops the run
  local r2 = scene:run{ t_end = 1, progress = false, on_step = function(i) return false end }
  E.that(r2.stop_reason == "callback" and r2.steps == 1, r2.stop_reason)
  -- stop at t_end
  local r3 = scene:run{ t_end = scene:time() + 2.5e-3, progress = false }
  E.that(r3.stop_reason == "time" and close(r3.time, scene:time(), 1e-15))

  -- column names given as a map are sorted
  local r4 = scene:run{ t_end = 1, max_steps = 1, progress = false,
                        probes = { every = 1, columns = { zz = function() return 1 end, aa = function() return 2 end } } }
  E.that(r4.probes.aa[1] == 2 and r4.probes.zz[1] == 1 and #r4.probes.t == 2)
end)

scc.test("3D: a block in a periodic scene, two steps", function()
  -- 3D: a 4 x 4 x 4 block in a periodic-x scene, two steps
  local s3 = scc.scene{ dim = 3, spacing = l0, periodic = { x = { 0, 0.1 } }, threads = 1 }
  local w3 = s3:material{ name = "w" }
  local p3 = {}
  for i = 0, 3 do for j = 0, 3 do for k = 0, 3 do
    p3[#p3 + 1] = (i + 0.5) * l0; p3[#p3 + 1] = (j + 0.5) * l0; p3[#p3 + 1] = (k + 0.5) * l0
  end end end
  E.equal(s3:add_particles(w3, p3, { velocity = { 0.1, 0, 0 } }), 64)
  E.that(#s3:field("velocity")[1] == 3 and s3:field("vx")[1] == 0.1)
  E.near(s3:surface_height{ x = 0.015, y = 0.015 }, 0.04, 1e-9, "s3:surface_height{ x = 0.015, y = 0.015 }")
  local ok, e = pcall(function() return s3:surface_height{ x = 0.015 } end)
  E.that(not ok and e:find("scene:surface_height: y: expected a number, got nil", 1, true), e)
  local r5 = s3:run{ t_end = 1, max_steps = 2, progress = false }
  E.that(r5.steps == 2 and s3:kinetic_energy() > 0)
  E.that(tostring(s3):match("^scc%.scene%(dim=3, particles=64, t=[%d.e-]+%)$"), tostring(s3))

  os.remove(out)
  os.remove(out:gsub("%.h5$", ".xmf"))
  os.remove(csv)
  os.remove(tmp .. "_scc")
end)
