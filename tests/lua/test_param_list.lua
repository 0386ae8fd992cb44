-- scc.param_list: a comma-separated list of numbers from --set (params) or a default given as
-- text or as a table; an item that is not a number stops with the parameter's name and the item.
local scc = require "scc"
local util = require "testutil"
local E = scc.expect

-- list == want, item by item, with the Lua number subtype (an integer stays an integer)
local function same(list, want, what)
  E.equal(type(list), "table", what .. ": type")
  E.equal(#list, #want, what .. ": length")
  for i = 1, #want do
    E.equal(list[i], want[i], what .. "[" .. i .. "]")
    E.equal(math.type(list[i]), math.type(want[i]), what .. "[" .. i .. "] subtype")
  end
end

local saved = params
local function with_params(p, fn)
  params = p
  local ok, err = pcall(fn)
  params = saved
  if not ok then error(err, 0) end
end

scc.test("a set list, a string default and a table default give arrays of numbers", function()
  with_params({ dts = "0.0005,0.002, 0.008", sizes = "10000,50000", one = 0.25, n = 3 }, function()
    same(scc.param_list("dts", "1,2"), { 0.0005, 0.002, 0.008 }, "set list over a string default")
    same(scc.param_list("sizes", { 1 }), { 10000, 50000 }, "set list over a table default")
    same(scc.param_list("one", "1,2"), { 0.25 }, "a single set number")
    same(scc.param_list("n", "10"), { 3 }, "a set integer")
    same(scc.param_list("times", "0.2,1,3"), { 0.2, 1, 3 }, "string default")
    same(scc.param_list("angles", "20,30,,45, ,"), { 20, 30, 45 }, "empty and blank items are skipped")
    same(scc.param_list("missing", 7), { 7 }, "number default")
    E.equal(scc.param_list("missing"), nil, "no value, no default")
  end)
  -- a table default is copied: changing the list leaves the default alone
  local default = { 1, 2.5, 4 }
  local list = scc.param_list("threads", default)
  same(list, { 1, 2.5, 4 }, "table default")
  E.that(list ~= default, "the list is a new table, not the default itself")
  list[1] = 99
  E.equal(default[1], 1, "the default after the list was changed")
  same(scc.param_list("threads", { "1", 2 }), { 1, 2 }, "numbers given as text in a table default")
end)

scc.test("an item that is not a number stops with the parameter and the item", function()
  with_params({ dts = "0.001,abc,0.004", flag = true }, function()
    E.error(function() scc.param_list("dts", "0.001") end,
            'scc.param_list: dts: item 2: expected a number, got "abc"', "bad item of a set list")
    E.error(function() scc.param_list("flag", "1") end, "scc.param_list: flag: expected a comma-separated list",
            "a boolean value")
  end)
  E.error(function() scc.param_list("times", "0.2,1s,3") end,
          'scc.param_list: times (default): item 2: expected a number, got "1s"', "bad item of a string default")
  E.error(function() scc.param_list("times", { 0.2, true }) end,
          "scc.param_list: times (default): item 2: expected a number, got boolean", "bad item of a table default")
  E.error(function() scc.param_list(3, "1") end, "scc.param_list: name: expected a string, got number", "bad name")
end)

scc.test("sccflow --set: a list and a single number, a bad item fails the script", function()
  local sccflow = util.sccflow()
  local tmp = os.tmpname()
  local case = tmp .. "_case.lua"
  util.write(case, [[
  local scc = require "scc"
  local l = scc.param_list("dts", "9")
  local t = {}
  for i, v in ipairs(l) do t[i] = math.type(v) .. ":" .. tostring(v) end
  print(table.concat(t, " "))
  ]])
  local code, out, err = util.run(("%q %q --set dts=0.0005,0.002,8 --quiet"):format(sccflow, case), tmp)
  E.equal(code, 0, "list: exit code (" .. tostring(err) .. ")")
  E.equal(out, "float:0.0005 float:0.002 integer:8\n", "list")
  code, out = util.run(("%q %q --set dts=0.004 --quiet"):format(sccflow, case), tmp)
  E.equal(out, "float:0.004\n", "a single number")
  code, out, err = util.run(("%q %q --set dts=0.004,x --quiet"):format(sccflow, case), tmp)
  E.equal(code, 1, "bad item: exit code")
  E.that(err:find('scc.param_list: dts: item 2: expected a number, got "x"', 1, true), err)
  for _, p in ipairs{ case, tmp, tmp .. ".out", tmp .. ".err" } do os.remove(p) end
end)
