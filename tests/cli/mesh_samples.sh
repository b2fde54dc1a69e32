#!/usr/bin/env bash
# End to end: every sample solid -> tets -> hexes, in every output format;
# the dicing invariants checked on the written files with `tthex info`.
source "$(dirname "$0")/lib.sh"
# The input triangles as they are (--keep-surface): this is about TetGen,
# the dicing and the formats; remesh_cli.sh tests the remeshing.
# (the double torus's polygons are TetGen's facets: their fan split made
# TetGen -q1.2 refine to 2.4M tets)
for f in "$DATA"/cube.off "$DATA"/cross.off "$DATA"/joint.off "$DATA"/fandisk.off \
         "$DATA"/double-torus-example.off "$DATA"/hinge.stl "$DATA"/part1.stl; do
  n=$(basename "$f"); n=${n%.*}
  if ! "$TTHEX" mesh "$f" -o "$WORK/$n.vtu" --tets "$WORK/${n}_tets.vtu" --json "$WORK/$n.json" --no-smooth --keep-surface >"$WORK/$n.log" 2>&1; then
    bad "mesh $n: $(tail -1 "$WORK/$n.log")"; continue
  fi
  tets=$(json_get "$WORK/$n.json" tets); hexes=$(json_get "$WORK/$n.json" hexes)
  check "mesh $n: $tets tets -> $hexes hexes" [ "$hexes" -eq $((4 * tets)) ]
  check "mesh $n: no inverted hex" [ "$(json_get "$WORK/$n.json" inverted)" -eq 0 ]
  "$TTHEX" info "$WORK/$n.vtu" --json "$WORK/$n.info.json" >/dev/null
  check "info $n.vtu: hex count" [ "$(json_get "$WORK/$n.info.json" hexes)" -eq "$hexes" ]
  check "info $n.vtu: topology ok" [ "$(json_get "$WORK/$n.info.json" topology_ok)" = True ]
  # volume of the hexes equals the tets' volume
  "$TTHEX" info "$WORK/${n}_tets.vtu" --json "$WORK/$n.tinfo.json" >/dev/null
  check "volume $n: hexes == tets" /usr/bin/python3 -c "
import json,sys
h=json.load(open('$WORK/$n.info.json'))['volume']; t=json.load(open('$WORK/$n.tinfo.json'))['volume']
sys.exit(0 if abs(h-t) <= 1e-12*abs(t) else 1)"
  # quality report on the diced mesh: every metric, no NaN, none inverted
  if "$TTHEX" quality "$WORK/$n.vtu" --json "$WORK/$n.q.json" --cells "$WORK/$n.csv" >/dev/null 2>"$WORK/err"; then
    check "quality $n: report without NaN, none inverted" /usr/bin/python3 -c "
import json,math,sys
d=json.load(open('$WORK/$n.q.json'))
assert d['inverted']==0 and d['dp_nonpositive']==0, d['inverted']
for k,m in d['metrics'].items():
    for f in ('min','mean','max'): assert m[f] is not None and math.isfinite(m[f]), (k,f)
rows=sum(1 for _ in open('$WORK/$n.csv'))-1
assert rows==$hexes, rows
"
  else bad "quality $n: $(cat "$WORK/err")"; fi
  # dice from the written tets gives the same mesh, in .msh and .tth
  for ext in msh tth; do
    if "$TTHEX" dice "$WORK/${n}_tets.vtu" -o "$WORK/$n.$ext" --check --json "$WORK/$n.$ext.json" >/dev/null 2>"$WORK/err"; then
      check "dice $n -> .$ext: $hexes hexes" [ "$(json_get "$WORK/$n.$ext.json" hexes)" -eq "$hexes" ]
    else bad "dice $n -> .$ext: $(cat "$WORK/err")"; fi
  done
done
# TetGen leaves a flat tet (normalized volume 4e-16) between coplanar
# boundary facets of the joint at this bound (the last of the three tries
# that `--max-volume 1.5e-5` made before the oversized tets were bisected):
# it is removed, or its hexes fail the check (smoothed or not)
n=joint_flat
if "$TTHEX" mesh "$DATA/joint.off" --max-volume 9.659614715457405e-06 --no-smooth -o "$WORK/$n.tth" --json "$WORK/$n.json" >"$WORK/$n.log" 2>&1; then
  check "mesh joint -a 9.66e-6: the flat boundary tet removed ($(grep -o '[0-9]* flat boundary tets\? removed' "$WORK/$n.log"))" \
    [ "$(json_get "$WORK/$n.json" tets_flat_removed)" -ge 1 ]
  check "mesh joint -a 9.66e-6: no inverted hex" [ "$(json_get "$WORK/$n.json" inverted)" -eq 0 ]
  "$TTHEX" info "$WORK/$n.tth" --json "$WORK/$n.info.json" >/dev/null
  "$TTHEX" info "$DATA/joint.off" --json "$WORK/$n.sinfo.json" >/dev/null
  check "mesh joint -a 9.66e-6: topology ok" [ "$(json_get "$WORK/$n.info.json" topology_ok)" = True ]
  check "mesh joint -a 9.66e-6: the solid's volume" /usr/bin/python3 -c "
import json,sys
h=json.load(open('$WORK/$n.info.json'))['volume']; s=json.load(open('$WORK/$n.sinfo.json'))['volume']
sys.exit(0 if abs(h-s) <= 1e-5*abs(s) else 1)"  # info prints 6 digits
else bad "mesh joint -a 9.66e-6: $(tail -1 "$WORK/$n.log")"; fi
# the femur remeshed: CGAL 5.5's relaxation crashed (out-of-range read at a
# vertex whose triangles were all degenerate), and later left 167 pairs of
# crossing triangles (it slid fixed vertices); now its degenerate triangles
# go before each pass, tthex relaxes with the fixed vertices held, and the
# result (572k triangles, a solid with nothing to repair) is refused by the
# hex estimate in one line, exit 1
n=femur_remesh
"$TTHEX" mesh "$DATA/femur.off" --remesh --no-smooth -o "$WORK/$n.tth" >"$WORK/$n.log" 2>&1
rc=$?
check "mesh femur --remesh: refused, exit 1 (not a crash: $rc)" [ "$rc" -eq 1 ]
check "mesh femur --remesh: the remeshed surface was a solid" \
  grep -qE "^  remesh .* triangles" "$WORK/$n.log"
check "mesh femur --remesh: no crossing triangles to repair" \
  bash -c "! grep -q 'crossing triangle pairs repaired' '$WORK/$n.log'"
check "mesh femur --remesh: refused by the hex estimate" grep -q "more than --max-hexes" "$WORK/$n.log"
check "mesh femur --remesh: no output" [ ! -e "$WORK/$n.tth" ]
finish
