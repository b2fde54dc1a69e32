#!/usr/bin/env bash
# What calling a stage from Python costs over the command line (issue 19's
# target: at most 5 %), on the same ~1M-hex mesh, the same stage, the same
# library call:
#
#   bench/python_overhead.sh [EDGE]   (data/joint.off meshed with --edge-size
#                                      EDGE, default 0.029: ~1M hexes, raw dicing)
#
# For two stages, best of REPS (default 3) runs each:
#   smooth:  `tthex smooth raw.vtu -o out.vtu --iterations 3 --polish 0
#            --joint 0` (the sweeps alone, so that a run takes a minute, not
#            ten) vs a script that does the same: tthex.read,
#            tthex.smooth(iterations=3, polish_sweeps=0, joint_patches=0),
#            tthex.write
#            (whole processes: start-up, import, read, smooth, write), and the
#            smooth() call alone against the CLI's own figure for it;
#   quality: `tthex quality raw.vtu --cells cells.csv` vs tthex.read +
#            tthex.quality (whole processes; the CLI also summarizes and
#            writes the CSV, which Python does not need: its arrays are the
#            result), and quality() alone against the CLI's figure for
#            metrics + summary.
# Prints wall and CPU seconds (the best of the runs, which alternate) for
# each and the ratios Python / CLI; on a loaded machine the CPU times are
# the steadier figure.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${TTHEX_BUILD:-$root/build}"
tthex="${TTHEX:-$build/tthex}"
edge="${1:-0.029}"
reps="${REPS:-3}"
work="${WORK:-$(mktemp -d)}"
export PYTHONPATH="$build/python${PYTHONPATH:+:$PYTHONPATH}" TTHEX_PROGRESS=0
/usr/bin/python3 -c "import tthex" || { echo "no tthex module in $build/python (build tthex_python)"; exit 1; }

raw="$work/raw.vtu"
echo "# meshing data/joint.off --edge-size $edge --no-smooth -> $raw"
"$tthex" mesh "$root/data/joint.off" -o "$raw" --edge-size "$edge" --no-smooth >/dev/null
/usr/bin/python3 -c "import tthex,sys; m=tthex.read(sys.argv[1]); print('#', m)" "$raw"

# pair NAME CLI-CMD... -- PY-CMD...: runs the two commands alternately,
# reps times each (so that the load of the shared machine falls on both
# alike), and prints the best wall time and the best CPU time (user + sys)
# of each and their ratios Python / CLI.
pair() {
  local name="$1"; shift
  local cli=() py=()
  while [ "$1" != "--" ]; do cli+=("$1"); shift; done
  shift; py=("$@")
  local cw="" cc="" pw="" pc=""
  for _ in $(seq "$reps"); do
    for side in cli py; do
      if [ $side = cli ]; then set -- "${cli[@]}"; else set -- "${py[@]}"; fi
      /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$@" >/dev/null 2>&1
      read -r w u s < <(tail -1 "$work/time.txt")
      local c; c=$(awk "BEGIN{print $u + $s}")
      if [ $side = cli ]; then
        { [ -z "$cw" ] || awk "BEGIN{exit !($w < $cw)}"; } && cw=$w
        { [ -z "$cc" ] || awk "BEGIN{exit !($c < $cc)}"; } && cc=$c
      else
        { [ -z "$pw" ] || awk "BEGIN{exit !($w < $pw)}"; } && pw=$w
        { [ -z "$pc" ] || awk "BEGIN{exit !($c < $pc)}"; } && pc=$c
      fi
    done
  done
  awk -v n="$name" -v cw="$cw" -v pw="$pw" -v cc="$cc" -v pc="$pc" 'BEGIN{
    printf "%-8s process  wall: CLI %.2f s, Python %.2f s, ratio %.3f;  CPU: CLI %.2f s, Python %.2f s, ratio %.3f\n",
      n, cw, pw, pw / cw, cc, pc, pc / cc}'
}

py_smooth="$work/smooth.py"
cat >"$py_smooth" <<'PY'
import sys, time, json
import tthex
m = tthex.read(sys.argv[1])
t = time.perf_counter()
r = tthex.smooth(m, iterations=3, polish_sweeps=0, joint_patches=0)
call = time.perf_counter() - t
tthex.write(m, sys.argv[2])
json.dump({"call": call, "seconds": r["seconds"]}, open(sys.argv[3], "w"))
PY
py_quality="$work/quality.py"
cat >"$py_quality" <<'PY'
import sys, time, json
import tthex
m = tthex.read(sys.argv[1])
t = time.perf_counter()
q = tthex.quality(m)
call = time.perf_counter() - t
json.dump({"call": call, "rows": int(q["volume"].size)}, open(sys.argv[2], "w"))
PY

echo "# smooth (opt, 3 sweeps, no polish), best of $reps"
pair smooth "$tthex" smooth "$raw" -o "$work/cli.vtu" --iterations 3 --polish 0 --joint 0 -- \
  /usr/bin/python3 "$py_smooth" "$raw" "$work/py.vtu" "$work/py.json"
# the stage alone: the library's smoothing time in both, and the Python call
"$tthex" smooth "$raw" -o "$work/cli.vtu" --iterations 3 --polish 0 --joint 0 --json "$work/cli.json" >/dev/null
/usr/bin/python3 "$py_smooth" "$raw" "$work/py.vtu" "$work/py.json"
/usr/bin/python3 - "$work/cli.json" "$work/py.json" <<'PY'
import json, sys
c, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print(f"smooth  stage    CLI smoothing {c['seconds']:.3f}  Python smoothing {p['seconds']:.3f}"
      f"  (Python call {p['call']:.3f}, with the before/after quality figures)"
      f"  ratio {p['seconds'] / c['seconds']:.3f}")
PY
cmp -s "$work/cli.vtu" "$work/py.vtu" && echo "smooth  outputs identical (cmp)" || echo "smooth  outputs DIFFER"

echo "# quality (21 metrics, all threads), best of $reps"
pair quality "$tthex" quality "$raw" --cells "$work/cells.csv" -- \
  /usr/bin/python3 "$py_quality" "$raw" "$work/q.json"
"$tthex" quality "$raw" --json "$work/qcli.json" >/dev/null
/usr/bin/python3 "$py_quality" "$raw" "$work/q.json"
/usr/bin/python3 - "$work/qcli.json" "$work/q.json" <<'PY'
import json, sys
c, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print(f"quality stage    CLI metrics+summary {c['seconds']:.3f}  Python quality() {p['call']:.3f}"
      f"  ratio {p['call'] / c['seconds']:.3f}")
PY
