#!/usr/bin/env bash
# Smoothing results table: every sample solid with TetGen's default quality,
# raw dicing, each smoothing method, and gmsh's all-hex subdivision of the
# same tets; then the weight study of eq 3.1 and one optimiser sweep on the
# largest mesh (femur, ~2M hexes). Each sample's first line is the boundary's
# upper bound on the smallest scaled Jacobian (bench/surface_bound.py).
# usage: bench/smooth_table.sh [TTHEX] [SAMPLES...]   (env: ITER, WSAMPLE,
#        METHODS="opt cond" to run only those; NOGMSH=1 skips gmsh;
#        MESHARGS="--max-dihedral 130" is passed to tthex mesh)
set -uo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=${1:-$SRC/build-smooth/tthex}; shift || true
ITER=${ITER:-15}
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
SAMPLES=("$@")
[ ${#SAMPLES[@]} -eq 0 ] && SAMPLES=("$SRC/data/joint.off" "$SRC/data/cube.off" \
  "$SRC/data/cross.off" "$SRC/data/part1.stl" "$SRC/data/hinge.stl" \
  "$SRC/data/fandisk.off" "$SRC/data/femur.off")
row() {  # name json(before/after) which
  python3 - "$@" <<'PY'
import json,sys
name, f, which, extra = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
j = json.load(open(f))
if which == 'quality':  # tthex quality --json
    sj = j['metrics']['scaled_jacobian']; n = j['elements']
    print("%-22s %9d %8.4f %8.4f %8.3f %9s %8d %8s" % (name, n, sj['min'], sj['mean'],
          j['dp_nonpositive_pct'], "-", j['inverted'], extra))
else:
    q = j[which]
    print("%-22s %9d %8.4f %8.4f %8.3f %9.2f %8d %8.2f" % (name, q['elements'],
          q['scaled_jacobian_min'], q['scaled_jacobian_mean'], q['dp_nonpositive_pct'],
          q['outside_tolerance_pct'], q['inverted'], j['seconds'] if which=='after' else 0.0))
PY
}
printf "%-22s %9s %8s %8s %8s %9s %8s %8s\n" sample/method hexes sj_min sj_mean "dp<=0%" "outtol%" inverted seconds
for f in "${SAMPLES[@]}"; do
  n=$(basename "$f"); n=${n%.*}
  # shellcheck disable=SC2086
  "$T" mesh "$f" -o "$W/$n.tth" --tets "$W/${n}_tets.msh" --no-smooth ${MESHARGS:-} >/dev/null 2>&1 || { echo "$n: mesh failed"; continue; }
  if "$T" convert "$W/${n}_tets.msh" "$W/${n}_tets.vtu" >/dev/null 2>&1; then
    echo "$n: $(/usr/bin/python3 "$SRC/bench/surface_bound.py" "$W/${n}_tets.vtu")"
  fi
  first=1
  for m in ${METHODS:-iso skew ar thesis cond opt}; do
    "$T" smooth "$W/$n.tth" -o "$W/${n}_$m.tth" --method $m --iterations $ITER --json "$W/$n.$m.json" >/dev/null 2>&1 \
      || { echo "$n $m: smooth failed"; continue; }
    [ $first = 1 ] && { row "$n raw dicing" "$W/$n.$m.json" before x; first=0; }
    row "$n $m" "$W/$n.$m.json" after x
    python3 -c "import json,sys; j=json.load(open('$W/$n.$m.json')); r=j['volume_change_rel']; sys.exit(0 if abs(r)<1e-12 else 1)" \
      || echo "  $n $m: volume changed"
  done
  if [ -z "${NOGMSH:-}" ] && command -v gmsh >/dev/null; then
    s=$(date +%s.%N)
    if gmsh "$W/${n}_tets.msh" -3 -setnumber Mesh.SubdivisionAlgorithm 2 -setnumber Mesh.SecondOrderLinear 1 -o "$W/${n}_gmsh.msh" >/dev/null 2>&1; then
      e=$(python3 -c "print('%.2f' % ($(date +%s.%N)-$s))")
      "$T" quality "$W/${n}_gmsh.msh" --json "$W/$n.gq.json" >/dev/null 2>&1 && row "$n gmsh subdiv" "$W/$n.gq.json" quality "$e"
    else echo "$n gmsh: failed"; fi
  fi
done
echo
echo "weight study (eq 3.1, method iso, ${WSAMPLE:-joint}, $ITER sweeps)"
WS=${WSAMPLE:-$SRC/data/joint.off}
wn=$(basename "$WS"); wn=${wn%.*}
[ -f "$W/$wn.tth" ] || "$T" mesh "$WS" -o "$W/$wn.tth" --no-smooth >/dev/null 2>&1
printf "%5s %8s %8s %8s %9s %8s\n" w sj_min sj_mean "dp<=0%" "outtol%" seconds
for w in 0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1; do
  "$T" smooth "$W/$wn.tth" -o "$W/w.tth" --method iso --weight $w --iterations $ITER --json "$W/w.json" >/dev/null 2>&1
  python3 -c "
import json; j=json.load(open('$W/w.json')); q=j['after']
print('%5s %8.4f %8.4f %8.3f %9.2f %8.2f' % ('$w', q['scaled_jacobian_min'], q['scaled_jacobian_mean'], q['dp_nonpositive_pct'], q['outside_tolerance_pct'], j['seconds']))"
done
echo
# the largest mesh of the table (femur, ~2M hexes; fandisk ~0.94M)
big=""; bn=0
for f in "$W"/*.tth; do
  case "$f" in *_*) continue;; esac
  h=$("$T" info "$f" --json "$W/i.json" >/dev/null 2>&1 && python3 -c "import json; print(json.load(open('$W/i.json'))['hexes'])")
  [ -n "$h" ] && [ "$h" -gt "$bn" ] && { bn=$h; big=$f; }
done
if [ -n "$big" ]; then
  echo "speed: one optimiser sweep on $(basename "$big") ($bn hexes)"
  for th in 1 2; do
    "$T" smooth "$big" -o "$W/f$th.tth" --method opt --iterations 1 --polish 0 --joint 0 --threads $th --json "$W/f1.json" >/dev/null 2>&1
    python3 -c "
import json; j=json.load(open('$W/f1.json'))
print('threads $th: %d hexes, %d nodes moved, sweep %.2f s = %.2f us per node (classify+colour %.2f s, %d colours)' % (j['before']['elements'], j['accepted'], j['sweep_seconds'], 1e6*j['sweep_seconds']/max(1,j['interior_nodes']+j['plane_nodes']+j['line_nodes']), j['seconds']-j['sweep_seconds'], j['colours']))"
  done
  cmp -s "$W/f1.tth" "$W/f2.tth" && echo "1 and 2 threads: identical output" || echo "1 and 2 threads: outputs DIFFER"
fi
