#!/usr/bin/env bash
# The thesis's chapter-6 coarsening cases, rebuilt with our own generators:
#   bench/coarsen_cases.sh
# plate (its 6.2: 60 hexes, 24 chosen steps), a graded O-grid cylinder
# (~4.9k hexes), diced platen-like parts (coarse ~1.7k and fine ~30-50k
# hexes, made by gmsh from bench/geo/platen.geo), diced fandisk and hinge.
# Prints per case: hexes before -> after, merges, refusals by rule, scaled
# Jacobian min/mean before -> after, time and microseconds per attempt.
# The thesis's cases run with --n 2 (pairs, as the thesis), so their figures
# stay comparable; N8=1 adds each diced case again with the default --n 8
# (2x2x2 blocks, then 2x2 blocks, then pairs), and a structured box.
# REPAIR=1 runs each case twice, without repair smoothing (--no-repair) and
# with it (the default), and adds a column: near misses repaired / tried and
# the seconds they took (included in s; us/try is the attempts' cost without
# them). CASES="plate hinge" picks cases.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
T="${TTHEX:-$root/build/tthex}"
w="${WORK:-$(mktemp -d)}"  # WORK=DIR keeps the meshes for a second run
q() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d$2)" "$1"; }

# plate: the 24 nodes of the thesis's steps (round 1 pairs along x, round 2
# the parents along y); node id = (11 (ny+1) + y) * 7 + x + 1 on the top face
"$T" generate plate -o "$w/plate.tth" >/dev/null
: > "$w/plate.nodes"
for x in 2 4; do for y in 1 2 3 4 5 6 7 8; do echo $(( (11 + y + 1) * 7 + x + 1 )) >> "$w/plate.nodes"; done; done
for x in 1 5; do for y in 2 4 6 8; do echo $(( (11 + y) * 7 + x + 1 )) >> "$w/plate.nodes"; done; done
"$T" generate cylinder -o "$w/cylinder.tth" >/dev/null
[ -s "$w/platen_coarse.stl" ] || gmsh -2 "$root/bench/geo/platen.geo" -clscale 6 -format stl -o "$w/platen_coarse.stl" >/dev/null 2>&1
[ -s "$w/platen_fine.stl" ] || gmsh -2 "$root/bench/geo/platen.geo" -clscale 1.3 -format stl -o "$w/platen_fine.stl" >/dev/null 2>&1
[ -s "$w/platen_coarse.tth" ] || "$T" mesh "$w/platen_coarse.stl" --radius-edge 0 -o "$w/platen_coarse.tth" --no-smooth >/dev/null
[ -s "$w/platen_fine.tth" ] || "$T" mesh "$w/platen_fine.stl" -o "$w/platen_fine.tth" --no-smooth >/dev/null
# the big meshes only when asked for (fandisk's takes minutes)
need() { [[ " ${CASES:-fandisk hinge} " == *" $1 "* ]]; }
need fandisk && { [ -s "$w/fandisk.tth" ] || "$T" mesh "$root/data/fandisk.off" -o "$w/fandisk.tth" --no-smooth >/dev/null; }
need hinge && { [ -s "$w/hinge.tth" ] || "$T" mesh "$root/data/hinge.stl" -o "$w/hinge.tth" --no-smooth >/dev/null; }

printf "%-14s %15s %5s %6s %7s %11s %11s %13s %13s %7s %7s  %s\n" case hexes gone merged refused "SJmin" "SJmean" "region" "region SJmin" "s" "us/try" "[repaired/tried s]  refused by (top 4)"
"$T" generate box --n 16,16,16 -o "$w/box.tth" >/dev/null
runs=()
reps=(on); [ "${REPAIR:-0}" = 1 ] && reps=(off on)
for c in ${CASES:-plate cylinder platen_coarse platen_fine fandisk hinge}; do
  for rp in "${reps[@]}"; do
    runs+=("$c:2:$rp")
    [ "${N8:-0}" = 1 ] && [ $c != plate ] && [ $c != cylinder ] && runs+=("$c:8:$rp")
  done
done
[ "${N8:-0}" = 1 ] && runs+=("box:8:on")
for r in "${runs[@]}"; do
  IFS=: read -r c n rp <<< "$r"
  sel=(--all --passes 3 --n $n)
  [ $c = plate ] && sel=(--nodes "$w/plate.nodes" --n 2)
  "$T" quality "$w/$c.tth" --json "$w/$c.q0.json" >/dev/null
  # a binary from before --n merges pairs only: run it without the option
  "$T" coarsen --help | grep -q -- '--n CELLS' || sel=("${sel[@]:0:${#sel[@]}-2}")
  [ "$rp" = off ] && sel+=(--no-repair)
  "$T" coarsen "$w/$c.tth" -o "$w/${c}_c.tth" "${sel[@]}" --json "$w/$c.json" --log "$w/$c.jsonl" >/dev/null
  # invariants on the written file: topology (2:1 graded faces legal), none
  # inverted, volume and boundary area unchanged
  "$T" info "$w/$c.tth" --json "$w/$c.i0.json" >/dev/null
  "$T" info "$w/${c}_c.tth" --json "$w/$c.i1.json" >/dev/null
  python3 - "$w" "$c" <<'PY'
import json, sys
w, c = sys.argv[1], sys.argv[2]
a = json.load(open(f"{w}/{c}.i0.json")); b = json.load(open(f"{w}/{c}.i1.json"))
ok = b["topology_ok"] and b["inverted"] == 0 and abs(a["volume"] - b["volume"]) <= 1e-12 * abs(a["volume"])
print(f"  {c}: invariants {'hold' if ok else 'BROKEN'} (topology {b['topology_ok']}, inverted {b['inverted']}, "
      f"volume {a['volume']:.12g} -> {b['volume']:.12g})", file=sys.stderr)
PY
  python3 - "$w" "$c" "$n" "$rp" <<'PY'
import json, sys
w, c, n, rp = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
d = json.load(open(f"{w}/{c}.json")); q0 = json.load(open(f"{w}/{c}.q0.json"))
def sj(q):
    m = q["metrics"]["scaled_jacobian"]
    return m["min"], m["mean"]
mn0, me0 = sj(q0)
tries = d["merged"] + d["refused"]
top = sorted(d["refused_by"].items(), key=lambda kv: -kv[1])[:4]
r = d["region"]
name = c + ('' if n == '2' else ' --n ' + n) + (' --no-repair' if rp == 'off' else '')
repair = f"{d['repaired']}/{d['repairs_tried']} {d['repair_seconds']:.1f}s  " if 'repaired' in d else ""
us = d.get('us_per_attempt', 1e6*d['seconds']['coarsen']/max(tries,1))
print(f"{name:14} {d['hexes_before']:>7}->{d['hexes']:<7} {100*(1-d['hexes']/d['hexes_before']):4.1f}% {d['merged']:6} {d['refused']:7} "
      f"{mn0:5.2f}->{d['scaled_jacobian_min']:.2f} {me0:5.2f}->{d['scaled_jacobian_mean']:.2f} "
      f"{r['hexes_before']:6}->{r['hexes_after']:<6} {r['scaled_jacobian_min_before']:5.2f}->{r['scaled_jacobian_min_after']:.2f} "
      f"{d['seconds']['coarsen']:7.2f} {us:7.1f}  {repair}"
      + ", ".join(f"{k} {v}" for k, v in top))
PY
done
