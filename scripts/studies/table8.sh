#!/usr/bin/env bash
# Table 8 over packing seeds (issue 7): the two-phase L-box of concrete No. 1 by SI/DPMP and by DPMP,
# seeds 1-3, at the paper's 10 mm, each to rest (the case's rule) or t_end, then the zones' CA
# fractions and Eq. 20's R_e per run, and per method the mean and spread over the seeds
# (scripts/tools/table8.lua). Each run takes hours on this machine kind (docs/aggregates.md), so
# every run checkpoints every 10 minutes of wall time and continues from its checkpoint when the
# script is run again; a finished run is not run again (its last checkpoint is that of a finished
# run, which a restart replays at once: to take a run further, delete its directory). Each run that
# ends (at rest or at t_end) gets a row in a tracked CSV (SCC_T8_CSV: its zones, R_e, heights,
# front, time to rest, steps, wall time and engine commit; scripts/tools/table8.lua), because the
# runs' frames do not outlive the machine: a run with a row is not run again (delete the row to
# redo it), and the summary's mean and spread are over every row at the spacing, from whichever
# session made it.
# A run paused for measurements beside it (kill -STOP) gets a line "... for N s ..." per pause in
# a file "pauses" in its directory (written by hand); its row's note then gives the paused seconds
# and the running time.
#   scripts/studies/table8.sh              (from the repository root)
# Environment (all optional):
#   SCC_T8_METHODS="si_dpmp dpmp"   SCC_T8_SEEDS="1 2 3"   SCC_T8_SPACING=0.01 (m)
#   SCC_T8_T_END=60 (s)             SCC_T8_JOBS=1 (runs side by side)   SCC_T8_THREADS=1 (per run)
#   SCC_T8_OUT=results/table8       SCCFLOW=build/sccflow   SCC_T8_CSV=docs/data/table8_runs.csv
#   SCC_T8_SUMMARY_ONLY=1           only the table of what the runs hold now
set -euo pipefail
bin=${SCCFLOW:-build/sccflow}
out=${SCC_T8_OUT:-results/table8}
methods=${SCC_T8_METHODS-si_dpmp dpmp}
seeds=${SCC_T8_SEEDS-1 2 3}
spacing=${SCC_T8_SPACING:-0.01}
t_end=${SCC_T8_T_END:-60}
jobs=${SCC_T8_JOBS:-1}
threads=${SCC_T8_THREADS:-1}
csv=${SCC_T8_CSV:-docs/data/table8_runs.csv}
mm=$(awk -v s="$spacing" 'BEGIN { printf "%g", 1000 * s }')
# The last commit that changed the compiled code (docs-only commits leave the engine as it was).
engine=$(git log -1 --format=%h -- engine geometry bindings CMakeLists.txt 2>/dev/null || true)
[ -n "$engine" ] || engine=unknown
[ -x "$bin" ] || { echo "table8.sh: no sccflow binary at $bin (build first, or set SCCFLOW)" >&2; exit 2; }
mkdir -p "$out"

run_one() {
  local method=$1 seed=$2
  local dir=$out/${method}_s$seed
  local ck=$dir/checkpoint.h5 log=$dir/run.log restart=()
  mkdir -p "$dir"
  if [ -f "$dir/done" ] || [ -f "$dir/ended" ]; then return 0; fi
  if [ -f "$csv" ] && grep -q "^$method,$seed,$mm," "$csv"; then
    echo "== $method seed $seed at $spacing m: recorded in $csv (delete its row to run it again)" >&2
    return 0
  fi
  if [ -f "$ck" ]; then restart=(--restart "$ck"); fi
  echo "== $method seed $seed at $spacing m${restart[*]:+ (continued from $ck)}: $log" >&2
  local status=0
  echo "$engine" >>"$dir/engine"  # the engine of each part of the run (a continued run may change it)
  "$bin" scripts/cases/lbox_sidpmp.lua --threads "$threads" --set method="$method" --set seed="$seed" \
    --set spacing="$spacing" --set t_end="$t_end" --set checkpoint="$ck" --set checkpoint_wall=600 \
    "${restart[@]}" --out "$dir" >>"$log" 2>&1 || status=$?
  if [ $status -ne 0 ]; then echo "   $method seed $seed failed (exit $status): see $log" >&2; return 0; fi
  if grep -q "^flow stopped at t" "$log"; then date -u >"$dir/done"; else date -u >"$dir/ended"; fi
}

if [ -z "${SCC_T8_SUMMARY_ONLY:-}" ]; then
  running=0
  for method in $methods; do
    for seed in $seeds; do
      run_one "$method" "$seed" &
      running=$((running + 1))
      if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
    done
  done
  wait
fi
runs=""
for method in $methods; do
  for seed in $seeds; do runs="$runs${runs:+,}$method:$out/${method}_s$seed/lbox_sidpmp.h5"; done
done
mkdir -p "$(dirname "$csv")"
"$bin" scripts/tools/table8.lua --set runs="$runs" --set spacing="$spacing" --set record="$csv"
