-- scripts/tools/doc_examples.lua (ctest docs.examples) catches a stale doc: a block that raises an
-- error, a print that differs from its "--> text" and one never reached, each named by the
-- Markdown line; a "-- doc: skip" block is not run; a good document passes. Written with scc.test
-- and scc.expect (run as a plain script, each test runs at once and the first failure stops it).
local scc = require "scc"
local E = scc.expect
local bindir = assert(os.getenv("SCC_BINARY_DIR"), "SCC_BINARY_DIR must name the build directory")
local srcdir = assert(os.getenv("SCC_SOURCE_DIR"), "SCC_SOURCE_DIR must name the source directory")
local tool = srcdir .. "/scripts/tools/doc_examples.lua"
local tmp = os.tmpname()
os.remove(tmp)  -- only its name is used, as a prefix

local util = require "testutil"
local write = util.write
local function read(path) return util.read(path) or "" end
local function run(md)
  local ok, how, code = os.execute(("%q %q --quiet --max-steps 2 --out %q --set files=%q >%q 2>%q")
    :format(bindir .. "/sccflow", tool, tmp .. "_out", md, tmp .. ".out", tmp .. ".err"))
  E.equal(how, "exit", "sccflow did not exit normally")
  local out, err = read(tmp .. ".out"), read(tmp .. ".err")
  os.remove(tmp .. ".out")
  os.remove(tmp .. ".err")
  os.execute(("rm -rf %q"):format(tmp .. "_out"))
  return code, out, err
end
local function has(s, part, what)
  E.that(s:find(part, 1, true), ("%s: expected %q in:\n%s"):format(what, part, s))
end

scc.test("a good page passes: blocks share their locals, prints checked, skip blocks skipped", function()
  local good = tmp .. "_good.md"
  write(good, table.concat({
    "# A page",                                          -- 1
    "```lua",                                            -- 2
    "local x = 6 * 7",                                   -- 3
    "print(x, scc.version ~= nil)   --> 42 true",        -- 4
    "```",                                               -- 5
    "Text between the blocks.",                          -- 6
    "```lua",                                            -- 7
    "print(x / 4)   --> 10.5",                           -- 8: sees x of the first block
    "print(math.pi)  --> 3.14...",                       -- 9
    "```",                                               -- 10
    "```lua",                                            -- 11
    "-- doc: skip",                                      -- 12
    "this is not Lua",                                   -- 13
    "```",                                               -- 14
  }, "\n") .. "\n")
  local code, out, err = run(good)
  E.equal(code, 0, "exit code of a good page (" .. out .. err .. ")")
  has(out, "2 blocks run, 1 skipped, 3 printed values checked", "good page")
  os.remove(good)
end)

scc.test("a stale page fails: a wrong print and one never reached, by Markdown line", function()
  local bad = tmp .. "_bad.md"
  write(bad, table.concat({
    "# A stale page",                                    -- 1
    "```lua",                                            -- 2
    "print(1 + 1)   --> 3",                              -- 3: differs
    "if false then print('x') --> x",                    -- 4: never reached
    "end",                                               -- 5
    "```",                                               -- 6
  }, "\n") .. "\n")
  local code, _, err = run(bad)
  E.equal(code, 1, "exit code of a stale page")
  has(err, bad .. ":3: printed \"2\", the doc says \"3\"", "a wrong print")
  has(err, bad .. ":4: this print was never reached", "a print never reached")
  os.remove(bad)
end)

scc.test("an error in a block fails, named by its Markdown line", function()
  local broken = tmp .. "_broken.md"
  write(broken, "# Title\n\n```lua\nlocal s = scc.scene{ spacing = -1 }\n```\n")
  local code, _, err = run(broken)
  E.equal(code, 1, "exit code of a page with an error")
  has(err, broken .. ":4: scc.scene: spacing: expected > 0, got -1", "an error names the Markdown line")
  os.remove(broken)
end)

