-- Table 8 and Eq. 20's R_e over packing seeds: for each two-phase L-box run given (the .h5 file
-- of scripts/cases/lbox_sidpmp.lua), the CA volume fraction of zones A-D (total, upper and lower
-- layer) at its last frame, R_e against Table 8's measured means, and per method the mean and
-- the spread (smallest, largest, sample standard deviation) of R_e over the runs, beside the
-- paper's own (Table 9), and each zone's fractions as mean +- sample standard deviation. A run
-- still going is read at its last frame and marked so: its figures are not those at rest.
--   sccflow scripts/tools/table8.lua --set runs=si_dpmp:A.h5,si_dpmp:B.h5,dpmp:C.h5 [--set spacing=0.01]
--     [--set record=docs/data/table8_runs.csv] [--set from=docs/data/table8_runs.csv]
-- runs: method:file pairs, comma-separated (method si_dpmp or dpmp); a file that does not exist
-- yet (a run not started) is listed as missing. A run is "at rest" when a file named done sits
-- beside its .h5, "t_end" with a file named ended (scripts/studies/table8.sh writes them when the
-- case ends by its rest rule or at t_end), else "going".
-- record: a CSV of finished runs (one row each; tracked in the repository, because a run's frames
-- do not outlive the machine that made them): every run given that is at rest or at t_end and has
-- no row yet (same method, seed and spacing) gets one, with its zones, R_e, heights and front at
-- its last frame, and from the files beside it (scripts/studies/table8.sh's layout: the run's
-- directory METHOD_sSEED holding run.log, lbox_sidpmp_heights.csv and engine) the time it came to
-- rest, its steps, wall time and the engine commit(s) it ran with. A row already there is kept:
-- delete it to record the run again.
-- from: a CSV of that form whose rows at the spacing given enter the table and the mean and spread
-- (the runs of earlier sessions); defaults to record. A run given in runs that has a row there is
-- shown once, from its row.
local scc = require "scc"
local lbox = require "scc.lbox"
local seg = require "scc.segregation"
local paper = require "scc.aggregates.paper"

local list = scc.param("runs", "")
local spacing = scc.param("spacing", 0.01)
local record = scc.param("record", "")
local from = scc.param("from", record)
if list == "" and from == "" then
  error("table8: runs: expected method:file pairs, e.g. --set runs=si_dpmp:out/a/lbox_sidpmp.h5 (or --set from=CSV)")
end
if type(spacing) ~= "number" or not (spacing > 0) then
  error("table8: spacing: expected > 0 (m), got " .. tostring(spacing))
end

local zones = seg.lbox_zones{ options = { dim = 3, zones = lbox.defaults.zones } }
local t8 = paper.table8
local names = { "A", "B", "C", "D" }

