#!/usr/bin/env bash
# Issue 14's scale figure: a solid meshed to about 10M hexes end to end with
# the default smoothing (`tthex mesh`, TetGen under a volume bound), then the
# quality report and the coarsening of a region of the result, each its own
# process. Prints the seconds of every stage (from the JSON summaries), each
# process's wall time and peak resident memory (GNU time) and the bytes per
# hex at that peak, and TetGen's share of the meshing.
# usage: bench/scale.sh [TTHEX] [SAMPLE] [MAXVOL] [REGION]
#   defaults: build/tthex, fandisk.off, 1.2e-7 (aimed at 2.5M tets, 10M
#   hexes: 2e-5 gives 249k tets, 1e-6 939k), box:0,-1,-1,1,1,1 (the half
#   x > 0). Env: KEEP=1 keeps the files.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(realpath "${1:-$SRC/build/tthex}")
SAMPLE=${2:-fandisk.off}
MAXVOL=${3:-1.2e-7}
REGION=${4:-box:0,-1,-1,1,1,1}
W=$(mktemp -d)
[ -n "${KEEP:-}" ] && echo "files in $W" || trap 'rm -rf "$W"' EXIT
[ -x /usr/bin/time ] || { echo "needs GNU time (apt-get install time)"; exit 1; }

# run NAME CMD...: the command under GNU time; its wall s and peak KB to W/NAME.time
run() {
  local name=$1; shift
  if ! /usr/bin/time -f "%e %M" -o "$W/$name.time" "$@" >"$W/$name.log" 2>&1; then
    echo "$name failed: $(tail -3 "$W/$name.log")"; exit 1
  fi
}
echo "== $SAMPLE, --max-volume $MAXVOL, default smoothing; load $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
run mesh "$T" mesh "$SRC/data/$SAMPLE" -o "$W/s.tth" --max-volume "$MAXVOL" \
  --max-hexes 100000000 --json "$W/mesh.json"
run quality "$T" quality "$W/s.tth" --json "$W/quality.json"
run coarsen "$T" coarsen "$W/s.tth" -o "$W/c.tth" --region "$REGION" --json "$W/coarsen.json"
/usr/bin/python3 - "$W" <<'PY'
import json, sys
w = sys.argv[1]
def t(name):
    s, kb = open(f"{w}/{name}.time").read().split()
    return float(s), int(kb) * 1024
m = json.load(open(f"{w}/mesh.json")); s = m["seconds"]
hexes = m["hexes"]
print(f"tets {m['tets']:,}, hexes {hexes:,}, nodes {m['nodes']:,}")
print("tthex mesh stages (s):", ", ".join(f"{k} {v:.1f}" for k, v in s.items() if k != "total"))
print(f"  smoothing: sweeps {m.get('smooth_sweeps_seconds', 0):.1f}, polish {m.get('smooth_polish_seconds', 0):.1f}, "
      f"joint {m.get('smooth_joint_seconds', 0):.1f}, {m.get('smooth_node_visits', 0):,} node visits")
q = m["quality"]
print(f"  scaled Jacobian min {q['scaled_jacobian_min']:.4f} mean {q['scaled_jacobian_mean']:.4f}")
wall, peak = t("mesh")
print(f"  wall {wall:.1f} s = {wall / s['tetrahedralize']:.1f} x TetGen's {s['tetrahedralize']:.1f} s; "
      f"peak {peak / 2**30:.2f} GiB = {peak / hexes:.0f} bytes per hex")
c = json.load(open(f"{w}/coarsen.json"))
for name, what in [("quality", "tthex quality"), ("coarsen", "tthex coarsen --region")]:
    wall, peak = t(name)
    print(f"{what}: wall {wall:.1f} s, peak {peak / 2**30:.2f} GiB = {peak / hexes:.0f} bytes per hex")
print(f"  coarsen: {c['hexes_before']:,} -> {c['hexes']:,} hexes, {c['merged']:,} merged, "
      f"{c['us_per_attempt']:.1f} us per attempt, min SJ {c['scaled_jacobian_min']:.4f}")
PY
