#!/usr/bin/env bash
# Validation error against run time for several linear-solver tolerances: scripts/studies/sweep.sh
# on the option solver_tolerance (both solves).
#   scripts/studies/tolerance.sh [TOL ...]        (default 1e-8 1e-6 1e-4; from the repository root)
#   SCC_TOL_QUICK=1: leave out the slow cases (hydrostatic 3D, Bingham n = 40, settling)
set -euo pipefail
[ $# -eq 0 ] && set -- 1e-8 1e-6 1e-4
exec "$(dirname "$0")/sweep.sh" solver_tolerance "$@"
