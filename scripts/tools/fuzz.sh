#!/usr/bin/env bash
# The full scripting fuzzer (docs/reliability.md): 1000 generated case scripts of seed 1 and the
# malformed meshes, each run through sccflow with a time limit; prints the counts per class, the
# time and every FAILED case with its script (kept in the directory). Exit 1 if any case FAILED.
# Usage: bash scripts/tools/fuzz.sh [BUILD_DIR] [more fuzz.lua options, e.g. --seed 2 --count 5000]
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
shift || true
exec lua5.4 tests/fuzz/fuzz.lua --sccflow "$build/sccflow" --seed 1 --count 1000 --jobs 2 \
  --dir "$build/fuzz_full" "$@"
