#!/usr/bin/env bash
# Convergence with resolution, and its cost (issue 10): the slump flow and the L-box SPMP of both
# concretes at several particle sizes, each run's results and wall time in one CSV, then the table
# and the plot of error against wall time (scripts/plot/convergence.py: Richardson-extrapolated
# values where three levels fall monotonically, else the finest level as the reference).
#   scripts/studies/convergence.sh            (from the repository root)
# Environment (all optional):
#   SCC_CONV_SLUMP="20 14 10 7"   slump-flow spacings, mm (issue 10's list)
#   SCC_CONV_LBOX="25 20 14 10"   L-box SPMP spacings, mm (an empty list: none)
#   SCC_CONV_SERIES="1 2"         concretes
#   SCC_CONV_JOBS=1               runs side by side (each on SCC_CONV_THREADS threads)
#   SCC_CONV_THREADS=1            threads per run
#   SCC_CONV_CSV=docs/data/convergence_runs.csv   the runs' rows (tracked: the levels of earlier
#                                  sessions stay in it, as docs/convergence.md's tables do)
#   SCC_CONV_OUT=results/convergence   where the logs, the runs and their checkpoints go
#   SCC_CONV_PNG=docs/img/convergence.png
#   SCCFLOW=build/sccflow
# A run already in the CSV is not run again (delete its row or the CSV to redo it): the study can
# be stopped and continued, and the finest levels added later. Each run stops by its case's own
# rest rule (slump: kinetic energy, `rest`; L-box: heights and front steady, docs/lbox.md) or at
# t_end (slump 20 s, L-box 60 s); the CSV says which.
set -euo pipefail
bin=${SCCFLOW:-build/sccflow}
out=${SCC_CONV_OUT:-results/convergence}
png=${SCC_CONV_PNG:-docs/img/convergence.png}
slump_levels=${SCC_CONV_SLUMP-20 14 10 7}
lbox_levels=${SCC_CONV_LBOX-25 20 14 10}
series_list=${SCC_CONV_SERIES:-1 2}
jobs=${SCC_CONV_JOBS:-1}
threads=${SCC_CONV_THREADS:-1}
csv=${SCC_CONV_CSV:-docs/data/convergence_runs.csv}
mkdir -p "$out/logs" "$(dirname "$csv")"
[ -x "$bin" ] || { echo "convergence.sh: no sccflow binary at $bin (build first, or set SCCFLOW)" >&2; exit 2; }
header="case,series,spacing_mm,particles,stopped,t_stop_s,sf_mm,t500_s,slump_cm,h1_mm,h2_mm,h3_mm,h4_mm,front_mm,steps,wall_s,engine"
if [ ! -f "$csv" ]; then echo "$header" >"$csv"; fi
# The last commit that changed the compiled code (docs-only commits leave the engine as it was).
engine=$(git log -1 --format=%h -- engine geometry bindings CMakeLists.txt 2>/dev/null || echo unknown)
[ -n "$engine" ] || engine=unknown

have() { grep -q "^$1,$2,$3," "$csv"; }

# One run: case (slump|lbox), series, spacing in mm. Parses the case's printed summary into a row.
run_one() {
  local case=$1 s=$2 mm=$3
  local l0 log dir
  l0=$(awk -v m="$mm" 'BEGIN { printf "%.4f", m / 1000 }')
  log=$out/logs/${case}_${s}_${mm}mm.log
  dir=$out/runs/${case}_${s}_${mm}mm
  echo "== $case No. $s at $mm mm ($log)" >&2
  local status=0
  if [ "$case" = slump ]; then
    "$bin" scripts/cases/slump_flow.lua --threads "$threads" --set series="$s" --set spacing="$l0" --out "$dir" >"$log" 2>&1 || status=$?
  else
    # Checkpointed every 2 s of flow: a run stopped with the session goes on from there next time.
    local ck=$dir/checkpoint.h5 restart=()
    if [ -f "$ck" ]; then restart=(--restart "$ck"); echo "   continued from $ck" >&2; fi
    "$bin" scripts/cases/lbox_spmp.lua --threads "$threads" --set series="$s" --set spacing="$l0" --set t_end=60 \
      --set checkpoint="$ck" --set checkpoint_every=2 "${restart[@]}" --out "$dir" >>"$log" 2>&1 || status=$?
  fi
  if [ $status -ne 0 ]; then
    echo "   failed (exit $status): see $log" >&2
    return 0
  fi
  # The summary lines of scripts/cases/slump_flow.lua and scripts/cases/lbox_spmp.lua.
  awk -v case="$case" -v s="$s" -v mm="$mm" -v engine="$engine" '
    function num(x) { return x == "" ? "nan" : x }
    /particles of/ { for (k = 1; k <= NF; ++k) if ($(k + 1) == "particles") n = $k; sub(":", "", n) }
    /^stopped \(/ { stop = ($2 == "(rest)" || $2 == "(still)") ? "rest" : "t_end"; t = stop == "rest" ? $6 : "nan"; steps = $9 }
    /wall time/ { for (k = 1; k <= NF; ++k) if ($k == "time") wall = $(k + 1) }
    /^slump flow SF/ { sf = $5; t500 = $9 == "not" ? "nan" : $9;
                       for (k = 1; k <= NF; ++k) if ($k == "SL") sl = $(k + 2) }
    /^flow stopped at t =/ { stop = "rest"; t = $6 }
    /^flow NOT stopped/ { stop = "t_end"; t = "nan" }
    /^[0-9]+ steps; wall time/ { steps = $1 }
    /^heights \[mm\]/ { h1 = $4; h2 = $6; h3 = $8; h4 = $10 }
    /^front / { front = $2 }
    END {
      if (case == "slump") { h1 = h2 = h3 = h4 = front = "nan" } else { sf = t500 = sl = "nan" }
      printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", case, s, mm, num(n), stop, num(t), num(sf),
             num(t500), num(sl), num(h1), num(h2), num(h3), num(h4), num(front), num(steps), num(wall), engine
    }' "$log" >>"$csv"
  tail -1 "$csv" >&2
}

pending=()
for s in $series_list; do
  for mm in $slump_levels; do have slump "$s" "$mm" || pending+=("slump $s $mm"); done
  for mm in $lbox_levels; do have lbox "$s" "$mm" || pending+=("lbox $s $mm"); done
done
# Cheapest first: the coarse levels of both cases before any fine one.
mapfile -t pending < <(printf '%s\n' "${pending[@]}" | awk 'NF' | sort -k3,3nr -s)
running=0
for p in "${pending[@]}"; do
  # shellcheck disable=SC2086
  run_one $p &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait
/usr/bin/python3 scripts/plot/convergence.py "$csv" --png "$png"
