-- Writes or checks the tables of scc.scene{} and scene:run{} keys in docs/scripting.md. They are
-- generated from the parameter registry (SCC_SCENE_PARAMETERS, SCC_RUN_PARAMETERS in
-- engine/include/scc/sim/scene.hpp, plus the keys the bindings read themselves) through
-- scc.parameters(), so the docs cannot go stale: ctest's docs.parameters runs --check.
--
--   LUA_CPATH="build/?.so;;" lua5.4 scripts/tools/doc_parameters.lua --write docs/scripting.md
--   LUA_CPATH="build/?.so;;" lua5.4 scripts/tools/doc_parameters.lua --check docs/scripting.md
--   sccflow scripts/tools/doc_parameters.lua --set mode=check --set file=docs/scripting.md
--
-- A table sits between the lines "<!-- BEGIN GENERATED <name> -->" and "<!-- END GENERATED <name> -->",
-- name "scene parameters" or "run parameters".
local scc = require "scc"

local mode, file = arg and arg[1], arg and arg[2]
if params then mode, file = mode or ("--" .. tostring(params.mode)), file or params.file end
if (mode ~= "--write" and mode ~= "--check") or not file then
  io.stderr:write("usage: doc_parameters.lua --write|--check FILE.md\n")
  os.exit(2)
end

local function number(v)
  if math.type(v) == "integer" then return tostring(v) end
  return (("%.6g"):format(v):gsub("e([-+])0*(%d)", "e%1%2"):gsub("e%+", "e"))
end

local function default(p)
  local v = p.default
  if p.binding then return v == "none" and "none" or "`" .. v .. "`" end
  if type(v) == "number" then return number(v) end
  if type(v) == "boolean" then return tostring(v) end
  if type(v) == "string" then return '`"' .. v .. '"`' end
  local parts = {}
  for i, x in ipairs(v) do parts[i] = number(x) end
  return "`{" .. table.concat(parts, ", ") .. "}`"
end

local function cell(s) return (s:gsub("|", "\\|")) end

local function table_of(list)
  local out = { "| key | default | unit | allowed | meaning |", "|---|---|---|---|---|" }
  for _, p in ipairs(list) do
    local key = "`" .. p.key .. "`"
    for _, a in ipairs(p.aliases) do key = key .. " (or `" .. a .. "`)" end
    local allowed = p.allowed ~= "" and cell(p.allowed) or "-"
    out[#out + 1] = ("| %s | %s | %s | %s | %s |"):format(key, cell(default(p)), p.unit, allowed, cell(p.doc))
  end
  return table.concat(out, "\n")
end

local all = scc.parameters()
local generated = { ["scene parameters"] = table_of(all.scene), ["run parameters"] = table_of(all.run) }

local f = assert(io.open(file, "r"))
local text = f:read("a")
f:close()

local new, stale = text, {}
for name, body in pairs(generated) do
  local begin_mark, end_mark = "<!-- BEGIN GENERATED " .. name .. " -->", "<!-- END GENERATED " .. name .. " -->"
  local b0, b1 = new:find(begin_mark, 1, true)
  local e0, e1 = new:find(end_mark, 1, true)
  if not b0 or not e0 or e0 < b1 then
    io.stderr:write(("%s: no block %q ... %q\n"):format(file, begin_mark, end_mark))
    os.exit(1)
  end
  local old = new:sub(b1 + 1, e0 - 1)
  local want = "\n" .. body .. "\n"
  if old ~= want then stale[#stale + 1] = name end
  new = new:sub(1, b1) .. want .. new:sub(e0)
end
table.sort(stale)

if mode == "--write" then
  if #stale > 0 then
    local out = assert(io.open(file, "w"))
    out:write(new)
    out:close()
  end
  print(("%s: %s"):format(file, #stale > 0 and "updated " .. table.concat(stale, ", ") or "up to date"))
elseif #stale > 0 then
  io.stderr:write(("%s: the tables of %s differ from the parameter registry; regenerate them with\n" ..
                   "  LUA_CPATH=\"build/?.so;;\" lua5.4 scripts/tools/doc_parameters.lua --write %s\n")
                  :format(file, table.concat(stale, " and "), file))
  os.exit(1)
else
  print(file .. ": tables up to date")
end
