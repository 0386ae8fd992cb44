-- Table 8 and Eq. 20's R_e over packing seeds: for each two-phase L-box run given (the .h5 file
-- of scripts/cases/lbox_sidpmp.lua), the CA volume fraction of zones A-D (total, upper and lower
-- layer) at its last frame, R_e against Table 8's measured means, and per method the mean and
-- the spread (smallest, largest, sample standard deviation) of R_e over the runs, beside the
-- paper's own (Table 9). A run still going is read at its last frame and marked so: its figures
-- are not those at rest.
--   sccflow scripts/tools/table8.lua --set runs=si_dpmp:A.h5,si_dpmp:B.h5,dpmp:C.h5 [--set spacing=0.01]
-- runs: method:file pairs, comma-separated (method si_dpmp or dpmp); a file that does not exist
-- yet (a run not started) is listed as missing. A run is "at rest" when a file named done sits
-- beside its .h5, "t_end" with a file named ended (scripts/studies/table8.sh writes them when the
-- case ends by its rest rule or at t_end), else "going".
local scc = require "scc"
local lbox = require "scc.lbox"
local seg = require "scc.segregation"
local paper = require "scc.aggregates.paper"

local list = scc.param("runs", "")
local spacing = scc.param("spacing", 0.01)
if list == "" then error("table8: runs: expected method:file pairs, e.g. --set runs=si_dpmp:out/a/lbox_sidpmp.h5") end
if not (spacing > 0) then error("table8: spacing: expected > 0 (m), got " .. tostring(spacing)) end

local zones = seg.lbox_zones{ options = { dim = 3, zones = lbox.defaults.zones } }
local t8 = paper.table8

local function exists(path)
  local fh = io.open(path, "rb")
  if fh then fh:close() end
  return fh ~= nil
end

local pct = function(v) return v == v and ("%5.1f"):format(100 * v) or "    -" end
print(("CA volume fraction [%%] per zone at each run's last frame: total (upper / lower); Table 8's measured means: " ..
       "A %.1f B %.1f C %.1f D %.1f"):format(t8.total[1], t8.total[2], t8.total[3], t8.total[4]))
print(("%-8s %-44s %7s  %-7s %-20s %-20s %-20s %-20s %7s"):format("method", "run", "t (s)", "state", "A", "B", "C", "D", "R_e (%)"))
local by_method, order = {}, {}
for item in list:gmatch("[^,]+") do
  local method, run = item:match("^%s*([%w_]+):(.+)$")
  if not method or (method ~= "si_dpmp" and method ~= "dpmp") then
    error("table8: runs: expected method:file with method si_dpmp or dpmp, got '" .. item .. "'")
  end
  if not run:match("%.h5$") then error("table8: runs: '" .. run .. "' is not a run's .h5 file") end
  local files = exists(run) and seg.frame_files(run) or {}
  local frame_file = files[#files]
  if not frame_file then
    print(("%-8s %-44s %7s  %-7s"):format(method, run, "-", "missing"))
  else
    local frame = scc.read_frame(frame_file, { "position", "kind", "body" })
    local res = seg.zones(seg.frame_particles(frame, 3), zones, { spacing = spacing })
    local sim, empty, cells = {}, false, {}
    for z, r in ipairs(res) do
      sim[z] = 100 * r.total
      empty = empty or r.total ~= r.total
      cells[z] = ("%s (%s / %s)"):format(pct(r.total), pct(r.upper), pct(r.lower))
    end
    local beside = function(name) return (run:gsub("[^/]*%.h5$", name)) end
    local state = exists(beside("done")) and "at rest" or exists(beside("ended")) and "t_end" or "going"
    local re = not empty and seg.deviation(sim, t8.total) or nil
    print(("%-8s %-44s %7.2f  %-7s %-20s %-20s %-20s %-20s %7s"):format(method, run, frame.time, state, cells[1], cells[2],
          cells[3], cells[4], re and ("%.2f"):format(re) or "-"))
    if re then
      if not by_method[method] then by_method[method] = {}; order[#order + 1] = method end
      local m = by_method[method]
      m[#m + 1] = { re = re, rest = state == "at rest" }
    end
  end
end
print()
for _, method in ipairs(order) do
  local m, s, lo, hi, resting = by_method[method], 0, math.huge, -math.huge, 0
  for _, r in ipairs(m) do
    s, lo, hi = s + r.re, math.min(lo, r.re), math.max(hi, r.re)
    if r.rest then resting = resting + 1 end
  end
  local mean, var = s / #m, 0
  for _, r in ipairs(m) do var = var + (r.re - mean) ^ 2 end
  local sd = #m > 1 and math.sqrt(var / (#m - 1)) or 0 / 0
  print(("%s: R_e over %d run(s) (%d at rest): mean %.2f %%, smallest %.2f, largest %.2f, standard deviation %s; " ..
         "paper (Table 9, No. 1) %.1f %%"):format(method, #m, resting, mean, lo, hi, sd == sd and ("%.2f"):format(sd) or "-",
         paper.table9[1][method]))
end
