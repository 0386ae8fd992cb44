-- The progress line (docs/scripting.md, --quiet): on a terminal one line rewritten in place every
-- progress_every seconds; into a file or a pipe at most one line every 10 s of wall time. A case
-- that runs 1.5 s of wall time with progress_every = 0.05 s runs once with stderr to a file and
-- once under script(1), which gives it a terminal.
local scc = require "scc"
local util = require "testutil"
local E = scc.expect

local tmp = os.tmpname()
local case = tmp .. "_progress.lua"
local script = [[
local scc = require "scc"
local s = scc.scene{ dim = 2, spacing = 0.01, dt_max = 1e-4, threads = 1 }
local pts = {}
for i = 0, 9 do for j = 0, 9 do pts[#pts + 1] = (i + 0.5) * 0.01; pts[#pts + 1] = (j + 0.5) * 0.01 end end
s:add_particles(s:material{ name = "w", viscosity = 1 }, pts)
local t0 = scc.clock()
s:run{ t_end = 1e3, progress_every = 0.05, on_step = function() return scc.clock() - t0 < 1.5 end }
]]

local function count(s, plain)
  local n, at = 0, 1
  while true do
    local i = s:find(plain, at, true)
    if not i then return n end
    n, at = n + 1, i + #plain
  end
end

scc.test("into a file: no progress line within the first 10 s, then the closing line", function()
  util.write(case, script)
  local code, _, err = util.run(("%q %q"):format(util.sccflow(), case), tmp)
  for _, p in ipairs{ case, tmp .. ".out", tmp .. ".err" } do os.remove(p) end
  E.equal(code, 0, "exit code (stderr: " .. tostring(err) .. ")")
  E.equal(count(err, "\r"), 0, "carriage returns in a file")
  local progress = 0
  for line in err:gmatch("[^\n]+") do
    if line:find("^t = ") then progress = progress + 1 end
  end
  E.equal(progress, 0, "progress lines in 1.5 s of wall time written to a file")
  E.that(err:find("done: t = ", 1, true), "the closing line: " .. err)
end)

scc.test("on a terminal: one line rewritten in place", function()
  local found = os.execute("command -v script >/dev/null 2>&1")
  if not found then
    print("script(1) is not installed: the terminal case is not checked")
    return
  end
  util.write(case, script)
  -- script -q -e -c CMD LOG: runs CMD on a pseudo-terminal, exits with its exit code
  local cmd = ("script -qec %q /dev/null"):format(("%q %q"):format(util.sccflow(), case))
  local code, out = util.run(cmd, tmp)
  for _, p in ipairs{ case, tmp .. ".out", tmp .. ".err" } do os.remove(p) end
  E.equal(code, 0, "exit code (output: " .. tostring(out) .. ")")
  local rewrites = count(out, "\r\27[K")
  E.that(rewrites >= 5, ("the line is rewritten every 0.05 s: %d rewrites in 1.5 s"):format(rewrites))
  -- all of them on one line: no line break from the first rewrite to the closing line
  local first, done = out:find("\r\27[K", 1, true), out:find("done: t = ", 1, true)
  E.that(first and done and done > first, "a progress line, then the closing line")
  local between = out:sub(first, done - 1)
  E.equal(count(between, "\n"), 1, "line breaks between the first rewrite and the closing line (the one ending it)")
end)
os.remove(tmp)  -- (os.tmpname made it; the runs use names beside it)
