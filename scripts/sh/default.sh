#!/usr/bin/env bash
# Sets up, builds and runs the built-in default case; the run lands in out/ (open out/*.xmf in ParaView).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/sh/setup.sh
./build/sccflow "$@"
