#!/usr/bin/env bash
# Dicing benchmark: `tthex dice` vs gmsh's all-hex subdivision of the same
# tets, as whole processes, side by side in the same run.
#
#   bench/dice_vs_gmsh.sh [SURFACE] [RADIUS_EDGE]
#
# Makes a tet mesh of >= 1M tets (default: data/cheese.off with
# TetGen -q1.414, about 1.2M tets), writes it as .msh, then times
#   tthex dice tets.msh -o hexes.msh
#   gmsh tets.msh -3 -setnumber Mesh.SubdivisionAlgorithm 2 \
#        -setnumber Mesh.SecondOrderLinear 1 -o hexes_gmsh.msh
# and prints wall time, peak memory (RSS), the ratios, the dicing stage alone
# (hexes per second), and tthex's memory per output hex beyond the tet mesh
# (peak of `tthex dice` minus peak of `tthex convert tets.msh copy.msh`, which
# reads the same tets and writes them, nothing more).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tthex="${TTHEX:-$root/build/tthex}"
surf="${1:-$root/data/cheese.off}"
q="${2:-1.414}"
work="${WORK:-$(mktemp -d)}"
command -v gmsh >/dev/null || { echo "gmsh is not installed (apt-get install gmsh)"; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time is not installed (apt-get install time)"; exit 1; }

echo "# making tets from $(basename "$surf") (tetgen -q$q) ..."
"$tthex" mesh "$surf" --no-smooth --radius-edge "$q" --tets "$work/tets.msh" -o "$work/unused.tth" \
  --json "$work/mesh.json" >/dev/null
tets=$(python3 -c "import json;print(json.load(open('$work/mesh.json'))['tets'])")
echo "# $tets tets"

measure() {  # measure NAME CMD... -> prints "wall_s rss_kib"
  local log="$work/$1.time"; shift
  /usr/bin/time -f "%e %M" -o "$log" "$@" >/dev/null 2>"$work/stderr.txt" || {
    echo "failed: $*"; cat "$work/stderr.txt"; exit 1; }
  cat "$log"
}
read -r t_info m_info < <(measure info "$tthex" convert "$work/tets.msh" "$work/tets_copy.msh")
read -r t_ours m_ours < <(measure tthex "$tthex" dice "$work/tets.msh" -o "$work/hexes.msh" --json "$work/dice.json")
read -r t_gmsh m_gmsh < <(measure gmsh gmsh "$work/tets.msh" -3 -setnumber Mesh.SubdivisionAlgorithm 2 \
  -setnumber Mesh.SecondOrderLinear 1 -o "$work/hexes_gmsh.msh")
python3 - "$work" "$tets" "$t_ours" "$m_ours" "$t_gmsh" "$m_gmsh" "$m_info" <<'PY'
import json, sys
w, tets = sys.argv[1], int(sys.argv[2])
t_ours, m_ours, t_gmsh, m_gmsh, m_info = map(float, sys.argv[3:])
d = json.load(open(w + "/dice.json"))
hexes = d["hexes"]; dice_s = d["seconds"]["dice"]
def count_gmsh_hexes(path):
    n = 0
    with open(path) as f:
        for line in f:
            if line.startswith("$Elements"):
                break
        nblocks = int(f.readline().split()[0])
        for _ in range(nblocks):
            dim, tag, typ, cnt = map(int, f.readline().split())
            if typ == 5: n += cnt
            for _ in range(cnt): f.readline()
    return n
gh = count_gmsh_hexes(w + "/hexes_gmsh.msh")
print(f"tets                     {tets}")
print(f"hexes (tthex / gmsh)     {hexes} / {gh}")
print(f"{'':24} {'wall s':>9} {'peak MiB':>9}")
print(f"{'tthex dice':24} {t_ours:9.2f} {m_ours/1024:9.0f}")
print(f"{'gmsh subdivision':24} {t_gmsh:9.2f} {m_gmsh/1024:9.0f}")
print(f"{'ratio gmsh/tthex':24} {t_gmsh/max(t_ours,1e-9):9.1f}x {m_gmsh/max(m_ours,1):8.1f}x")
print(f"dicing stage alone       {dice_s:.3f} s = {hexes/max(dice_s,1e-9)/1e6:.1f} M hexes/s")
print(f"stages                   " + ", ".join(f"{k} {v:.2f}s" for k, v in d["seconds"].items()))
print(f"tthex memory per hex beyond the tet mesh: {(m_ours-m_info)*1024/hexes:.0f} B "
      f"(peak {m_ours/1024:.0f} MiB - reading the tets {m_info/1024:.0f} MiB)")
PY