-- The registry's columns, in order. Fractions in percent, lengths in mm, times in s.
local columns = { "method", "seed", "spacing_mm", "state", "t_rest_s", "t_last_s", "steps", "wall_s" }
for _, z in ipairs(names) do
  for _, layer in ipairs{ "total", "upper", "lower" } do columns[#columns + 1] = z .. "_" .. layer end
end
for _, c in ipairs{ "R_e", "h1_mm", "h2_mm", "h3_mm", "h4_mm", "front_mm", "engine", "note" } do columns[#columns + 1] = c end

local function exists(path)
  local fh = io.open(path, "rb")
  if fh then fh:close() end
  return fh ~= nil
end

local function split(line)
  local out = {}
  for v in (line .. ","):gmatch("([^,]*),") do out[#out + 1] = v end
  return out
end

-- The rows of a registry CSV (none if the file does not exist), each a table by column name, with
-- the numbers as numbers (nan where empty or "nan").
local function read_registry(path)
  local rows = {}
  local fh = io.open(path, "r")
  if not fh then return rows end
  local header, n = nil, 0
  for line in fh:lines() do
    n = n + 1
    line = line:gsub("\r$", "")
    if line ~= "" then
      local v = split(line)
      if not header then
        header = v
        for k, c in ipairs(columns) do
          if header[k] ~= c then
            fh:close()
            error(("table8: %s: column %d is '%s', expected '%s' (the registry's header: %s)"):format(path, k,
                  tostring(header[k]), c, table.concat(columns, ",")))
          end
        end
      else
        if #v ~= #columns then
          fh:close()
          error(("table8: %s:%d: %d values, expected %d"):format(path, n, #v, #columns))
        end
        local row = {}
        for k, c in ipairs(columns) do
          local x = v[k]
          if c == "method" or c == "state" or c == "engine" or c == "note" then row[c] = x
          else
            local num = (x == "" or x == "nan") and 0 / 0 or tonumber(x)
            if not num then
              fh:close()
              error(("table8: %s:%d: %s: expected a number, got '%s'"):format(path, n, c, x))
            end
            row[c] = num
          end
        end
        rows[#rows + 1] = row
      end
    end
  end
  fh:close()
  return rows
end

local function key(method, seed, mm) return ("%s/%d/%g"):format(method, seed, mm) end

-- What the files beside a run's .h5 say (table8.sh's layout): time at rest, steps, wall time from
-- run.log; the last heights and front from the case's heights series; the engine commit(s).
local function beside_info(run)
  local dir = run:match("^(.*)/[^/]*$") or "."
  local info = { t_rest = 0 / 0, steps = 0 / 0, wall = 0 / 0, h = { 0 / 0, 0 / 0, 0 / 0, 0 / 0 }, front = 0 / 0, engine = "unknown" }
  local fh = io.open(dir .. "/run.log", "r")
  if fh then
    for line in fh:lines() do
      local t = line:match("^flow stopped at t = ([%d%.]+) s")
      if t then info.t_rest = tonumber(t) end
      local steps, wall = line:match("^(%d+) steps; wall time ([%d%.]+) s")
      if steps then info.steps, info.wall = tonumber(steps), tonumber(wall) end
    end
    fh:close()
  end
  fh = io.open((run:gsub("%.h5$", "_heights.csv")), "r")
  if fh then
    local last
    for line in fh:lines() do if line:match("^[%d%.]") then last = line end end
    fh:close()
    if last then
      local v = split(last)
      for k = 1, 4 do info.h[k] = 1000 * (tonumber(v[k + 1]) or 0 / 0) end
      info.front = 1000 * (tonumber(v[6]) or 0 / 0)
    end
  end
  fh = io.open(dir .. "/engine", "r")
  if fh then
    local seen, list_e = {}, {}
    for line in fh:lines() do
      local e = line:match("^%s*(%S+)")
      if e and not seen[e] then seen[e] = true; list_e[#list_e + 1] = e end
    end
    fh:close()
    if #list_e > 0 then info.engine = table.concat(list_e, "+") end
  end
  -- A run paused for measurements beside it (kill -STOP) has a file "pauses" in its directory,
  -- a line per pause that says "for N s"; the row's note gives their sum and the running time
  -- (wall_s stays the wall time the run printed).
  fh = io.open(dir .. "/pauses", "r")
  if fh then
    local paused = 0
    for line in fh:lines() do paused = paused + (tonumber(line:match("for (%d+%.?%d*) s")) or 0) end
    fh:close()
    info.note = ("paused %.0f s (kill -STOP; the run's pauses file): %.0f s running"):format(paused, info.wall - paused)
  end
  return info
end

local function fmt(v, f) return v == v and (f or "%.2f"):format(v) or "nan" end

local function row_line(r)
  local out = {}
  for _, c in ipairs(columns) do
    local v = r[c]
    if type(v) == "number" then
      out[#out + 1] = (c == "seed" or c == "steps") and fmt(v, "%d") or fmt(v, c == "spacing_mm" and "%g" or "%.2f")
    else
      out[#out + 1] = tostring(v or ""):gsub(",", ";")
    end
  end
  return table.concat(out, ",")
end

-- The registry's rows at this spacing (the mean and spread are over seeds at one resolution).
local registry = {}
for _, r in ipairs(from ~= "" and read_registry(from) or {}) do
  if math.abs(r.spacing_mm - 1000 * spacing) < 1e-9 then registry[#registry + 1] = r end
end
local have = {}
for _, r in ipairs(registry) do have[key(r.method, r.seed, r.spacing_mm)] = true end

local pct = function(v) return v == v and ("%5.1f"):format(v) or "    -" end
print(("CA volume fraction [%%] per zone at each run's last frame: total (upper / lower); Table 8's measured means: " ..
       "A %.1f B %.1f C %.1f D %.1f"):format(t8.total[1], t8.total[2], t8.total[3], t8.total[4]))
print(("%-8s %-44s %7s  %-7s %-20s %-20s %-20s %-20s %7s"):format("method", "run", "t (s)", "state", "A", "B", "C", "D", "R_e (%)"))
local by_method, order = {}, {}
local function count(method, re, rest, z)
  if not by_method[method] then by_method[method] = {}; order[#order + 1] = method end
  local m = by_method[method]
  m[#m + 1] = { re = re, rest = rest, z = z }
end
local function print_row(method, label, t, state, z, re)
  local cells = {}
  for k = 1, 4 do cells[k] = ("%s (%s / %s)"):format(pct(z[k][1]), pct(z[k][2]), pct(z[k][3])) end
  print(("%-8s %-44s %7.2f  %-7s %-20s %-20s %-20s %-20s %7s"):format(method, label, t, state, cells[1], cells[2], cells[3],
        cells[4], re == re and ("%.2f"):format(re) or "-"))
end

for _, r in ipairs(registry) do
  local z = {}
  for k, name in ipairs(names) do z[k] = { r[name .. "_total"], r[name .. "_upper"], r[name .. "_lower"] } end
  print_row(r.method, ("%s:seed=%d"):format(from, r.seed), r.t_last_s, r.state, z, r.R_e)
  if r.R_e == r.R_e then count(r.method, r.R_e, r.state == "at rest", z) end
end

local new_rows = {}
for item in list:gmatch("[^,]+") do
  local method, run = item:match("^%s*([%w_]+):(.+)$")
  if not method or (method ~= "si_dpmp" and method ~= "dpmp") then
    error("table8: runs: expected method:file with method si_dpmp or dpmp, got '" .. item .. "'")
  end
  if not run:match("%.h5$") then error("table8: runs: '" .. run .. "' is not a run's .h5 file") end
  local seed = tonumber(run:match(method .. "_s(%d+)/[^/]*%.h5$") or "")
  local mm = 1000 * spacing
  if seed and have[key(method, seed, mm)] then goto continue end  -- shown from its row above
  do
    local files = exists(run) and seg.frame_files(run) or {}
    local frame_file = files[#files]
    if not frame_file then
      print(("%-8s %-44s %7s  %-7s"):format(method, run, "-", "missing"))
      goto continue
    end
    local frame = scc.read_frame(frame_file, { "position", "kind", "body" })
    local res = seg.zones(seg.frame_particles(frame, 3), zones, { spacing = spacing })
    local sim, empty, z = {}, false, {}
    for k, r in ipairs(res) do
      sim[k] = 100 * r.total
      empty = empty or r.total ~= r.total
      z[k] = { 100 * r.total, 100 * r.upper, 100 * r.lower }
    end
    local beside = function(name) return (run:gsub("[^/]*%.h5$", name)) end
    local state = exists(beside("done")) and "at rest" or exists(beside("ended")) and "t_end" or "going"
    local re = not empty and seg.deviation(sim, t8.total) or 0 / 0
    print_row(method, run, frame.time, state, z, re)
    if re == re then count(method, re, state == "at rest", z) end
    if record ~= "" and state ~= "going" then
      if not seed then
        error(("table8: record: the seed of %s is not known: its directory is not named %s_sSEED " ..
               "(scripts/studies/table8.sh's layout)"):format(run, method))
      end
      local info = beside_info(run)
      local row = { method = method, seed = seed, spacing_mm = mm, state = state, t_rest_s = info.t_rest,
                    t_last_s = frame.time, steps = info.steps, wall_s = info.wall, R_e = re, h1_mm = info.h[1],
                    h2_mm = info.h[2], h3_mm = info.h[3], h4_mm = info.h[4], front_mm = info.front,
                    engine = info.engine, note = info.note or "" }
      for k, name in ipairs(names) do
        row[name .. "_total"], row[name .. "_upper"], row[name .. "_lower"] = z[k][1], z[k][2], z[k][3]
      end
      new_rows[#new_rows + 1] = row
    end
  end
  ::continue::
end

if #new_rows > 0 then
  local fresh = not exists(record)
  local fh = assert(io.open(record, "a"))
  if fresh then fh:write(table.concat(columns, ","), "\n") end
  for _, r in ipairs(new_rows) do fh:write(row_line(r), "\n") end
  fh:close()
  print(("recorded %d run(s) in %s"):format(#new_rows, record))
end

-- Mean and sample standard deviation (NaN for fewer than two) of value(r) over the runs m.
local function mean_sd(m, value)
  local sum, sq = 0, 0
  for _, r in ipairs(m) do sum = sum + value(r) end
  local mean = sum / #m
  for _, r in ipairs(m) do sq = sq + (value(r) - mean) ^ 2 end
  return mean, #m > 1 and math.sqrt(sq / (#m - 1)) or 0 / 0
end

print()
for _, method in ipairs(order) do
  local m, lo, hi, resting = by_method[method], math.huge, -math.huge, 0
  for _, r in ipairs(m) do
    lo, hi = math.min(lo, r.re), math.max(hi, r.re)
    if r.rest then resting = resting + 1 end
  end
  local mean, sd = mean_sd(m, function(r) return r.re end)
  print(("%s: R_e over %d run(s) (%d at rest): mean %.2f %%, smallest %.2f, largest %.2f, standard deviation %s; " ..
         "paper (Table 9, No. 1) %.1f %%"):format(method, #m, resting, mean, lo, hi, sd == sd and ("%.2f"):format(sd) or "-",
         paper.table9[1][method]))
  -- The zones over the same runs: mean and sample standard deviation of each fraction.
  local cells = {}
  for k = 1, 4 do
    local parts = {}
    for layer = 1, 3 do
      local zm, zs = mean_sd(m, function(r) return r.z[k][layer] end)
      parts[layer] = zs == zs and ("%.1f +- %.1f"):format(zm, zs) or ("%.1f"):format(zm)
    end
    cells[k] = ("%s %s (%s / %s)"):format(names[k], parts[1], parts[2], parts[3])
  end
  print(("%s: zones over the same runs, mean (+- standard deviation) [%%], total (upper / lower): %s"):format(method,
        table.concat(cells, ", ")))
end
