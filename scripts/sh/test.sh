#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (unit, Lua and case tests).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/sh/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
