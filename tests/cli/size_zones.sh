#!/usr/bin/env bash
# Size zones in the tet stage (issue 17): `tthex mesh --size` makes the tets
# fine inside a zone and grows them by --grading per layer away from it; the
# diced hexes stay conforming and valid; bad zones are refused before work.
# near:FILE zones are fine near a patch's triangles.
source "$(dirname "$0")/lib.sh"
CUBE="$DATA/cube.off"  # [-1, 1]^3
"$TTHEX" mesh "$CUBE" -o "$WORK/u.tth" --edge-size 0.25 --no-smooth --tets "$WORK/u.vtu" >/dev/null 2>&1 \
  || bad "uniform mesh"
"$TTHEX" mesh "$CUBE" -o "$WORK/g.tth" --edge-size 0.25 --size sphere:0,0,0,0.2:0.04 --no-smooth \
  --tets "$WORK/g.vtu" --json "$WORK/g.json" >"$WORK/g.log" 2>&1 || bad "graded mesh: $(tail -1 "$WORK/g.log")"
# mean tet edge by distance from the zone: inside about H (the calibrated
# volume bound: 1.28 H measured), growing outwards, and the far part as
# coarse as the uniform mesh's
check "edge lengths follow the zone (inside 0.75-1.35 H, growing outwards, far as uniform)" \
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
ok = 0.75 * 0.04 <= g[0] <= 1.35 * 0.04 and g[0] < g[1] < g[2] < g[3] and g[3] > 0.8 * u[3] and ng > nu
sys.exit(0 if ok else 1)
PY
# the sizes line: the mean of the distinct edges, over the mesh and over the
# edges whose midpoint is in the sphere, recomputed from the tets written
check "the sizes line's mean edges, recomputed from the tets (mesh, zone about H)" \
  /usr/bin/python3 - "$WORK/g.vtu" "$WORK/g.json" <<'PY'
import json, sys, meshio, numpy as np
m = meshio.read(sys.argv[1]); p = m.points; t = m.cells_dict["tetra"]
e = np.unique(np.sort(np.concatenate([t[:, [i, j]] for i, j in
                                      [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]]), axis=1), axis=0)
