#!/usr/bin/env bash
# Renders a run without a display: scripts/paraview/render.py under pvbatch in a private Xvfb.
#   bash scripts/paraview/render.sh out/default/lbox_spmp_1.xmf --view side --field viscosity --log
# (options: bash scripts/paraview/render.sh --help). Xvfb needs a 24-bit screen for ParaView's
# OpenGL; an Xvfb that another program grabbed first ("bad X server connection") is retried twice.
# Debian 12: apt-get install paraview python3-paraview xvfb (and ffmpeg for --movie).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
for tool in xvfb-run pvbatch; do
  command -v "$tool" >/dev/null || { echo "render.sh: error: $tool not found (Debian: apt-get install paraview python3-paraview xvfb)" >&2; exit 1; }
done
err="$(mktemp)"
trap 'rm -f "$err"' EXIT
for attempt in 1 2 3; do
  xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch "$here/render.py" "$@" 2>"$err"
  rc=$?
  if [ $rc -ne 0 ] && grep -q "bad X server connection" "$err" && [ $attempt -lt 3 ]; then
    sleep 1
    continue
  fi
  # ParaView's own warnings and the Loguru stack traces are noise here; keep our messages and Python's.
  grep -v -e "^\s*$" -e "Loguru" -e "^\s*[0-9]\+\s\+0x" -e "Stack trace" "$err" >&2 || true
  exit $rc
done
