#!/usr/bin/env bash
# tthex mesh --mesher cgal: CGAL Mesh_3 as the second tetrahedralizer
# (issue 15). The cube keeps its 12 creases and its volume, the hexes are
# valid and conforming, two runs give the same mesh, and the TetGen options
# that mean nothing to Mesh_3 are refused before any work.
source "$(dirname "$0")/lib.sh"
py() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1"; }

O=$(fresh)
for run in 1 2; do
  "$TTHEX" mesh "$DATA/cube.off" -o "$O/c$run.tth" --mesher cgal --edge-size 0.25 --no-smooth \
    --json "$O/c$run.json" >"$WORK/c$run.log" 2>&1 || bad "mesh cube --mesher cgal: $(tail -1 "$WORK/c$run.log")"
done
check "cube, Mesh_3: the stage names CGAL Mesh_3" grep -q "CGAL Mesh_3: edge 0.25" "$WORK/c1.log"
check "cube, Mesh_3: mesher cgal, 4 hexes per tet, none inverted" py "$O/c1.json" \
  "j['mesher'] == 'cgal' and j['hexes'] == 4 * j['tets'] and j['tets'] > 100 and j['inverted'] == 0"
check "cube, Mesh_3: 12 of 12 creases kept, Hausdorff <= 1e-3 diagonal, volume within 0.5 %" py "$O/c1.json" \
  "j['feature_edges'] == 12 and j['feature_edges_kept'] == 12 and j['hausdorff_rel'] <= 1e-3 and abs(j['volume_change_pct']) <= 0.5"
check "cube, Mesh_3: the slivers perturbed and exuded (min dihedral >= 5 deg)" py "$O/c1.json" "j['mesh3_min_dihedral'] >= 5"
check "cube, Mesh_3: two runs give the same mesh" cmp -s "$O/c1.tth" "$O/c2.tth"
check "cube, Mesh_3: its 12 creases protected" py "$O/c1.json" "j['mesh3_crease_edges'] == 12"
# the joint's curved creases (its holes' rims): at the default size Mesh_3's
# protecting balls were an input mean edge apart, and the boundary's chords
# cut the rims (123 of 225 crease edges kept, Hausdorff 3.9e-3 of the
# diagonal); spaced by the rims' curvature, every one is kept (the distance
# left, 1.5e-3 to 2.2e-3 as the balls fall, is at the faceted cylinder's
# 9-degree folds, which no ball protects)
"$TTHEX" mesh "$DATA/joint.off" -o "$O/j.tth" --mesher cgal --no-smooth --json "$O/j.json" \
  >"$WORK/j.log" 2>&1 || bad "mesh joint --mesher cgal: $(tail -1 "$WORK/j.log")"
check "joint, Mesh_3: 225 of 225 creases protected and kept, Hausdorff <= 2.5e-3 diagonal" py "$O/j.json" \
  "j['mesh3_crease_edges'] == 225 and j['feature_edges_kept'] == 225 and j['hausdorff_rel'] <= 2.5e-3"
# part1's straight crease beside a crease arc: a ball as large as the
# straight part allows swallowed the arc's end, cut by 7.1e-3 of the
# diagonal, until the spacing grew slowly away from where it is needed
"$TTHEX" mesh "$DATA/part1.stl" -o "$O/p.tth" --mesher cgal --no-smooth --json "$O/p.json" \
  >"$WORK/p.log" 2>&1 || bad "mesh part1 --mesher cgal: $(tail -1 "$WORK/p.log")"
check "part1, Mesh_3: Hausdorff <= 2.5e-3 diagonal" py "$O/p.json" "j['hausdorff_rel'] <= 2.5e-3"
"$TTHEX" info "$O/c1.tth" --json "$O/ci.json" >/dev/null
check "cube, Mesh_3: topology ok, the cube's volume" py "$O/ci.json" "j['topology_ok'] and abs(j['volume'] - 8) < 8e-3"

# smoothed: valid, and the Mesh_3 tets' hexes smooth at least as well as
# the bound the cube's right angles allow
"$TTHEX" mesh "$DATA/cube.off" -o "$O/s.tth" --mesher cgal --edge-size 0.25 --json "$O/s.json" >"$WORK/s.log" 2>&1 \
  || bad "mesh cube --mesher cgal (smoothed): $(tail -1 "$WORK/s.log")"
check "cube, Mesh_3, smoothed: none inverted, min scaled Jacobian >= 0.2" py "$O/s.json" \
  "j['inverted'] == 0 and j['quality']['scaled_jacobian_min'] >= 0.2"

# refusals: before any work, exit 2, no output
for args in "--remesh" "--keep-surface" "--min-dihedral 10" "--max-dihedral 150" "--radius-edge 1.5"; do
  # shellcheck disable=SC2086
  expect_exit 2 "--mesher cgal $args" "$O/r.tth" "mesher|TetGen|Mesh_3" -- \
    "$TTHEX" mesh "$DATA/cube.off" -o "$O/r.tth" --mesher cgal $args
done
expect_exit 2 "--mesher gmsh" "$O/r.tth" "mesher" -- "$TTHEX" mesh "$DATA/cube.off" -o "$O/r.tth" --mesher gmsh
expect_exit 2 "--feature-angle without --remesh or cgal" "$O/r.tth" "remesh" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$O/r.tth" --feature-angle 30
# a request far beyond --max-hexes is refused before Mesh_3 runs
expect_exit 1 "--mesher cgal above --max-hexes" "$O/r.tth" "max-hexes" -- \
  "$TTHEX" mesh "$DATA/cube.off" -o "$O/r.tth" --mesher cgal --edge-size 0.01 --max-hexes 1000000
finish
