-- Script-based test suites: scc.expect's messages, scc.run_tests, `sccflow test DIR` (one line per
-- test, "N passed, N failed", exit 1 on a failure) and `sccflow --list`.
local scc = require "scc"
local bindir = assert(os.getenv("SCC_BINARY_DIR"), "SCC_BINARY_DIR must name the build directory")
local srcdir = assert(os.getenv("SCC_SOURCE_DIR"), "SCC_SOURCE_DIR must name the source directory")
local sccflow = bindir .. "/sccflow"
local E = scc.expect
local tmp = os.tmpname()

-- The message of the error fn raises, or nil.
local function message(fn)
  local ok, e = pcall(fn)
  return (not ok) and tostring(e) or nil
end
local function has(s, part, what)
  E.that(s and s:find(part, 1, true), ("%s: expected %q in %q"):format(what, part, tostring(s)))
end

scc.test("scc.expect: values returned, failures named by place, what and numbers", function()
  -- expectations that hold return their value; failures name the place, what and the numbers
  E.equal(E.near(1.0, 1.05, 0.1), 1.0)
  E.equal(E.between(2, 1, 3), 2)
  E.equal(E.equal("a", "a"), "a")
  E.that(E.that(true))
  E.that(E.error(function() error("boom 42") end, "boom").."" ~= "")
  local line = debug.getinfo(1, "l").currentline + 1  -- the line of the E.near below
  has(message(function() E.near(1.3, 1.0, 0.1, "h_I") end),
      "test_suite_runner.lua:" .. line .. ": h_I: expected 1 +- 0.1, got 1.3 (off by 0.3)", "near")
  has(message(function() E.near(0 / 0, 1.0, 0.1, "h") end), "h: expected 1 +- 0.1, got", "near NaN")
  has(message(function() E.near(nil, 1.0, 0.1, "h") end), "h: expected 1 +- 0.1, got nil", "near nil")
  has(message(function() E.near(1, 1, -1) end), "scc.expect.near: tolerance: expected >= 0, got -1", "near misuse")
  has(message(function() E.near(1, "x", 1) end), "scc.expect.near: expected: expected a number, got \"x\"", "near misuse")
  has(message(function() E.between(5, 0, 1, "front") end), "front: expected in [0, 1], got 5", "between")
  has(message(function() E.equal(3, 2, "steps") end), "steps: expected 2, got 3", "equal")
  has(message(function() E.that(false, "the gate is open") end), "the gate is open", "that")
  has(message(function() E.that(nil) end), "expectation failed", "that without text")
  has(message(function() E.error(function() end, "x", "f") end), "f: expected an error with \"x\", got none", "error none")
  has(message(function() E.error(function() error("other") end, "x") end), "expected an error with \"x\", got", "error text")
  has(message(function() scc.test(1, function() end) end), "scc.test: name: expected a non-empty string, got 1", "test name")
  has(message(function() scc.test("t", 5) end), "scc.test: t: expected a function, got 5", "test fn")
end)

scc.test("scc.run_tests: a failing suite, a file that does not load", function()
  -- scc.run_tests in this interpreter: the failing suite of tests/suites/failing
  local suite = srcdir .. "/tests/suites/failing/test_failing.lua"
  local p, f = scc.run_tests(suite)
  E.that(p == 2 and f == 1, ("run_tests: expected 2 passed, 1 failed, got %s, %s"):format(p, f))
  -- a file that does not load is one failure
  local bad = tmp .. "_test_bad.lua"
  local fh = assert(io.open(bad, "w"))
  fh:write("local scc = require 'scc'\nscc.test('x', function() end)\nerror('setup broke')\n")
  fh:close()
  p, f = scc.run_tests(bad)
  E.that(p == 0 and f == 1, "a file that fails to load: one failure")
end)

-- sccflow test DIR: exit code, one line per test, the message, the summary
local function run(args)
  local _, how, code = os.execute(("%q %s >%q 2>%q"):format(sccflow, args, tmp .. ".out", tmp .. ".err"))
  E.equal(how, "exit", "sccflow did not exit normally")
  local function read(path)
    local h = io.open(path, "r")
    local s = h and h:read("a") or ""
    if h then h:close() end
    return s
  end
  return code, read(tmp .. ".out"), read(tmp .. ".err")
end

scc.test("sccflow test DIR: one line per test, the summary, exit code 1", function()
  local code, out, err = run(("test %q"):format(srcdir .. "/tests/suites/failing"))
  E.equal(code, 1, "sccflow test with a failing test: expected exit 1, got " .. tostring(code))
  has(out, "pass  test_failing.lua: a scene runs two steps  (", "pass line")
  has(out, "FAIL  test_failing.lua: free fall is slower than it is  (", "FAIL line")
  has(out, "test_failing.lua:15: fall height (m): expected 1 +- 0.01, got 1.22625 (off by 0.22625)", "message")
  has(out, "pass  test_failing.lua: a bad scene is an error", "third test runs after the failure")
  has(out, "\n2 passed, 1 failed (", "summary")
  local lines = 0
  for _ in out:gmatch("[^\n]+") do lines = lines + 1 end
  E.equal(lines, 4, "one line per test and the summary, got:\n" .. out)
  E.equal(err, "", "nothing on stderr, got: " .. err)
end)

scc.test("sccflow test FILE: a passing suite exits 0; command-line errors", function()
  -- a suite that passes: exit 0 (the single file form)
  local good = tmp .. "_test_good.lua"
  local fh = assert(io.open(good, "w"))
  fh:write("local scc = require 'scc'\nscc.test('one', function() scc.expect.near(2, 2, 0) end)\n")
  fh:close()
  local code, out, err, _ = run(("test %q"):format(good))
  E.equal(code, 0, "a passing suite: expected exit 0, got " .. tostring(code) .. "\n" .. out)
  has(out, "1 passed, 0 failed", "summary of a passing suite")
  -- errors of the command line
  code, _, err = run(("test %q"):format(srcdir .. "/tests/suites/empty"))
  E.equal(code, 1, "no test files: exit 1")
  has(err, "sccflow: error: test: no test_*.lua files in", "no test files")
  code, _, err = run("test")
  E.equal(code, 2, "test without a directory: exit 2")
  has(err, "test: expected a directory or test file", "test without a directory")
end)

scc.test("sccflow --list names the shipped cases", function()
  -- sccflow --list: every case of scripts/cases with its first comment line
  local code, out = run("--list")
  E.equal(code, 0, "--list: exit 0")
  has(out, "cases in " .. srcdir .. "/scripts/cases (source tree):", "--list header")
  has(out, "  default       The default case (sccflow with no script)", "--list default")
  for _, name in ipairs{ "dam_break", "lbox_bingham", "lbox_spmp", "slump_flow" } do has(out, "  " .. name .. " ", "--list " .. name) end

  for _, path in ipairs{ tmp, tmp .. ".out", tmp .. ".err", tmp .. "_test_bad.lua", tmp .. "_test_good.lua" } do
    os.remove(path)
  end
end)
