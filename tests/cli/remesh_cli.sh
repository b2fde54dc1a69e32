#!/usr/bin/env bash
# tthex mesh --remesh remeshes the surface first (issue 15): the cube keeps its
# 12 feature edges on the hexes' boundary, --keep-surface keeps the input
# triangles exactly, and the refusals (--feature-angle, --max-deviation,
# --max-hexes) leave no output.
source "$(dirname "$0")/lib.sh"
py() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1"; }

O=$(fresh)
"$TTHEX" mesh "$DATA/cube.off" -o "$O/c.tth" --remesh --no-smooth --json "$O/c.json" >"$WORK/c.log" 2>&1 \
  || bad "mesh cube (remeshed): $(tail -1 "$WORK/c.log")"
check "cube remeshed: a remesh line with triangles in -> out" grep -qE "remesh .* 12 -> [0-9]+ triangles" "$WORK/c.log"
check "cube remeshed: more than its 12 input triangles" py "$O/c.json" "j['remeshed'] and j['remesh_triangles'] > 12"
check "cube remeshed: 12 of 12 feature edges kept, 8 corners" py "$O/c.json" "j['feature_edges'] == 12 and j['feature_edges_kept'] == 12 and j['remesh_corners'] == 8"
check "cube remeshed: Hausdorff <= 1e-3 diagonal, volume within 0.5 %" py "$O/c.json" "j['hausdorff_rel'] <= 1e-3 and abs(j['volume_change_pct']) <= 0.5"
check "cube remeshed: 4 hexes per tet, none inverted" py "$O/c.json" "j['hexes'] == 4 * j['tets'] and j['inverted'] == 0"
check "cube remeshed: the estimate was made" py "$O/c.json" "j['hexes_estimate'] > 0"

"$TTHEX" mesh "$DATA/cube.off" -o "$O/k.tth" --no-smooth --keep-surface --json "$O/k.json" >"$WORK/k.log" 2>&1 \
  || bad "mesh cube --keep-surface: $(tail -1 "$WORK/k.log")"
check "cube --keep-surface: no remesh stage" bash -c "! grep -q 'remesh ' '$WORK/k.log'"
check "cube --keep-surface: TetGen's 6 tets of the 12 triangles, 24 hexes, no fidelity stage (the kept surface is the boundary)" py "$O/k.json" "not j['remeshed'] and j['tets'] == 6 and j['hexes'] == 24 and 'hausdorff' not in j"

# a finely faceted sphere (icosahedron split 4 times, 5120 triangles): the
# remeshed chords leave the input facets a little, within the bound but
# not 0, so a tiny --max-deviation refuses it
/usr/bin/python3 - "$WORK/sphere.off" <<'PY'
import sys, math
t = (1 + 5 ** 0.5) / 2
v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
     (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
v = [tuple(c / math.sqrt(sum(x * x for x in p)) for c in p) for p in v]
f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
     (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
     (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
for _ in range(4):
    mid, g = {}, []
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            p = [(x + y) / 2 for x, y in zip(v[a], v[b])]
            n = math.sqrt(sum(x * x for x in p))
            v.append(tuple(x / n for x in p)); mid[k] = len(v) - 1
        return mid[k]
    for a, b, c in f:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        g += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    f = g
with open(sys.argv[1], "w") as o:
    o.write("OFF\n%d %d 0\n" % (len(v), len(f)))
    o.writelines("%.17g %.17g %.17g\n" % p for p in v)
    o.writelines("3 %d %d %d\n" % t for t in f)
PY
"$TTHEX" mesh "$WORK/sphere.off" -o "$O/s.tth" --remesh --no-smooth --json "$O/s.json" >"$WORK/s.log" 2>&1 \
  || bad "mesh sphere: $(tail -1 "$WORK/s.log")"
check "sphere: remeshed, no feature" py "$O/s.json" "j['remeshed'] and j['feature_edges'] == 0"
check "sphere: deviation > 0 and <= 1e-3 diagonal, volume within 0.5 %" py "$O/s.json" "0 < j['hausdorff_rel'] <= 1e-3 and abs(j['volume_change_pct']) <= 0.5"

N=$(fresh)
expect_exit 1 "--max-deviation exceeded" "$N/x.tth" "deviates|lies up to .* more than --max-deviation" -- \
  "$TTHEX" mesh "$WORK/sphere.off" -o "$N/x.tth" --remesh --no-smooth --max-deviation 1e-9 --json "$N/x.json"
check "--max-deviation: no file at all" empty "$N"
expect_exit 1 "--max-hexes exceeded" "$N/x.tth" "about .* hexes estimated .* more than --max-hexes 1000" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --remesh --max-hexes 1000 --json "$N/x.json"
check "--max-hexes: no file at all" empty "$N"
expect_exit 1 "--max-hexes with --edge-size" "$N/x.tth" "from the volume 8 over the volume bound" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --keep-surface --edge-size 0.001 --json "$N/x.json"
check "--max-hexes (edge size): no file at all" empty "$N"
# the joint's kept triangles make TetGen add 5,140 points (22,900 tets), far
# above the estimate from its 446 triangles: TetGen's budget of one point
# per 16 hexes stops it, and past the budget the exact count refuses
expect_exit 1 "--max-hexes: TetGen's point budget" "$N/x.tth" \
  "added its whole budget of 1000 points .* smallest angle is .* --max-hexes 16000 " -- \
  "$TTHEX" mesh "$DATA/joint.off" -o "$N/x.tth" --max-hexes 16000 --json "$N/x.json"
expect_exit 1 "--max-hexes: the exact count after TetGen" "$N/x.tth" \
  "made 22900 tets, 91600 hexes, more than --max-hexes 88000" -- \
  "$TTHEX" mesh "$DATA/joint.off" -o "$N/x.tth" --max-hexes 88000 --json "$N/x.json"
check "--max-hexes after TetGen: no file at all" empty "$N"
# TetGen's time limit: the fandisk takes TetGen 1.5-3 s
expect_exit 1 "--tetgen-time-limit" "$N/x.tth" "stopped after 0.2 s, its time limit.*--tetgen-time-limit 0.2 s" -- \
  "$TTHEX" mesh "$DATA/fandisk.off" -o "$N/x.tth" --tetgen-time-limit 0.2 --json "$N/x.json"
check "--tetgen-time-limit: no file at all" empty "$N"
expect_exit 2 "--tetgen-time-limit -1" "$N/x.tth" "tetgen-time-limit" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --tetgen-time-limit -1
expect_exit 2 "--tetgen-time-limit with --mesher cgal" "$N/x.tth" "TetGen's" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --mesher cgal --tetgen-time-limit 10
for v in 0 180 -5 abc; do
  expect_exit 2 "--feature-angle $v" "$N/x.tth" "feature-angle" -- \
    "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --remesh --feature-angle "$v"
done
expect_exit 2 "--max-hexes 0" "$N/x.tth" "max-hexes" -- "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --max-hexes 0
expect_exit 2 "--max-deviation -1" "$N/x.tth" "max-deviation" -- "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --remesh --max-deviation -1
expect_exit 2 "--feature-angle without --remesh" "$N/x.tth" "step of --remesh" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --feature-angle 30
expect_exit 2 "--remesh with --keep-surface" "$N/x.tth" "cannot be combined" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$N/x.tth" --remesh --keep-surface
check "refusals: nothing written" empty "$N"
finish
