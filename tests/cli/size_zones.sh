#!/usr/bin/env bash
# Size zones in the tet stage (issue 17): `tthex mesh --size` makes the tets
# fine inside a zone and grows them by --grading per layer away from it; the
# diced hexes stay conforming and valid; bad zones are refused before work.
source "$(dirname "$0")/lib.sh"
CUBE="$DATA/cube.off"  # [-1, 1]^3
"$TTHEX" mesh "$CUBE" -o "$WORK/u.tth" --edge-size 0.25 --no-smooth --tets "$WORK/u.vtu" >/dev/null 2>&1 \
  || bad "uniform mesh"
"$TTHEX" mesh "$CUBE" -o "$WORK/g.tth" --edge-size 0.25 --size sphere:0,0,0,0.2:0.04 --no-smooth \
  --tets "$WORK/g.vtu" --json "$WORK/g.json" >"$WORK/g.log" 2>&1 || bad "graded mesh: $(tail -1 "$WORK/g.log")"
# mean tet edge by distance from the zone: inside about H, growing outwards,
# and the far part as coarse as the uniform mesh's
check "edge lengths follow the zone (inside <= 1.25 H, growing outwards, far as uniform)" \
  /usr/bin/python3 - "$WORK/g.vtu" "$WORK/u.vtu" <<'PY'
import sys, meshio, numpy as np
def stats(f):
    m = meshio.read(f); p = m.points; t = m.cells_dict["tetra"]
    r = np.linalg.norm(p[t].mean(axis=1), axis=1)
    e = np.mean([np.linalg.norm(p[t[:, i]] - p[t[:, j]], axis=1)
                 for i, j in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]], axis=0)
    return [e[(r >= lo) & (r < hi)].mean() for lo, hi in [(0, 0.2), (0.2, 0.4), (0.4, 0.7), (1.0, 2.0)]], len(t)
(g, ng), (u, nu) = stats(sys.argv[1]), stats(sys.argv[2])
print("graded", [round(x, 3) for x in g], ng, "uniform", [round(x, 3) for x in u], nu)
ok = g[0] <= 1.25 * 0.04 and g[0] < g[1] < g[2] < g[3] and g[3] > 0.8 * u[3] and ng > nu
sys.exit(0 if ok else 1)
PY
"$TTHEX" info "$WORK/g.tth" --json "$WORK/gi.json" >/dev/null 2>&1
check "graded hexes: conforming, none inverted" /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/gi.json')); assert d['topology_ok'] and d['inverted']==0 and d['transition']==0, d"
check "--grading changes the growth (1.1 makes more tets than 1.6)" bash -c "
'$TTHEX' mesh '$CUBE' -o '$WORK/a.tth' --edge-size 0.25 --size box:-0.2,-0.2,-0.2,0.2,0.2,0.2:0.05 --grading 1.1 --no-smooth --json '$WORK/a.json' >/dev/null &&
'$TTHEX' mesh '$CUBE' -o '$WORK/b.tth' --edge-size 0.25 --size box:-0.2,-0.2,-0.2,0.2,0.2,0.2:0.05 --grading 1.6 --no-smooth --json '$WORK/b.json' >/dev/null &&
[ \$(/usr/bin/python3 -c \"import json; print(json.load(open('$WORK/a.json'))['tets'] > json.load(open('$WORK/b.json'))['tets'])\") = True ]"
O="$WORK/none.tth"
expect_exit 2 "a zone without its size" "$O" "expected box.*:H or sphere.*:H" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2
expect_exit 2 "a zero size" "$O" "the size must be > 0" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0
expect_exit 2 "trailing text in the size" "$O" "not a finite number" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1x
expect_exit 2 "a zone without quality meshing" "$O" "needs quality meshing" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --radius-edge 0
expect_exit 2 "--grading 1 (no growth)" "$O" "grading" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --grading 1
expect_exit 2 "near: zones say they are not built" "$O" "not built yet" -- "$TTHEX" mesh "$CUBE" -o "$O" --size near:x.off:0.1
finish
