-- scripts/plot/*.py on a fresh small run: a 2D L-box (20 mm, 0.2 s) with frames and an L-box probe
-- series, and a results CSV in the validation format. Each script must exit 0, write a PNG and
-- print what it read; bad input must exit 1 with a message. (ctest plot.scripts, when a python3
-- with matplotlib and h5py was found: SCC_PLOT_PYTHON.) Written with scc.test / scc.expect.
local scc = require "scc"
local E = scc.expect
local lbox = require "scc.lbox"
local python = assert(os.getenv("SCC_PLOT_PYTHON"), "SCC_PLOT_PYTHON must name a python3 with matplotlib and h5py")
local srcdir = assert(os.getenv("SCC_SOURCE_DIR"), "SCC_SOURCE_DIR must name the source directory")
local dir = os.tmpname()
os.remove(dir)
assert(os.execute(("mkdir -p %q"):format(dir)))

local m = scc.materials.table4("concrete_1", { name = "concrete", density = 2300 })
local scene, info = lbox.build(m, { dim = 2, spacing = 0.02, scene = { dt_max = 2e-3, threads = 1 } })
local h = function(k) return function(s) return lbox.heights(s, info)[k] end end
local r = scene:run{ t_end = 0.2, progress = false, output = dir .. "/run.h5", every = 0.1,
                     probes = { every = 0.05, csv = dir .. "/heights.csv", columns = {
                       { "h_I", h(1) }, { "h_II", h(2) }, { "h_III", h(3) }, { "h_IV", h(4) },
                       { "front", function(s) return s:flow_front{ axis = "x", sign = 1 } end } } } }
E.equal(r.frames, 3, "frames of the small run")
local f = assert(io.open(dir .. "/validation.csv", "w"))
f:write("case,resolution,dt,error,wall_time_s\npoiseuille,10,0.002,0.03,1.9\npoiseuille,20,0.002,0.0108,6.3\n",
        "hydrostatic_2d,20,0.001,0.0081,1.0\npoiseuille,20,0.002,0.0110,6.0\n")
f:close()

local function run(script, args)
  local out = dir .. "/stdout.txt"
  local ok, how, code = os.execute(("%q %q %s >%q 2>&1"):format(python, srcdir .. "/scripts/plot/" .. script, args, out))
  local fh = io.open(out, "r")
  local text = fh and fh:read("a") or ""
  if fh then fh:close() end
  return code, text
end
local function png(path)
  local fh = io.open(path, "rb")
  assert(fh, "no picture written: " .. path)
  local head = fh:read(8)
  local size = fh:seek("end")
  fh:close()
  E.equal(head, "\137PNG\r\n\26\n", path .. ": the PNG signature")
  E.that(size > 5000, path .. " is suspiciously small: " .. size .. " bytes")
end
local function has(s, part, what)
  E.that(s:find(part, 1, true), ("%s: expected %q in:\n%s"):format(what, part, s))
end

scc.test("probes.py: the L-box series in two panels; an unknown column is an error", function()
  local code, out = run("probes.py", ("%q --out %q"):format(dir .. "/heights.csv", dir .. "/heights.png"))
  E.equal(code, 0, "probes.py exit code (" .. out .. ")")
  has(out, "5 rows, t = 0 .. 0.2 s, columns h_I, h_II, h_III, h_IV, front", "probes.py summary")
  png(dir .. "/heights.png")
  code, out = run("probes.py", ("%q --columns front,nothere"):format(dir .. "/heights.csv"))
  E.equal(code, 1, "probes.py exit code with an unknown column")
  has(out, "probes.py: error: --columns: no column 'nothere'", "probes.py bad column")
end)

scc.test("validation.py: last row per case and resolution, --all every row; a probe CSV is refused", function()
  local code, out = run("validation.py", ("%q --out %q"):format(dir .. "/validation.csv", dir .. "/validation.png"))
  E.equal(code, 0, "validation.py exit code (" .. out .. ")")
  has(out, "3 rows, 2 cases", "validation.py keeps the last row of a repeated (case, resolution, dt)")
  has(out, "res 20: error 0.011 in 6 s", "validation.py uses the last row")
  png(dir .. "/validation.png")
  code, out = run("validation.py", ("%q --all --out %q"):format(dir .. "/validation.csv", dir .. "/validation_all.png"))
  has(out, "4 rows, 2 cases", "validation.py --all")
  code, out = run("validation.py", ("%q"):format(dir .. "/heights.csv"))
  E.equal(code, 1, "validation.py exit code on a probe CSV")
  has(out, "missing column(s) case, resolution, dt, error, wall_time_s", "validation.py bad file")
end)

scc.test("surface.py: profiles at two times from the HDF5 frames; a time outside the run is an error", function()
  local code, out = run("surface.py", ("%q --time 0 0.2 --out %q"):format(dir .. "/run.h5", dir .. "/surface.png"))
  E.equal(code, 0, "surface.py exit code (" .. out .. ")")
  has(out, "t = 0.000 s: 300 particles, surface from x = 0.000 to 0.200 m, highest 0.600 m", "surface.py at t = 0")
  has(out, "t = 0.200 s: 300 particles", "surface.py at t = 0.2")
  png(dir .. "/surface.png")
  code, out = run("surface.py", ("%q --time 5"):format(dir .. "/run.h5"))
  E.equal(code, 1, "surface.py exit code with a time outside the run")
  has(out, "--time 5: the run has frames from 0 to 0.2 s only", "surface.py bad time")
end)

scc.test("convergence.py: Richardson where three levels fall one way, the finest level where not; a wrong CSV is refused", function()
  -- SF = 500 + 2 h (h in mm) for No. 1: the extrapolation must give 500 with p = 1 and 4 % at 10 mm;
  -- No. 2 goes up and down: its reference is the finest level.
  local fh = assert(io.open(dir .. "/runs.csv", "w"))
  fh:write("case,series,spacing_mm,particles,stopped,t_stop_s,sf_mm,t500_s,slump_cm,h1_mm,h2_mm,h3_mm,h4_mm,front_mm,steps,wall_s,engine\n",
           "slump,1,20,700,rest,6.8,540,3.0,24.5,nan,nan,nan,nan,nan,3400,22,abc\n",
           "slump,1,14,1975,rest,6.5,528,2.8,24.3,nan,nan,nan,nan,nan,3260,65,abc\n",
           "slump,1,10,5504,rest,5.8,520,2.7,24.2,nan,nan,nan,nan,nan,2880,225,abc\n",
           "slump,2,20,700,t_end,20,510,nan,24.9,nan,nan,nan,nan,nan,3800,24,abc\n",
           "slump,2,14,1975,rest,5.3,530,nan,24.2,nan,nan,nan,nan,nan,2670,52,abc\n",
           "slump,2,10,5504,rest,4.8,515,2.4,24.0,nan,nan,nan,nan,nan,2420,191,abc\n")
  fh:close()
  local code, out = run("convergence.py", ("%q --png %q"):format(dir .. "/runs.csv", dir .. "/convergence.png"))
  E.equal(code, 0, "convergence.py exit code (" .. out .. ")")
  has(out, "| SF (mm) | Richardson 500 (p = 1.00) | 540 (8.0 %) | 528 (5.6 %) | 520 (4.0 %) |", "convergence.py extrapolates No. 1")
  has(out, "| SF (mm) | finest (10 mm) 515 | 510 (1.0 %) | 530 (2.9 %) | 515 (ref) |", "convergence.py falls back for No. 2")
  has(out, "| rest (s) | finest (10 mm) 4.8 | - |", "convergence.py: a run stopped by t_end has no time to rest")
  png(dir .. "/convergence.png")
  code, out = run("convergence.py", ("%q --no-png"):format(dir .. "/validation.csv"))
  E.equal(code, 1, "convergence.py exit code on a validation CSV")
  has(out, "convergence.py: error:", "convergence.py bad file")
end)

scc.test("table8.py: the registry's runs at one spacing beside Table 8; another spacing left out; a bad method is refused", function()
  local head = "method,seed,spacing_mm,state,t_rest_s,t_last_s,steps,wall_s,A_total,A_upper,A_lower,B_total,B_upper,B_lower," ..
               "C_total,C_upper,C_lower,D_total,D_upper,D_lower,R_e,h1_mm,h2_mm,h3_mm,h4_mm,front_mm,engine,note\n"
  local row = ",34,33,35,35,33,37,34,31,38,30,25,35,%s,190,180,105,35,1000,abc,\n"
  local fh = assert(io.open(dir .. "/t8.csv", "w"))
  fh:write(head, "si_dpmp,1,10,at rest,44.8,46.8,23401,6657" .. row:format("2.1"),
           "si_dpmp,2,10,t_end,nan,60,30000,8000" .. row:format("2.5"),
           "dpmp,1,10,at rest,40,42,21000,6000" .. row:format("1.9"),
           "dpmp,1,20,at rest,30,32,5000,600" .. row:format("3.0"))
  fh:close()
  local measured = srcdir .. "/docs/data/paper_table8.csv"
  local code, out = run("table8.py", ("%q --measured %q --out %q"):format(dir .. "/t8.csv", measured, dir .. "/t8.png"))
  E.equal(code, 0, "table8.py exit code (" .. out .. ")")
  has(out, "SI/DPMP seed 2 (t_end): R_e 2.5 %", "table8.py lists each run")
  has(out, "3 run(s) at 10 mm drawn", "table8.py keeps the runs at 10 mm only")
  png(dir .. "/t8.png")
  fh = assert(io.open(dir .. "/t8_bad.csv", "w"))
  fh:write(head, "spmp,1,10,at rest,44.8,46.8,23401,6657" .. row:format("2.1"))
  fh:close()
  code, out = run("table8.py", ("%q --measured %q --out %q"):format(dir .. "/t8_bad.csv", measured, dir .. "/t8_bad.png"))
  E.equal(code, 1, "table8.py exit code with an unknown method")
  has(out, "method 'spmp': expected si_dpmp or dpmp", "table8.py bad method")
end)

scc.test("clean up", function() E.that(os.execute(("rm -rf %q"):format(dir)), "rm -rf " .. dir) end)
