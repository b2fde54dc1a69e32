#!/usr/bin/env bash
# Accuracy study (issue 17): error against hex count for a plate with a hole
# (Kt, Peterson) and a thick cylinder (Lame), tthex uniform / graded /
# --grade against gmsh's subdivision with the same size field, solved by
# CalculiX (C3D8). Prints the table (markdown) and writes the plot.
# Not a ctest case: about 10-15 min on 2 shared cores (--quick: one size of
# each kind, about 4 min).
# usage: [ACCURACY_WORK=DIR] bench/accuracy.sh [TTHEX] [OUT.svg] [--quick]
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
TTHEX=$(realpath "${1:-${TTHEX:-tthex}}")
SVG=$(realpath -m "${2:-$HERE/../docs/accuracy.svg}")
shift $(( $# > 2 ? 2 : $# )) || true
command -v ccx >/dev/null || { echo "ccx (CalculiX) is not installed" >&2; exit 1; }
# ACCURACY_WORK=DIR keeps the surfaces, meshes and decks there
if [ -n "${ACCURACY_WORK:-}" ]; then WORK=$ACCURACY_WORK; mkdir -p "$WORK"
else WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT; fi
nice /usr/bin/python3 "$HERE/accuracy.py" "$TTHEX" "$WORK" "$WORK/result.json" "$@"
/usr/bin/python3 "$HERE/accuracy_report.py" "$WORK/result.json" "$SVG"
cp "$WORK/result.json" "${SVG%.svg}.json"
