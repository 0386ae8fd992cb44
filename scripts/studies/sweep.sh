#!/usr/bin/env bash
# Validation error against run time for several values of one scene option (issue 13, target 5):
# every validation of docs/validation.md run with `--scene KEY=VALUE` (the option over every scene
# of a script), 1 thread, the rows of each value written to results/sweep/KEY/VALUE.csv, then one
# table: case, resolution, and for each value the error and the wall time.
#   scripts/studies/sweep.sh KEY VALUE [VALUE ...]   (from the repository root)
#   e.g. scripts/studies/sweep.sh solver_tolerance 1e-8 1e-6 1e-4
#        scripts/studies/sweep.sh re_laplacian 3.1 2.5 2.1
#   SCC_SWEEP_QUICK=1: leave out the slow cases (hydrostatic 3D, Bingham n = 40, settling)
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: scripts/studies/sweep.sh KEY VALUE [VALUE ...]   (a scene option and its values)" >&2
  exit 2
fi
key=$1
shift
tols=("$@")
bin=${SCCFLOW:-build/sccflow}
out=results/sweep/$key
mkdir -p "$out"
runs=("hydrostatic" "poiseuille" "bingham_poiseuille" "viscous_stability" "slip_channel")
if [ -z "${SCC_SWEEP_QUICK:-${SCC_TOL_QUICK:-}}" ]; then
  runs+=("hydrostatic --set dim=3" "bingham_poiseuille --set n=40" "settling")
fi
for tol in "${tols[@]}"; do
  csv="$out/$tol.csv"
  rm -f "$csv"
  for r in "${runs[@]}"; do
    read -r name rest <<<"$r"
    echo "== $key $tol: $name $rest" >&2
    # shellcheck disable=SC2086
    SCC_VALIDATION_CSV="$csv" "$bin" "scripts/validation/$name.lua" $rest --threads 1 --quiet \
      --scene "$key=$tol" --out "$out/out" >"$out/$tol.$name.log" 2>&1 ||
      echo "   (a check failed: see $out/$tol.$name.log)" >&2
  done
done
/usr/bin/env lua5.4 - "$out" "$key" "${tols[@]}" <<'LUA'
local dir = arg[1]
local tols, rows, order = {}, {}, {}
local key_name = arg[2]
for i = 3, #arg do tols[#tols + 1] = arg[i] end
for _, tol in ipairs(tols) do
  local f = io.open(dir .. "/" .. tol .. ".csv")
  if f then
    local header = f:read("l")
    for line in f:lines() do
      local c = {}
      for v in line:gmatch("[^,]+") do c[#c + 1] = v end
      local key = c[1] .. " " .. c[2]
      if not rows[key] then rows[key] = {}; order[#order + 1] = key end
      rows[key][tol] = { err = tonumber(c[4]), wall = tonumber(c[5]) }
    end
    f:close()
  end
end
local head = ("%-34s"):format("case resolution")
for _, tol in ipairs(tols) do head = head .. ("| %-8s error  wall(s) "):format(tol) end
print(key_name .. " =")
print(head)
for _, key in ipairs(order) do
  local line = ("%-34s"):format(key)
  for _, tol in ipairs(tols) do
    local r = rows[key][tol]
    line = line .. (r and ("|  %12.4f %8.1f "):format(r.err, r.wall) or "|           --       -- ")
  end
  print(line)
end
LUA
