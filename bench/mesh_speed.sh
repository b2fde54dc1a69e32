#!/usr/bin/env bash
# Wall time of the default `tthex mesh` per stage against TetGen's own time,
# and the smoothed quality. One line per sample: TetGen, dice, the
# smoothing's stages (classify + colour, the sweeps, the polish passes, the
# joint polish), the whole run (wall time of the process), total/TetGen,
# the final min / mean scaled Jacobian, and `visits`: the node visits of the
# sweeps and polish passes per movable node (15 full sweeps: 15 plus the
# polish's share), the machine-independent figure of the smoothing's work.
# The issue's target is total/TetGen <= 3 on samples of >= 100k tets with
# the quality no worse than before.
# usage: bench/mesh_speed.sh [TTHEX] [SAMPLE:MAXVOL ...]
#   SAMPLE is a file in data/; MAXVOL is --max-volume (0: TetGen's default
#   sizing). Default samples: joint, hinge, part1 refined to >= 100k tets,
#   fandisk at its default size (226k tets). Env: MESHARGS (passed to mesh).
set -uo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=${1:-$SRC/build/tthex}; shift || true
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
SAMPLES=("$@")
[ ${#SAMPLES[@]} -eq 0 ] && SAMPLES=(joint.off:1e-5 hinge.stl:0.2 \
  part1.stl:0.0025 fandisk.off:0)
printf "%-18s %8s %8s %7s %7s %7s %7s %7s %8s %7s %7s %8s %8s %7s\n" sample tets hexes \
  tetgen dice classif sweeps polish joint total ratio sj_min sj_mean visits
for s in "${SAMPLES[@]}"; do
  f=${s%%:*}; v=${s#*:}; [ "$v" = "$s" ] && v=0
  n=${f%.*}
  args=()
  [ "$v" != 0 ] && args=(--max-volume "$v")
  start=$EPOCHREALTIME
  # shellcheck disable=SC2086
  if ! "$T" mesh "$SRC/data/$f" -o "$W/$n.tth" "${args[@]}" ${MESHARGS:-} \
       --json "$W/$n.json" >"$W/$n.log" 2>&1; then
    echo "$n: mesh failed: $(tail -1 "$W/$n.log")"; continue
  fi
  end=$EPOCHREALTIME
  wall=$(python3 -c "print($end - $start)")
  python3 - "$W/$n.json" "$n${v:+@$v}" "$wall" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); s = j["seconds"]; q = j["quality"]
tg = s["tetrahedralize"]; tot = float(sys.argv[3])
g = lambda k: j.get(k, float("nan"))
mov = j.get("smooth_movable_nodes", 0)
visits = j.get("smooth_node_visits", 0) / mov if mov else float("nan")
print("%-18s %8d %8d %7.2f %7.2f %7.2f %7.2f %7.2f %8.2f %7.2f %8.2f %8.4f %8.4f %7.2f" % (
    sys.argv[2], j["tets"], j["hexes"], tg, s["dice"],
    g("smooth_classify_seconds"), g("smooth_sweeps_seconds"),
    g("smooth_polish_seconds"), g("smooth_joint_seconds"), tot, tot / tg,
    q["scaled_jacobian_min"], q["scaled_jacobian_mean"], visits))
PY
done
