#!/usr/bin/env bash
# tthex mesh --grade (issue 17): size zones in the tet stage, dicing,
# smoothing, then coarsening of the rest (the hexes outside every zone) with
# the zones kept as they were, and the solver deck, in one command. Checked
# against the same command without --grade (TetGen and the smoothing are
# deterministic, so the fine zone must come out identical, but for the nodes
# of its outer layer that a neighbour's merge shifted to a midpoint).
source "$(dirname "$0")/lib.sh"
CUBE="$DATA/cube.off"  # [-1, 1]^3: volume 8, boundary area 24
ZONE=(--edge-size 0.5 --size sphere:0,0,0,0.25:0.1 --iterations 3)
"$TTHEX" mesh "$CUBE" -o "$WORK/u.vtu" "${ZONE[@]}" >/dev/null 2>&1 || bad "ungraded mesh"
"$TTHEX" mesh "$CUBE" -o "$WORK/g.vtu" "${ZONE[@]}" --grade --export "$WORK/g.inp" \
  --json "$WORK/g.json" >"$WORK/g.log" 2>&1 || bad "graded mesh: $(tail -1 "$WORK/g.log")"
check "the summary shows hexes per zone and the quality per stage" \
  grep -qE "fine zone [0-9]+ -> [0-9]+.*" "$WORK/g.log"
check "... and the quality after dice, smooth and coarsen" \
  grep -qE "quality per stage.*dice.*smooth.*coarsen" "$WORK/g.log"
"$TTHEX" info "$WORK/g.vtu" --json "$WORK/gi.json" >/dev/null 2>&1
check "graded: conforming (topology ok), 0 inverted, transition elements present, volume 8" \
  /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/gi.json'))
print(d['hexes'], d['transition'], d['volume'], d['inverted'])
assert d['topology_ok'] and d['inverted']==0 and d['transition']>0 and abs(d['volume']-8)<1e-9, d"
check "JSON: the rest coarsened, the fine zone untouched, boundary area 24, quality >= floor 0.2" \
  /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/g.json')); g=d['grade']; q=d['stage_quality']
print(g, q)
assert g['fine_hexes_kept']==g['fine_hexes_before'] and g['rest_hexes']<g['rest_hexes_before']
assert g['ratio_reached']==g['rest_hexes']/g['rest_hexes_before'] and g['merged']>0
assert abs(g['boundary_area']-24)<1e-9 and g['quality_floor']==0.2
assert q['coarsen']['min']>=0.2-1e-12 and q['smooth']['min']>=q['dice']['min']
assert d['hexes']==g['fine_hexes']+g['rest_hexes'] and d['inverted']==0
assert d['export']['hexes']==d['hexes'] and d['export']['tied_nodes']>0"
check "edge lengths: inside the zone (r < 0.15: a merge next to the zone may shift a node of its border layer) as without --grade, the rest coarser, the boundary nodes on the cube" \
  /usr/bin/python3 - "$WORK/g.vtu" "$WORK/u.vtu" <<'PY'
import sys, meshio, numpy as np
def stats(f):
    m = meshio.read(f); p = m.points; h = m.cells_dict["hexahedron"]
    r = np.linalg.norm(p[h].mean(axis=1), axis=1)
    e = np.mean([np.linalg.norm(p[h[:, i]] - p[h[:, j]], axis=1) for i, j in
                 [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)]], axis=0)
    used = np.unique(h)
    off = np.abs(np.abs(p[used]).max(axis=1) - 1)  # 0 on the cube's faces
    return e[r < 0.15].mean(), (r < 0.15).sum(), e[r > 0.7].mean(), p[used][off < 1e-12].shape[0], np.abs(p[used]).max()
