#!/usr/bin/env bash
# tthex view's load time on a 1M-hex mesh: dices TetGen's tets of the cube
# (edge size 0.055 -> about a million hexes, not smoothed), serves it and
# loads the page in headless chromium; prints the figure (target < 5 s).
# usage: bench/view_load.sh [TTHEX] [MESH]   (env: RUNS=3, EDGE=0.055)
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(realpath "${1:-$SRC/build/tthex}")
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
MESH=${2:-}
if [ -z "$MESH" ]; then
  MESH=$W/cube1m.tth
  "$T" mesh "$SRC/data/cube.off" --edge-size "${EDGE:-0.055}" --no-smooth -o "$MESH" >/dev/null
fi
# the same on a 24-hex cube first: what the browser costs whatever the mesh
# (on a shared, loaded machine most of the figure)
"$T" mesh "$SRC/data/cube.off" --no-smooth -o "$W/cube24.vtu" >/dev/null
echo "== baseline: 24 hexes"
TTHEX="$T" TTHEX_SRC="$SRC" node "$SRC/bench/view_load.mjs" "$W/cube24.vtu" "${RUNS:-3}"
echo "== $MESH"
TTHEX="$T" TTHEX_SRC="$SRC" node "$SRC/bench/view_load.mjs" "$MESH" "${RUNS:-3}"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
