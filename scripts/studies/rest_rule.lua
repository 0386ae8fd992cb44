-- Sensitivity of the yield-stress rest rule (stop = "still", docs/scripting.md) to its three
-- thresholds, on the 2D L-box (SPMP, VGM concrete No. 1, wall slip, rebar restraint, the paper's
-- constants): for each threshold set one run from the start to rest (or t_end), and the time to
-- rest, the heights I-IV and the front at rest, the steps and the wall time; the first row is the
-- default set, and each later row changes one threshold. The heights of every row are also
-- compared with those of a long run (t_end) without the rule, which shows what stopping early
-- leaves out.
--   sccflow scripts/studies/rest_rule.lua [--set spacing=0.02] [--set dt=0.002] [--set t_end=60]
--        [--set windows=1,0.5,2] [--set displacements=0.1,0.05,0.2] [--set yielded=0.01,0.002,0.05]
--        [--scene KEY=VALUE]
local scc = require "scc"
local lbox = require "scc.lbox"

local spacing = scc.param("spacing", 0.02)
local dt = scc.param("dt", 0.002)
local t_end = scc.param("t_end", 60)
local windows = scc.param_list("windows", "1,0.5,2")
local displacements = scc.param_list("displacements", "0.1,0.05,0.2")
local yielded = scc.param_list("yielded", "0.01,0.002,0.05")
local gate_time = 2.5

local function build()
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  return lbox.build(m, { dim = 2, spacing = spacing, wall_slip = wall_slip, restraint = restraint,
                         gate_time = gate_time, scene = { dt_max = dt, threads = 1 } })
end

-- One run; `rule`: the still thresholds, or nil for a run to t_end without a rest rule.
local function one(rule)
  local scene, info = build()
  local opts = { t_end = t_end, progress = false }
  if rule then
    opts.stop, opts.rest_min_time = "still", gate_time
    opts.still_window, opts.still_displacement, opts.still_yielded = rule.w, rule.d, rule.y
  end
  local r = scene:run(opts)
  local row = { rule = rule, r = r, h = lbox.heights(scene, info), front = scene:flow_front{ axis = "x", sign = 1 } }
  scene:close()
  return row
end

local sets = { { w = windows[1], d = displacements[1], y = yielded[1] } }
for k = 2, #windows do sets[#sets + 1] = { w = windows[k], d = displacements[1], y = yielded[1] } end
for k = 2, #displacements do sets[#sets + 1] = { w = windows[1], d = displacements[k], y = yielded[1] } end
for k = 2, #yielded do sets[#sets + 1] = { w = windows[1], d = displacements[1], y = yielded[k] } end

local rows = {}
for _, set in ipairs(sets) do rows[#rows + 1] = one(set) end
local long = one(nil)

local function mm(v) return v == v and ("%6.1f"):format(v * 1000) or "    --" end
print(("2D L-box, concrete No. 1, l0 = %g mm, dt_max %g ms; rest rule stop = \"still\" from t = %g s (gate up)"):format(
      spacing * 1000, dt * 1000, gate_time))
print("window(s)  disp(l0)  yielded  stopped        at(s)   h_I   h_II  h_III   h_IV  front  max|dh| vs t_end run (mm)  last window: disp(l0) yielded  steps  wall(s)")
local function line(row)
  local r, h = row.r, row.h
  local d = 0
  for i = 1, 4 do
    local a, b = h[i], long.h[i]
    if a == a and b == b then d = math.max(d, math.abs(a - b)) end
  end
  local rule = row.rule
  local head = rule and ("%9g %9g %8g"):format(rule.w, rule.d, rule.y) or ("%9s %9s %8s"):format("-", "-", "-")
  print(("%s  %-12s %7.2f %s %s %s %s %s  %8s  %12s %8s %6d %8.1f"):format(head, r.stop_reason, r.time, mm(h[1]), mm(h[2]),
        mm(h[3]), mm(h[4]), mm(row.front), rule and mm(d) or "--",
        r.still_displacement and ("%.3f"):format(r.still_displacement) or "--",
        r.still_yielded and ("%.4f"):format(r.still_yielded) or "--", r.steps, r.wall_time))
end
for _, row in ipairs(rows) do line(row) end
line(long)