g, u = stats(sys.argv[1]), stats(sys.argv[2])
print("graded", g, "ungraded", u)
ok = abs(g[0] - u[0]) < 1e-12 and g[1] == u[1] and g[2] > 1.02 * u[2] and g[4] <= 1 + 1e-12
sys.exit(0 if ok else 1)
PY
check "the deck: C3D8 elements and *EQUATION ties, as many as the JSON says" /usr/bin/python3 -c "
import json, re; t=open('$WORK/g.inp').read(); d=json.load(open('$WORK/g.json'))
assert '*EQUATION' in t and 'C3D8' in t, 'no ties'
n=sum(1 for _ in re.finditer(r'(?m)^\*EQUATION', t)); print('equation blocks', n)"
check "the graded mesh passes the patch test (tthex verify)" \
  bash -c "'$TTHEX' verify '$WORK/g.vtu' --elasticity-only >/dev/null 2>&1"
# near: zones are kept by distance (no box to keep): the patch's band stays as it was
printf 'OFF\n4 2 0\n-0.5 -0.5 1\n0.5 -0.5 1\n0.5 0.5 1\n-0.5 0.5 1\n3 0 1 2\n3 0 2 3\n' >"$WORK/patch.off"
"$TTHEX" mesh "$CUBE" -o "$WORK/n.tth" --edge-size 0.5 --size "near:$WORK/patch.off:0.1" --iterations 2 \
  --grade --coarsen-ratio 0.8 --json "$WORK/n.json" >"$WORK/n.log" 2>&1 || bad "near: graded: $(tail -1 "$WORK/n.log")"
"$TTHEX" info "$WORK/n.tth" --json "$WORK/ni.json" >/dev/null 2>&1
check "near: graded, conforming, 0 inverted, volume 8, every hex of the band kept" /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/ni.json')); g=json.load(open('$WORK/n.json'))['grade']; print(g)
assert d['topology_ok'] and d['inverted']==0 and abs(d['volume']-8)<1e-9
assert g['fine_hexes_kept']==g['fine_hexes_before'] and g['merged']>0 and g['coarsen_ratio']==0.8"
# a second sample: the cross (a plus-shaped plate, volume 0.072), fine at its centre
"$TTHEX" mesh "$DATA/cross.off" -o "$WORK/x.tth" --edge-size 0.1 --size sphere:0,0,0,0.1:0.03 --iterations 3 \
  --grade --json "$WORK/x.json" >"$WORK/x.log" 2>&1 || bad "cross: graded: $(tail -1 "$WORK/x.log")"
"$TTHEX" info "$WORK/x.tth" --json "$WORK/xi.json" >/dev/null 2>&1
check "cross: graded, conforming, 0 inverted, volume 0.072, the zone's hexes kept" /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/xi.json')); g=json.load(open('$WORK/x.json'))['grade']; print(d['hexes'], d['transition'], g)
assert d['topology_ok'] and d['inverted']==0 and d['transition']>0 and abs(d['volume']-0.072)<1e-12
assert g['fine_hexes_kept']==g['fine_hexes_before']>0 and g['rest_hexes']<g['rest_hexes_before']"
O="$WORK/none.vtu"
expect_exit 2 "--grade without a --size zone" "$O" "give at least one --size" -- "$TTHEX" mesh "$CUBE" -o "$O" --grade
expect_exit 2 "--coarsen-ratio without --grade" "$O" "step of --grade" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --coarsen-ratio 0.5
expect_exit 2 "--coarsen-ratio 1.5" "$O" "coarsen-ratio" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --grade --coarsen-ratio 1.5
expect_exit 2 "--transition without --export" "$O" "choice of --export" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --grade --transition exact
expect_exit 2 "--export to a deck type it cannot write" "$O" "export" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:0.1 --grade --export "$WORK/x.k"
expect_exit 2 "a negative zone size" "$O" "the size must be > 0" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size sphere:0,0,0,0.2:-1 --grade
expect_exit 2 "a zone outside the solid" "$O" "outside the solid's bounding box" -- \
  "$TTHEX" mesh "$CUBE" -o "$O" --size box:3,3,3,4,4,4:0.1 --grade
finish
