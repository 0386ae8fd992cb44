-- Benchmark: the paper's L-box (SPMP, concrete No. 1, wall slip, rebar restraint) at a given
-- spacing: `warm` seconds of flow untimed, then `steps` timed steps; prints the particle counts, the
-- seconds per step split by stage, the solver iterations per step and the peak memory per particle,
-- then the processor seconds per step (all threads; on 1 thread the figure a loaded machine changes
-- least) and the stage times with more digits.
--   sccflow scripts/bench/lbox.lua [--set spacing=0.01 --set steps=10 --set warm=0 --set threads=2]
--        [--scene KEY=VALUE: a scene option over the benchmark's, e.g. solver_tolerance=1e-4]
--        [--set checkpoint=FILE: the warm run writes a checkpoint at its end; a later
--         `sccflow scripts/bench/lbox.lua ... --restart FILE` skips the warm run and times the
--         steps after it, so variants of the engine or of its options are timed from one state]
local scc = require "scc"
local lbox = require "scc.lbox"

local spacing = scc.param("spacing", 0.01)
local steps = scc.param("steps", 10)
local warm = scc.param("warm", 0)
local threads = scc.param("threads", 2)
local m, wall_slip, restraint = lbox.paper_concrete(1)
local opts = { dt_max = 2e-3, threads = threads }
local scene, info = lbox.build(m, { spacing = spacing, wall_slip = wall_slip, restraint = restraint, scene = opts })
local c = scene:count()
scene:step()  -- initialisation and the first neighbour build, not timed
local checkpoint = scc.param("checkpoint", "")
if warm > 0 then
  scene:run{ t_end = warm, progress = false, checkpoint = checkpoint ~= "" and { file = checkpoint } or nil }
end
local cpu0 = os.clock()  -- processor time: on 1 thread a load-independent measure
local r = scene:run{ t_end = 1e9, max_steps = steps, progress = false }
local cpu = os.clock() - cpu0
local function peak_memory()
  local f = io.open("/proc/self/status")
  if not f then return nil end
  local kb = f:read("a"):match("VmHWM:%s*(%d+)")
  f:close()
  return kb and tonumber(kb) * 1024
end
local per = function(x) return x / r.steps end
print(("L-box %g mm: %d fluid, %d boundary particles, %d threads, t = %.3f s after %d timed steps"):format(
      spacing * 1000, c.fluid, c.boundary, threads, r.time, r.steps))
print(("s/step %.3f  neigh %.3f  rheo %.3f  visc %.3f  press %.3f  rest %.3f  it_v %.1f  it_p %.1f  builds %d  peak %s B/particle"):format(
      per(r.wall_time), per(r.t_neighbours), per(r.t_rheology), per(r.t_viscosity), per(r.t_pressure), per(r.t_other),
      per(r.viscosity_iterations), per(r.pressure_iterations), r.neighbour_builds,
      peak_memory() and ("%.0f"):format(peak_memory() / (c.fluid + c.boundary)) or "?"))
print(("cpu/step %.5f  wall/step %.5f  neigh %.5f  rheo %.5f  visc %.5f  press %.5f  rest %.5f"):format(
      per(cpu), per(r.wall_time), per(r.t_neighbours), per(r.t_rheology), per(r.t_viscosity), per(r.t_pressure),
      per(r.t_other)))
