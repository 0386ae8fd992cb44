-- The sccflow program: --set into params / scc.param, --max-steps, --out, exit codes and messages.
local util = require "testutil"
local sccflow = util.sccflow()
local write, read = util.write, util.read

local tmp = os.tmpname()
-- runs sccflow with the given argument string; returns exit code, stdout, stderr
local function run(args) return util.run(("%q %s"):format(sccflow, args), tmp) end

-- --help
local code, out = run("--help")
assert(code == 0 and out:find("usage: sccflow", 1, true), "help")
-- a bad command line: exit 2, one line
local err
code, _, err = run("--frobnicate")
assert(code == 2 and err == "sccflow: error: unknown option '--frobnicate' (see sccflow --help)\n", err)
code, _, err = run("--max-steps -3 x.lua")
assert(code == 2 and err:find("--max-steps: expected an integer >= 0", 1, true), err)
code, _, err = run(tmp .. "_missing.lua")
assert(code == 1 and err:find("sccflow: error: cannot open script", 1, true), err)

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
code, out, err = run(("%q --set n=42 --set label=abc --set flag=true --set result=%q --max-steps 3 --quiet --out %q")
                     :format(case, result, outdir))
assert(code == 0, "case failed: " .. tostring(err))
assert(err == "", "--quiet: nothing on stderr, got: " .. err)
local lines = {}
for l in read(result):gmatch("[^\n]+") do lines[#lines + 1] = l end
assert(lines[1] == ("integer 42 abc true 7 43 %s %s/a.h5"):format(outdir, outdir), lines[1])
assert(lines[2]:find("scc.param: label: expected a number, got \"abc\"", 1, true), lines[2])
assert(lines[3] == "3 steps", lines[3])

-- --scene key=value: over the script's value for every scene (dt_max 1e-3 s by default: the tiny
-- scene's 3 steps would end at t = 3 ms), recorded as scene.key; checked like the script's keys
local timed = tmp .. "_timed.lua"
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
code, out, err = run(("%q --set result=%q --max-steps 3 --quiet --scene dt_max=2.5e-4 --out %q"):format(timed, result, outdir))
assert(code == 0, "--scene: " .. tostring(err))
assert(read(result) == "0.00075\n", "--scene dt_max: t after 3 steps " .. read(result))
code, _, err = run(("%q --set result=%q --max-steps 3 --quiet --scene dt_max=fast"):format(timed, result))
assert(code == 1 and err:find("scc.scene: dt_max: expected a number", 1, true), err)
code, _, err = run("--scene dt_max")
assert(code == 2 and err:find("--scene: expected key=value", 1, true), err)

-- an error in the script: exit 1, "sccflow: error: <file>:<line>: <message>"
local bad = tmp .. "_bad.lua"
write(bad, 'local scc = require "scc"\nlocal s = scc.scene{ spacing = -2 }\n')
code, _, err = run(("%q --quiet"):format(bad))
assert(code == 1, "exit code " .. tostring(code))
assert(err == ("sccflow: error: %s:2: scc.scene: spacing: expected > 0, got -2\n"):format(bad), err)

for _, p in ipairs{ tmp, tmp .. ".out", tmp .. ".err", case, result, bad, timed } do os.remove(p) end
os.remove(outdir)
print("test_cli: ok")