l = np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1)
inside = np.linalg.norm(0.5 * (p[e[:, 0]] + p[e[:, 1]]), axis=1) <= 0.2
d = json.load(open(sys.argv[2]))
print(d["tet_mean_edge"], l.mean(), d["tet_mean_edge_zones"], l[inside].mean())
assert abs(d["tet_mean_edge"] - l.mean()) < 1e-9 * l.mean()
assert abs(d["tet_mean_edge_zones"][0] - l[inside].mean()) < 1e-9 * l.mean()
assert 0.75 * 0.04 <= d["tet_mean_edge_zones"][0] <= 1.6 * 0.04
PY
"$TTHEX" info "$WORK/g.tth" --json "$WORK/gi.json" >/dev/null 2>&1
check "graded hexes: conforming, none inverted" /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/gi.json')); assert d['topology_ok'] and d['inverted']==0 and d['transition']==0, d"
check "--grading changes the growth (1.1 makes more tets than 1.6)" bash -c "
'$TTHEX' mesh '$CUBE' -o '$WORK/a.tth' --edge-size 0.25 --size box:-0.2,-0.2,-0.2,0.2,0.2,0.2:0.05 --grading 1.1 --no-smooth --json '$WORK/a.json' >/dev/null &&
'$TTHEX' mesh '$CUBE' -o '$WORK/b.tth' --edge-size 0.25 --size box:-0.2,-0.2,-0.2,0.2,0.2,0.2:0.05 --grading 1.6 --no-smooth --json '$WORK/b.json' >/dev/null &&
[ \$(/usr/bin/python3 -c \"import json; print(json.load(open('$WORK/a.json'))['tets'] > json.load(open('$WORK/b.json'))['tets'])\") = True ]"
O="$WORK/none.tth"
expect_exit 2 "a zone without its size" "$O" "expected box.*:H, sphere.*:H or near:FILE:H" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2
expect_exit 2 "a zero size" "$O" "the size must be > 0" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0
expect_exit 2 "trailing text in the size" "$O" "not a finite number" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1x
expect_exit 2 "a zone without quality meshing" "$O" "needs quality meshing" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --radius-edge 0
expect_exit 2 "--grading 1 (no growth)" "$O" "grading" -- "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --grading 1
# near: zones: fine near a patch of triangles (a 1 x 1 square on the top face)
printf 'OFF\n4 2 0\n-0.5 -0.5 1\n0.5 -0.5 1\n0.5 0.5 1\n-0.5 0.5 1\n3 0 1 2\n3 0 2 3\n' >"$WORK/patch.off"
"$TTHEX" mesh "$CUBE" -o "$WORK/n.tth" --edge-size 0.25 --size "near:$WORK/patch.off:0.05" --no-smooth \
  --tets "$WORK/n.vtu" --json "$WORK/n.json" >"$WORK/n.log" 2>&1 || bad "near: mesh: $(tail -1 "$WORK/n.log")"
# the edge lengths by distance to the square, against the uniform mesh:
# about H on it, growing away from it, far as uniform. The band against the
# boundary comes out coarser than a zone inside (1.5 H measured): TetGen
# splits a boundary triangle only when a new point encroaches on it.
cat >"$WORK/near.py" <<'PY'
import sys, meshio, numpy as np
def stats(f):
    m = meshio.read(f); p = m.points; t = m.cells_dict["tetra"]; c = p[t].mean(axis=1)
    d = np.sqrt(np.maximum(np.abs(c[:, 0]) - 0.5, 0)**2 + np.maximum(np.abs(c[:, 1]) - 0.5, 0)**2
                + (1 - c[:, 2])**2)  # distance to the square
    e = np.mean([np.linalg.norm(p[t[:, i]] - p[t[:, j]], axis=1)
                 for i, j in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]], axis=0)
    return [e[(d >= lo) & (d < hi)].mean() for lo, hi in [(0, 0.05), (0.1, 0.2), (0.3, 0.5), (1.2, 3)]]
g, u = stats(sys.argv[1]), stats(sys.argv[2])
print("near", [round(x, 3) for x in g], "uniform", [round(x, 3) for x in u])
sys.exit(0 if 0.75 * 0.05 <= g[0] <= 1.6 * 0.05 and g[0] < g[1] < g[2] < g[3] and g[3] > 0.8 * u[3] else 1)
PY
check "near: edge lengths follow the distance to the patch (0.75-1.6 H on it, growing, far as uniform)" \
  /usr/bin/python3 "$WORK/near.py" "$WORK/n.vtu" "$WORK/u.vtu"
"$TTHEX" info "$WORK/n.tth" --json "$WORK/ni.json" >/dev/null 2>&1
check "near: hexes conforming, none inverted" /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/ni.json')); assert d['topology_ok'] and d['inverted']==0, d"
check "near: the hex estimate bounds the count from above, within 3x" /usr/bin/python3 -c "
import json; e=json.load(open('$WORK/n.json'))['hexes_estimate']; n=json.load(open('$WORK/ni.json'))['hexes']
print(e, n); assert n <= e <= 3 * n"
# the same zone through CGAL Mesh_3 (its sizing field): fine on the patch,
# growing away from it, as Mesh_3's uniform mesh far from it
"$TTHEX" mesh "$CUBE" -o "$WORK/n3.tth" --mesher cgal --edge-size 0.25 --size "near:$WORK/patch.off:0.05" \
  --no-smooth --tets "$WORK/n3.vtu" >"$WORK/n3.log" 2>&1 || bad "near, Mesh_3: $(tail -1 "$WORK/n3.log")"
"$TTHEX" mesh "$CUBE" -o "$WORK/u3.tth" --mesher cgal --edge-size 0.25 --no-smooth --tets "$WORK/u3.vtu" \
  >"$WORK/u3.log" 2>&1 || bad "uniform, Mesh_3: $(tail -1 "$WORK/u3.log")"
check "near, Mesh_3: edge lengths follow the distance to the patch" \
  /usr/bin/python3 "$WORK/near.py" "$WORK/n3.vtu" "$WORK/u3.vtu"
expect_exit 2 "near: a missing patch file" "$O" "near:.*nofile.off.*cannot open" -- "$TTHEX" mesh "$CUBE" -o "$O" --size near:$WORK/nofile.off:0.1
expect_exit 2 "near: a patch without its size" "$O" "expected box" -- "$TTHEX" mesh "$CUBE" -o "$O" --size "near:$WORK/patch.off"
expect_exit 2 "a zone outside the solid's bounding box" "$O" "outside the solid's bounding box" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:5,5,5,1:0.05
expect_exit 2 "a zone in the bounding box but outside the solid (between the cross's arms)" "$O" \
  "outside the solid \(in its bounding box" -- "$TTHEX" mesh "$DATA/cross.off" -o "$O" --size sphere:0.4,0.4,0,0.05:0.02
expect_exit 1 "a zone too fine for --max-hexes (refused before TetGen)" "$O" "more in the --size zones.*max-hexes" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --edge-size 0.25 --size "near:$WORK/patch.off:0.0005"
finish
