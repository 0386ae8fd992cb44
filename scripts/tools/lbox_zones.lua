-- The CA volume fraction of the L-box zones A-D (total, upper and lower layer) and Eq. 20's R_e
-- against Table 8, frame by frame, from the frames of a two-phase L-box run
-- (scripts/cases/lbox_sidpmp.lua): for a run that is finished, stopped or still going.
--   sccflow scripts/tools/lbox_zones.lua --set run=out/lbox_sidpmp.h5 [--set spacing=0.01]
--           [--set every=1] [--set from=0] [--set csv=FILE]
-- run: the run's .h5 file (its frames are <run>.frames/NNNNN.h5); spacing: the run's particle size
-- (m; the upper/lower split bins particles in columns of l0 x l0); every: s between the frames
-- read (>= the run's frame interval); from: the first time (s); csv: also write the table there.
-- The zones are scripts/scc/lbox.lua's defaults; the vertical room is in zone A.
local scc = require "scc"
local lbox = require "scc.lbox"
local seg = require "scc.segregation"
local paper = require "scc.aggregates.paper"

local run = scc.param("run", "")
if run == "" or not run:match("%.h5$") then error("lbox_zones: run: expected the run's .h5 file (--set run=out/lbox_sidpmp.h5)") end
local spacing = scc.param("spacing", 0.01)
local every = scc.param("every", 1)
local from = scc.param("from", 0)
local csv_path = scc.param("csv", "")
if not (spacing > 0) then error("lbox_zones: spacing: expected > 0 (m), got " .. tostring(spacing)) end
if not (every >= 0) then error("lbox_zones: every: expected >= 0 (s), got " .. tostring(every)) end

local zones = seg.lbox_zones{ options = { dim = 3, zones = lbox.defaults.zones } }
local t8 = paper.table8
local csv = {}
if csv_path ~= "" then
  csv[1] = "time_s,zone,total,upper,lower,count,depth_m"
end
print(("run %s, %.0f mm particles; CA volume fraction [%%] per zone (Table 8's measured mean in brackets)"):format(run, spacing * 1e3))
local head = "  t (s)"
for k, z in ipairs(zones) do head = head .. ("   %s total (%4.1f)  up / low"):format(z.name, t8.total[k]) end
print(head .. "   R_e (%)")
local pct = function(v) return v == v and ("%5.1f"):format(100 * v) or "    -" end
local files = seg.frame_files(run)
if #files == 0 then error("lbox_zones: no frames at " .. run:gsub("%.h5$", ".frames/") .. "00000.h5 (is run the .h5 file of a run?)") end
local next_time, read = from, 0
for _, file in ipairs(files) do
  local frame = scc.read_frame(file, { "position", "kind", "body" })
  if frame.time >= next_time - 1e-9 then
    local res = seg.zones(seg.frame_particles(frame, 3), zones, { spacing = spacing })
    local line, sim, empty = ("%7.2f"):format(frame.time), {}, false
    for z, r in ipairs(res) do
      line = line .. ("   %s         %s / %s"):format(pct(r.total), pct(r.upper), pct(r.lower))
      sim[z] = 100 * r.total
      empty = empty or r.total ~= r.total
      if csv_path ~= "" then
        csv[#csv + 1] = ("%.4f,%s,%.6g,%.6g,%.6g,%d,%.6g"):format(frame.time, r.name, r.total, r.upper, r.lower, r.count, r.depth)
      end
    end
    print(line .. (empty and "      -" or ("   %6.2f"):format(seg.deviation(sim, t8.total))))
    read = read + 1
    repeat next_time = next_time + every until next_time > frame.time + 1e-9 or every == 0
  end
end
print(("%d of %d frames read; R_e of the paper (Table 9, No. 1): SI/DPMP %.1f %%, DPMP %.1f %%"):format(read, #files,
      paper.table9[1].si_dpmp, paper.table9[1].dpmp))
if csv_path ~= "" then
  local f = assert(io.open(csv_path, "w"))
  f:write(table.concat(csv, "\n"), "\n")
  f:close()
  print("table written to " .. csv_path)
end
