-- scc.test, scc.expect and scc.run_tests: script-based test suites (docs/scripting.md, "Test
-- suites"). This file is compiled into the module (bindings/CMakeLists.txt embeds it) and run by
-- luaopen_scc with the module table as its argument, so a stock lua5.4 with scc.so has it too.
--
--   scc.test("name", function() ... end)      a test: under scc.run_tests (sccflow test) it is
--                                             collected and run later; otherwise it runs at once
--   scc.expect.near(value, expected, tol, what)   |value - expected| <= tol (NaN fails)
--   scc.expect.between(value, lo, hi, what)       lo <= value <= hi
--   scc.expect.equal(value, expected, what)       value == expected
--   scc.expect.that(condition, what)              condition is true (not false or nil)
--   scc.expect.error(fn, text, what)              fn() raises an error whose message holds text
--   scc.run_tests(file) -> passed, failed         loads file, runs the tests it registers
--
-- A failed expectation raises a Lua error "<file>:<line>: <what>: expected ..., got ..." at the
-- line of the expectation, which ends its test (the following tests of the file still run).
local scc = ...
local clock = scc.clock

local collecting = nil  -- while scc.run_tests loads a file: the list of its tests

-- A value as the messages show it: numbers with 6 significant digits, strings quoted.
local function show(v)
  if math.type(v) == "float" then return string.format("%.6g", v) end
  if type(v) == "string" then return string.format("%q", v) end
  return tostring(v)
end

local function label(what)
  if what == nil then return "" end
  return tostring(what) .. ": "
end

-- Misuse of an expectation (a wrong argument) is an error of the test script, named as such.
local function need_number(fname, key, v, level)
  if type(v) ~= "number" then
    error(string.format("%s: %s: expected a number, got %s", fname, key, type(v) == "nil" and "nil" or show(v)), level + 1)
  end
end

local expect = {}

function expect.near(value, expected, tolerance, what)
  need_number("scc.expect.near", "expected", expected, 2)
  need_number("scc.expect.near", "tolerance", tolerance, 2)
  if not (tolerance >= 0) then
    error("scc.expect.near: tolerance: expected >= 0, got " .. show(tolerance), 2)
  end
  if type(value) ~= "number" then
    error(string.format("%sexpected %s +- %s, got %s", label(what), show(expected), show(tolerance), show(value)), 2)
  end
  local off = math.abs(value - expected)
  if not (off <= tolerance) then  -- NaN fails too
    error(string.format("%sexpected %s +- %s, got %s (off by %s)", label(what), show(expected), show(tolerance),
                        show(value), show(off)), 2)
  end
  return value
end

function expect.between(value, lo, hi, what)
  need_number("scc.expect.between", "lo", lo, 2)
  need_number("scc.expect.between", "hi", hi, 2)
  if type(value) ~= "number" or not (value >= lo and value <= hi) then
    error(string.format("%sexpected in [%s, %s], got %s", label(what), show(lo), show(hi), show(value)), 2)
  end
  return value
end

function expect.equal(value, expected, what)
  if value ~= expected then
    error(string.format("%sexpected %s, got %s", label(what), show(expected), show(value)), 2)
  end
  return value
end

function expect.that(condition, what)
  if not condition then
    error(what ~= nil and tostring(what) or "expectation failed", 2)
  end
  return condition
end

function expect.error(fn, text, what)
  if type(fn) ~= "function" then
    error("scc.expect.error: fn: expected a function, got " .. show(fn), 2)
  end
  if text ~= nil and type(text) ~= "string" then
    error("scc.expect.error: text: expected a string, got " .. show(text), 2)
  end
  local ok, msg = pcall(fn)
  if ok then
    error(string.format("%sexpected an error%s, got none", label(what),
                        text and (" with " .. show(text)) or ""), 2)
  end
  msg = tostring(msg)
  if text and not msg:find(text, 1, true) then
    error(string.format("%sexpected an error with %s, got %s", label(what), show(text), show(msg)), 2)
  end
  return msg
end

scc.expect = expect

local function message_handler(e)
  local m = type(e) == "string" and e or tostring(e)
  local tb = os.getenv("SCC_TRACEBACK")
  if tb and tb ~= "" and tb ~= "0" then return debug.traceback(m, 2) end
  return m
end

-- Runs one test, prints its line; returns true when it passed.
local function run_one(prefix, name, fn)
  local t0 = clock()
  local ok, msg = xpcall(fn, message_handler)
  local dt = clock() - t0
  if ok then
    io.write(string.format("pass  %s%s  (%.2f s)\n", prefix, name, dt))
  else
    io.write(string.format("FAIL  %s%s  (%.2f s): %s\n", prefix, name, dt, msg))
  end
  io.flush()
  return ok, msg
end

function scc.test(name, fn)
  if type(name) ~= "string" or name == "" then
    error("scc.test: name: expected a non-empty string, got " .. show(name), 2)
  end
  if type(fn) ~= "function" then
    error("scc.test: " .. name .. ": expected a function, got " .. show(fn), 2)
  end
  if collecting then
    for _, t in ipairs(collecting) do
      if t.name == name then error("scc.test: two tests named " .. show(name), 2) end
    end
    collecting[#collecting + 1] = { name = name, fn = fn }
    return
  end
  -- Not in a suite (a test file run as a script): run now, stop the script on a failure.
  local ok, msg = run_one("", name, fn)
  if not ok then error("test " .. show(name) .. " failed", 2) end
end

function scc.run_tests(file)
  if type(file) ~= "string" then
    error("scc.run_tests: file: expected a string, got " .. show(file), 2)
  end
  if collecting then error("scc.run_tests: called while a test file is being loaded", 2) end
  local prefix = (file:match("([^/\\]+)$") or file) .. ": "
  local chunk, err = loadfile(file)
  local tests = {}
  if chunk then
    collecting = tests
    local ok, e = xpcall(chunk, message_handler)
    collecting = nil
    if not ok then err = e end
  end
  if err then
    io.write(string.format("FAIL  %s(loading the file): %s\n", prefix, err))
    io.flush()
    return 0, 1
  end
  local passed, failed = 0, 0
  for _, t in ipairs(tests) do
    if run_one(prefix, t.name, t.fn) then passed = passed + 1 else failed = failed + 1 end
  end
  if #tests == 0 then
    io.write(string.format("FAIL  %s(no tests): the file registers no scc.test\n", prefix))
    failed = failed + 1
  end
  return passed, failed
end
