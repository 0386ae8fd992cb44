#!/usr/bin/env bash
# Table 8 over packing seeds (issue 7): the two-phase L-box of concrete No. 1 by SI/DPMP and by DPMP,
# seeds 1-3, at the paper's 10 mm, each to rest (the case's rule) or t_end, then the zones' CA
# fractions and Eq. 20's R_e per run, and per method the mean and spread over the seeds
# (scripts/tools/table8.lua). Each run takes hours on this machine kind (docs/aggregates.md), so
# every run checkpoints every 10 minutes of wall time and continues from its checkpoint when the
# script is run again; a finished run is not run again (its last checkpoint is that of a finished
# run, which a restart replays at once: to take a run further, delete its directory).
#   scripts/studies/table8.sh              (from the repository root)
# Environment (all optional):
#   SCC_T8_METHODS="si_dpmp dpmp"   SCC_T8_SEEDS="1 2 3"   SCC_T8_SPACING=0.01 (m)
#   SCC_T8_T_END=60 (s)             SCC_T8_JOBS=1 (runs side by side)   SCC_T8_THREADS=1 (per run)
#   SCC_T8_OUT=results/table8       SCCFLOW=build/sccflow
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
[ -x "$bin" ] || { echo "table8.sh: no sccflow binary at $bin (build first, or set SCCFLOW)" >&2; exit 2; }
mkdir -p "$out"

run_one() {
  local method=$1 seed=$2
  local dir=$out/${method}_s$seed
  local ck=$dir/checkpoint.h5 log=$dir/run.log restart=()
  mkdir -p "$dir"
  if [ -f "$dir/done" ] || [ -f "$dir/ended" ]; then return 0; fi
  if [ -f "$ck" ]; then restart=(--restart "$ck"); fi
  echo "== $method seed $seed at $spacing m${restart[*]:+ (continued from $ck)}: $log" >&2
  local status=0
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
"$bin" scripts/tools/table8.lua --set runs="$runs" --set spacing="$spacing"
