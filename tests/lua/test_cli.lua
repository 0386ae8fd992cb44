-- The sccflow program: --set into params / scc.param, --max-steps, --out, exit codes and messages.
local scc = require "scc"
local util = require "testutil"
local E = scc.expect
local sccflow = util.sccflow()
local write, read = util.write, util.read

local tmp = os.tmpname()
-- runs sccflow with the given argument string; returns exit code, stdout, stderr
local function run(args) return util.run(("%q %s"):format(sccflow, args), tmp) end

scc.test("help and bad command lines: exit codes and one-line messages", function()
  -- --help
  local code, out = run("--help")
  E.equal(code, 0, "--help: exit code")
  E.that(out:find("usage: sccflow", 1, true), "help")
  -- a bad command line: exit 2, one line
  local err, _
  code, _, err = run("--frobnicate")
  E.equal(code, 2, "--frobnicate: exit code")
  E.equal(err, "sccflow: error: unknown option '--frobnicate' (see sccflow --help)\n", "--frobnicate: stderr")
  code, _, err = run("--max-steps -3 x.lua")
  E.equal(code, 2, "--max-steps -3: exit code")
  E.that(err:find("--max-steps: expected an integer >= 0", 1, true), err)
  code, _, err = run(tmp .. "_missing.lua")
  E.equal(code, 1, "a missing script: exit code")
  E.that(err:find("sccflow: error: cannot open script", 1, true), err)
end)

scc.test("--set into params and scc.param, --max-steps, --out, --quiet", function()
  -- params and scc.param
  local case = tmp .. "_case.lua"
  write(case, [[
  local scc = require "scc"
  local f = assert(io.open(params.result, "w"))
  f:write(math.type(params.n), " ", params.n, " ", params.label, " ", tostring(scc.param("flag", false)), " ",
          scc.param("missing", 7), " ", scc.param("n", 0) + 1, " ", scc.output_dir(), " ", scc.output_dir("a.h5"), "\n")
  local ok, e = pcall(function() return scc.param("label", 1) end)
  f:write(e, "\n")
  -- a tiny scene: --max-steps caps the run
  local s = scc.scene{ dim = 2, spacing = 0.01 }
  local w = s:material{ name = "w" }
  s:add_particles(w, { 0.005, 0.005, 0.015, 0.005 })
  local r = s:run{ t_end = 100 }
  f:write(r.steps, " ", r.stop_reason, "\n")
  f:close()
  ]])
  local result = tmp .. "_result.txt"
  local outdir = tmp .. "_outdir"
  local code, _, err = run(("%q --set n=42 --set label=abc --set flag=true --set result=%q --max-steps 3 --quiet --out %q")
                       :format(case, result, outdir))
  E.equal(code, 0, "case failed: " .. tostring(err))
  E.equal(err, "", "--quiet: nothing on stderr, got: " .. err)
  local lines = {}
  for l in read(result):gmatch("[^\n]+") do lines[#lines + 1] = l end
  E.equal(lines[1], ("integer 42 abc true 7 43 %s %s/a.h5"):format(outdir, outdir), lines[1])
  E.that(lines[2]:find("scc.param: label: expected a number, got \"abc\"", 1, true), lines[2])
  E.equal(lines[3], "3 steps", lines[3])
  for _, p in ipairs{ case, result } do os.remove(p) end
  os.remove(outdir)
end)

scc.test("--scene key=value: over the script's value for every scene, checked like its keys", function()
  -- dt_max 1e-3 s in the script: its tiny scene's 3 steps would end at t = 3 ms
  local timed = tmp .. "_timed.lua"
  local result = tmp .. "_timed.txt"
  local outdir = tmp .. "_timed_out"
  write(timed, [[
local scc = require "scc"
local s = scc.scene{ dim = 2, spacing = 0.01, dt_max = 1e-3 }
local w = s:material{ name = "w" }
s:add_particles(w, { 0.005, 0.005, 0.015, 0.005 })
local r = s:run{ t_end = 100 }
local f = assert(io.open(params.result, "w"))
f:write(string.format("%.6g", r.time), "\n")
f:close()
]])
  local code, _, err = run(("%q --set result=%q --max-steps 3 --quiet --scene dt_max=2.5e-4 --out %q"):format(timed, result, outdir))
  E.equal(code, 0, "--scene: " .. tostring(err))
  E.equal(read(result), "0.00075\n", "--scene dt_max: t after 3 steps")
  code, _, err = run(("%q --set result=%q --max-steps 3 --quiet --scene dt_max=fast"):format(timed, result))
  E.equal(code, 1, "--scene dt_max=fast: exit code")
  E.that(err:find("scc.scene: dt_max: expected a number", 1, true), err)
  code, _, err = run("--scene dt_max")
  E.equal(code, 2, "--scene without a value: exit code")
  E.that(err:find("--scene: expected key=value", 1, true), err)
  for _, p in ipairs{ timed, result } do os.remove(p) end
  os.remove(outdir)
end)

scc.test("an error in the script: exit 1, file:line: message", function()
  -- an error in the script: exit 1, "sccflow: error: <file>:<line>: <message>"
  local bad = tmp .. "_bad.lua"
  write(bad, 'local scc = require "scc"\nlocal s = scc.scene{ spacing = -2 }\n')
  local code, _, err = run(("%q --quiet"):format(bad))
  E.equal(code, 1, "exit code " .. tostring(code))
  E.equal(err, ("sccflow: error: %s:2: scc.scene: spacing: expected > 0, got -2\n"):format(bad), err)
  for _, p in ipairs{ tmp, tmp .. ".out", tmp .. ".err", bad } do os.remove(p) end
end)
