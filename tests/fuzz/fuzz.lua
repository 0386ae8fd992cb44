-- The scripting fuzzer: writes case scripts (tests/fuzz/cases.lua) and malformed meshes
-- (tests/fuzz/meshes.lua), runs each through sccflow with a time limit and classifies the result:
--   ran     exit 0, no error line
--   error   exit 1 with exactly one "sccflow: error: <script>:<line>: <message>" line on stderr
--   FAILED  anything else: a signal (crash), a timeout (hang), another exit code, no or several
--           error lines, an error without the script position, a Lua traceback, C++ exception text
--           (std::..., basic_string, bad_alloc), a sanitizer report, HDF5 diagnostics or any other
--           stray line on stderr; for meshes also a malformed file that was accepted or a valid
--           one that was refused.
-- Cases run with OMP_NUM_THREADS=1 (a scene's own threads = N still applies): 2 jobs of 2 spinning
-- OpenMP threads each on a loaded 2-core machine made a case of many tiny steps take > 30 s.
-- Usage (stock lua5.4, or sccflow with --set key=value instead of --key value):
--   lua5.4 tests/fuzz/fuzz.lua --sccflow build/sccflow [--seed 1] [--first 1] [--count 1000]
--          [--meshes yes|no|only] [--jobs 2] [--timeout 30] [--max-steps 3] [--dir DIR] [--keep]
-- Prints a summary (counts per class, failures with their script) and exits 1 if any case FAILED.
-- Case i of seed s is always the same script: rerun one with --first i --count 1 --keep.
local here = (arg and arg[0] or debug.getinfo(1, "S").source:sub(2)):match("^(.*)/[^/]*$") or "."
package.path = here .. "/?.lua;" .. package.path
local cases = require "cases"
local meshes = require "meshes"

-- ---- options ----------------------------------------------------------------------------------
local opt = { seed = 1, first = 1, count = 1000, meshes = "yes", jobs = 2, timeout = 30, ["max-steps"] = 3,
              dir = nil, keep = false, sccflow = nil }
if params then  -- under sccflow: --set key=value
  for k, v in pairs(params) do opt[k:gsub("_", "-")] = v end
end
do
  local i = 1
  while arg and i <= #arg do
    local a = arg[i]
    local key = a:match("^%-%-(.+)$")
    if not key then error("fuzz.lua: unexpected argument '" .. a .. "'") end
    if key == "keep" then opt.keep = true; i = i + 1
    else
      if arg[i + 1] == nil then error("fuzz.lua: --" .. key .. " needs a value") end
      opt[key] = arg[i + 1]; i = i + 2
    end
  end
end
if opt.keep == "true" or opt.keep == 1 then opt.keep = true end
assert(opt.sccflow, "fuzz.lua: --sccflow PATH is required")
for _, k in ipairs{ "seed", "first", "count", "jobs", "timeout", "max-steps" } do
  opt[k] = math.tointeger(tonumber(opt[k])) or error("fuzz.lua: --" .. k .. ": expected an integer")
end

local function sh(cmd)
  local ok, how, code = os.execute(cmd)
  return ok, how, code
end
local function quote(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end
local function now()
  local p = io.popen("date +%s.%N")
  local t = tonumber(p:read("l"))
  p:close()
  return t
end
local function read(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end
local function write(path, text)
  local f = assert(io.open(path, "wb"))
  f:write(text)
  f:close()
end

local cwd = io.popen("pwd"):read("l")
local function absolute(path) return path:find("^/") and path or (cwd .. "/" .. path) end
local dir = absolute(opt.dir or (os.tmpname() .. "_fuzz"))
sh("rm -rf " .. quote(dir) .. " && mkdir -p " .. quote(dir .. "/meshes"))
local sccflow = absolute(opt.sccflow)

-- ---- the case list ----------------------------------------------------------------------------
local mesh_list = meshes.write(dir .. "/meshes")
local mesh_files = {}
for _, m in ipairs(mesh_list) do mesh_files[#mesh_files + 1] = m.file end
local jobs = {}
if opt.meshes ~= "only" then
  for i = opt.first, opt.first + opt.count - 1 do
    local text, note = cases.case(opt.seed, i, mesh_files)
    jobs[#jobs + 1] = { name = ("case_%05d"):format(i), text = text, note = note }
  end
end
if opt.meshes == "yes" or opt.meshes == "only" then
  for k, m in ipairs(mesh_list) do
    jobs[#jobs + 1] = { name = ("mesh_%02d"):format(k), text = meshes.script(m.file), note = "mesh " .. m.name,
                        mesh = true, mesh_valid = m.valid }
  end
end

-- ---- classification -------------------------------------------------------------------------------
local allowed_stderr = { "^sccflow: error: ", "^note: ", "^step %d+ rejected ", "^done: " }
local forbidden = {
  { "AddressSanitizer", "sanitizer report" }, { "LeakSanitizer", "sanitizer report" },
  { "UndefinedBehaviorSanitizer", "sanitizer report" }, { "runtime error:", "sanitizer report" },
  { "stack traceback:", "Lua traceback" }, { "std::", "C++ exception text" }, { "basic_string", "C++ exception text" },
  { "bad_alloc", "C++ exception text" }, { "terminate called", "C++ exception text" },
  { "what%(%)", "C++ exception text" }, { "vector::", "C++ exception text" }, { "HDF5%-DIAG", "HDF5 diagnostics" },
  { "unknown C++ exception", "C++ exception text" }, { "unknown error", "unknown error" },
}

local function classify(job, rc_text, err)
  local rc = tonumber(rc_text or "")
  if not rc then return "FAILED", "no exit status" end
  if rc == 124 or rc == 137 then return "FAILED", "timeout (hang)" end
  for _, f in ipairs(forbidden) do
    if err:find(f[1]) then return "FAILED", f[2] end
  end
  if rc > 128 then return "FAILED", ("signal %d (crash)"):format(rc - 128) end
  local errors, stray = {}, nil
  for line in err:gmatch("[^\n]+") do
    local known = false
    for _, p in ipairs(allowed_stderr) do
      if line:find(p) then known = true end
    end
    if line:find("^sccflow: error: ") then errors[#errors + 1] = line end
    if not known then stray = stray or line end
  end
  if stray then return "FAILED", "stray stderr line: " .. stray:sub(1, 160) end
  if rc == 0 then
    if #errors > 0 then return "FAILED", "exit 0 with an error line" end
    if job.mesh_valid == false then return "FAILED", "malformed mesh accepted" end
    return "ran"
  end
  if rc ~= 1 then return "FAILED", ("exit code %d"):format(rc) end
  if #errors == 0 then return "FAILED", "exit 1 without a 'sccflow: error:' line" end
  if #errors > 1 then return "FAILED", ("%d error lines"):format(#errors) end
  local msg = errors[1]:sub(#"sccflow: error: " + 1)
  local text = msg:match(job.name .. "%.lua:%d+: (.*)$")
  if not text then return "FAILED", "error without the script position" end
  if #text < 8 then return "FAILED", "error without a cause" end
  if job.mesh_valid == true then return "FAILED", "valid mesh refused" end
  return "error", text
end

-- ---- run -------------------------------------------------------------------------------------------
local t0 = now()
local results = {}
for b = 1, #jobs, opt.jobs do
  local cmds = {}
  for k = b, math.min(b + opt.jobs - 1, #jobs) do
    local j = jobs[k]
    local base = dir .. "/" .. j.name
    write(base .. ".lua", j.text)
    cmds[#cmds + 1] = ("(cd %s && OMP_NUM_THREADS=1 timeout -k 5 %d %s %s --quiet --max-steps %d --out %s >%s 2>%s; echo $? >%s) &")
      :format(quote(dir), opt.timeout, quote(sccflow), quote(base .. ".lua"), opt["max-steps"], quote(base .. ".d"),
              quote(base .. ".out"), quote(base .. ".err"), quote(base .. ".rc"))
  end
  sh(table.concat(cmds, " ") .. " wait")
  for k = b, math.min(b + opt.jobs - 1, #jobs) do
    local j = jobs[k]
    local base = dir .. "/" .. j.name
    local err = read(base .. ".err") or ""
    local class, why = classify(j, read(base .. ".rc"), err)
    results[#results + 1] = { job = j, class = class, why = why, err = err }
    if class ~= "FAILED" and not opt.keep then
      os.remove(base .. ".lua"); os.remove(base .. ".out"); os.remove(base .. ".err"); os.remove(base .. ".rc")
      sh("rm -rf " .. quote(base .. ".d"))
    end
  end
end
local elapsed = now() - t0

-- ---- summary ---------------------------------------------------------------------------------------
local count = { ran = 0, error = 0, FAILED = 0 }
local mcount = { ran = 0, error = 0, FAILED = 0 }
local by_function, reasons = {}, {}
for _, r in ipairs(results) do
  local c = r.job.mesh and mcount or count
  c[r.class] = c[r.class] + 1
  if r.class == "error" then
    local fn = r.why:match("^([%w_%.:]+): ") or (r.why:match("^attempt to") and "(Lua: attempt to ...)") or "(other)"
    by_function[fn] = (by_function[fn] or 0) + 1
  elseif r.class == "FAILED" then
    reasons[r.why] = (reasons[r.why] or 0) + 1
  end
end
local lines = {}
local function out(s) lines[#lines + 1] = s; print(s) end
out(("fuzz: seed %d, cases %d..%d, %d mesh files, jobs %d, timeout %d s, --max-steps %d"):format(
  opt.seed, opt.first, opt.first + (opt.meshes == "only" and 0 or opt.count) - 1, opt.meshes == "no" and 0 or #mesh_list,
  opt.jobs, opt.timeout, opt["max-steps"]))
out(("scripts: %d ran, %d error, %d FAILED"):format(count.ran, count.error, count.FAILED))
if opt.meshes ~= "no" then out(("meshes:  %d ran, %d error, %d FAILED"):format(mcount.ran, mcount.error, mcount.FAILED)) end
out(("time: %.1f s"):format(elapsed))
local fns = {}
for k, v in pairs(by_function) do fns[#fns + 1] = { k, v } end
table.sort(fns, function(a, b) return a[2] > b[2] or (a[2] == b[2] and a[1] < b[1]) end)
local parts = {}
for _, f in ipairs(fns) do parts[#parts + 1] = f[1] .. " " .. f[2] end
out("errors by function: " .. table.concat(parts, ", "))
for why, n in pairs(reasons) do out(("FAILED %d: %s"):format(n, why)) end
for _, r in ipairs(results) do
  if r.class == "FAILED" then
    out(("FAILED %s (%s): %s"):format(r.job.name, r.why, r.job.note))
    out("  script: " .. dir .. "/" .. r.job.name .. ".lua")
    local first = r.err:match("[^\n]*") or ""
    out("  stderr: " .. first:sub(1, 300))
  end
end
write(dir .. "/summary.txt", table.concat(lines, "\n") .. "\n")
if count.FAILED + mcount.FAILED == 0 and not opt.keep then sh("rm -rf " .. quote(dir)) end
if count.FAILED + mcount.FAILED > 0 then os.exit(1) end
