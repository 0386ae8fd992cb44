-- Benchmark: a 3D block of Bingham fluid resting in a closed box, at about 10k, 50k and 200k
-- fluid particles, with 1 and 2 threads. Prints particle-steps per second (all particles, fluid and
-- boundary, per second of wall time) and its inverse in microseconds, the time split by stage, the
-- solver iterations per step and the peak resident memory of the process (VmHWM) per particle:
-- sizes run in increasing order, so the figure of the largest is that run's own.
--   sccflow scripts/bench/block.lua [--set sizes=10000,50000 --set threads=1,2 --set steps=10]
local scc = require "scc"

local sizes = scc.param_list("sizes", "10000,50000,200000")
local threads = scc.param_list("threads", "1,2")
local steps = scc.param("steps", 10)
local solver = scc.param("solver", "cg")
local l0 = 0.01

-- Peak resident memory of this process so far (VmHWM of /proc/self/status), bytes; nil where
-- /proc is not there.
local function peak_memory()
  local f = io.open("/proc/self/status")
  if not f then return nil end
  local text = f:read("a")
  f:close()
  local kb = text:match("VmHWM:%s*(%d+)")
  return kb and tonumber(kb) * 1024
end

local function run(n, th)
  local side = math.floor(n ^ (1 / 3) + 0.5)
  local L = side * l0
  local scene = scc.scene{ dim = 3, spacing = l0, threads = th, dt_max = 1e-3,
                           pressure_solver = solver, viscosity_solver = solver }
  local box = scc.geometry.box{ min = { 0, 0, 0 }, max = { L, L, L + 4 * l0 } }
  scene:walls(box, { name = "box" })
  local m = scene:material{ name = "paste", density = 2300, model = "bingham", yield_stress = 50,
                            plastic_viscosity = 50, preyield_viscosity = 5e4 }
  local nf = scene:fill(scc.geometry.box{ min = { 0, 0, 0 }, max = { L, L, L } }, m, { formwork = box })
  local c = scene:count()
  scene:step()  -- first step: initialisation and first neighbour build, not timed
  local r = scene:run{ t_end = 100, max_steps = steps, progress = false }
  local total = c.fluid + c.boundary
  local mem = peak_memory()
  scene:close()
  collectgarbage()
  return {
    mem = mem,
    fluid = nf, total = total, threads = th,
    rate = total * r.steps / r.wall_time, per_step = r.wall_time / r.steps,
    nb = r.t_neighbours / r.steps, rheo = r.t_rheology / r.steps, visc = r.t_viscosity / r.steps,
    pres = r.t_pressure / r.steps, other = r.t_other / r.steps,
    it_v = r.viscosity_iterations / r.steps, it_p = r.pressure_iterations / r.steps,
  }
end

print(("sccflow %s benchmark: 3D Bingham block, %d timed steps per run, solver %s"):format(scc.version, steps, solver))
print(("%8s %8s %3s %12s %8s %8s | %7s %7s %7s %7s %7s | %5s %5s | %8s"):format("fluid", "total", "thr",
      "part-steps/s", "s/step", "us/p-st", "neigh", "rheo", "visc", "press", "rest", "it_v", "it_p", "peak B/p"))
local base = {}
for _, n in ipairs(sizes) do
  for _, th in ipairs(threads) do
    local b = run(n, th)
    print(("%8d %8d %3d %12.4g %8.4f %8.3f | %7.4f %7.4f %7.4f %7.4f %7.4f | %5.1f %5.1f | %8.0f"):format(b.fluid,
          b.total, b.threads, b.rate, b.per_step, 1e6 / b.rate, b.nb, b.rheo, b.visc, b.pres, b.other, b.it_v, b.it_p,
          b.mem and b.mem / b.total or 0 / 0))
    if th == threads[1] then base[n] = b.per_step
    else print(("%49s speed-up %d vs %d threads: %.2f"):format("", th, threads[1], base[n] / b.per_step)) end
  end
end
