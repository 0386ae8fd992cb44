-- Runs the ```lua examples of Markdown files, so that the docs cannot go stale (ctest docs.examples):
--   sccflow scripts/tools/doc_examples.lua --max-steps 5 --quiet --out /tmp/doc_out \
--           --set files=docs/scripting.md,docs/geometry.md,README.md
--   LUA_CPATH="build/?.so;;" lua5.4 scripts/tools/doc_examples.lua docs/scripting.md ...
-- (under sccflow --max-steps caps every scene:run, so the examples keep their real t_end and still
-- run in seconds; the stock interpreter runs them in full.)
--
-- The rules:
--   - The ```lua blocks of one file run in order as one chunk: a block sees the locals of the blocks
--     above it, as a reader does. `scc` is loaded before the first block (`local scc = require "scc"`).
--   - Lines outside the blocks become empty lines, so an error names the Markdown file's own line
--     ("docs/scripting.md:85: scene:walls: ...").
--   - A block holding a line `-- doc: skip` is not run (a fragment that cannot run on its own).
--   - `print(...)  --> text` checks what that line prints: the printed values joined by spaces must
--     equal text (runs of blanks count as one; "..." in text stands for any characters).
--   - Any failure (an error, a print that differs or is never reached) is reported with the file and
--     line, and the script ends with an error (exit 1).

local files = {}
for i = 1, #(arg or {}) do files[#files + 1] = arg[i] end
if #files == 0 and params and params.files then
  for f in tostring(params.files):gmatch("[^,]+") do files[#files + 1] = f end
end
if #files == 0 then
  error("doc_examples: no Markdown files given (arguments, or --set files=a.md,b.md under sccflow)", 0)
end

-- Blocks of a Markdown file: { first = line of the first code line, lines = {...}, skip = bool }.
local function blocks_of(path)
  local f, err = io.open(path, "r")
  if not f then error("doc_examples: cannot open " .. tostring(err), 0) end
  local blocks, cur, n = {}, nil, 0
  for line in f:lines() do
    n = n + 1
    if cur then
      if line:match("^%s*```%s*$") then
        blocks[#blocks + 1] = cur
        cur = nil
      else
        cur.lines[#cur.lines + 1] = line
        if line:match("^%s*%-%-%s*doc:%s*skip") then cur.skip = true end
      end
    elseif line:match("^%s*```lua%s*$") then
      cur = { first = n + 1, lines = {}, skip = false }
    end
  end
  f:close()
  if cur then error(("doc_examples: %s:%d: a ```lua block is not closed"):format(path, cur.first - 1), 0) end
  return blocks, n
end

local function normal(s) return (s:gsub("%s+", " "):gsub("^ ", ""):gsub(" $", "")) end

-- "..." in an expected text matches anything; everything else literally.
local function matches(got, want)
  local parts, pattern = {}, ""
  for piece in (want .. "..."):gmatch("(.-)%.%.%.") do parts[#parts + 1] = piece end
  for i, piece in ipairs(parts) do
    pattern = pattern .. piece:gsub("%p", "%%%0") .. (i < #parts and ".-" or "")
  end
  return got:match("^" .. pattern .. "$") ~= nil
end

local failures = {}
local function fail(msg)
  failures[#failures + 1] = msg
  io.stderr:write("doc_examples: FAIL ", msg, "\n")
end

local ran = 0
for _, path in ipairs(files) do
  local blocks, nlines = blocks_of(path)
  local text, expected = {}, {}
  for i = 1, nlines do text[i] = "" end
  text[1] = "local scc = require 'scc';"
  local run_blocks, skipped = 0, 0
  for _, b in ipairs(blocks) do
    if b.skip then
      skipped = skipped + 1
    else
      run_blocks = run_blocks + 1
      for k, line in ipairs(b.lines) do
        local ln = b.first + k - 1
        text[ln] = (ln == 1 and text[1] or "") .. line
        local want = line:match("print%b().-%-%->%s*(.-)%s*$")
        if want then expected[ln] = { text = normal(want), seen = false } end
      end
    end
  end
  local chunk, err = load(table.concat(text, "\n"), "@" .. path, "t")
  if not chunk then
    fail(err)
  else
    local real_print = print
    print = function(...)
      local info = debug.getinfo(2, "Sl")
      local parts = {}
      for i = 1, select("#", ...) do parts[i] = tostring((select(i, ...))) end
      local got = normal(table.concat(parts, " "))
      local e = info and info.source == "@" .. path and expected[info.currentline]
      if e then
        e.seen = true
        if not matches(got, e.text) then
          fail(("%s:%d: printed %q, the doc says %q"):format(path, info.currentline, got, e.text))
        end
      end
      real_print(...)
    end
    local ok, e = xpcall(chunk, function(m) return debug.traceback(tostring(m), 2) end)
    print = real_print
    if not ok then fail(e) end
    for ln, x in pairs(expected) do
      if ok and not x.seen then fail(("%s:%d: this print was never reached"):format(path, ln)) end
    end
  end
  ran = ran + run_blocks
  local n_expect = 0
  for _ in pairs(expected) do n_expect = n_expect + 1 end
  print(("doc_examples: %s: %d blocks run, %d skipped, %d printed values checked"):format(path, run_blocks, skipped, n_expect))
end
if #failures > 0 then
  error(("doc_examples: %d failure(s), the first: %s"):format(#failures, failures[1]), 0)
end
print(("doc_examples: ok (%d blocks in %d files)"):format(ran, #files))
