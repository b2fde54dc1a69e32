#!/usr/bin/env bash
# Tet meshes written by real software (gmsh in every format it writes, the
# TetGen executable, FreeCAD, CGAL) read by `tthex info` and `tthex dice`;
# gmsh's formats agree on counts, volume and materials.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
cat > two.geo <<'GEO'
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
Coherence;
Physical Volume("steel", 1) = {1};
Physical Volume("alu", 2) = {2};
Mesh.CharacteristicLengthMax = 0.4;
GEO
files=()
gen() { if gmsh -3 two.geo "$@" > /dev/null 2>&1; then files+=("${@: -1}"); else bad "gmsh $*"; fi; }
if command -v gmsh > /dev/null; then
  gen -format unv -o two.unv
  gen -format inp -o two.inp
  gen -format mesh -o two.mesh
  gen -format vtk -o two.vtk
  gen -format vtk -bin -o two_bin.vtk
  gen -format msh22 -o two22.msh
  gen -format msh41 -o two41.msh
  gen -format msh22 -bin -o two22b.msh
  gen -format msh41 -bin -o two41b.msh
  ref=""
  for f in "${files[@]}"; do
    if ! "$TTHEX" info "$f" --json "$f.json" > "$f.txt" 2> "$f.err"; then
      bad "info $f: $(cat "$f.err")"; continue
    fi
    sig="$(json_get "$f.json" tets) $(json_get "$f.json" nodes) $(printf '%.12f' "$(json_get "$f.json" volume)") $(/usr/bin/python3 -c "import json,sys; print(sorted(json.load(open(sys.argv[1]))['materials'].values()))" "$f.json") ok=$(json_get "$f.json" ok)"
    [ -z "$ref" ] && ref="$sig"
    check "gmsh $f agrees ($sig)" [ "$sig" = "$ref" ]
  done
  check "gmsh mesh is valid ($ref)" grep -q "ok=True" <<< "$ref"
  for f in two.unv two.inp two.mesh two.vtk two41b.msh; do
    check "dice $f" "$TTHEX" dice "$f" -o "$f.dice.vtu" > /dev/null
  done
else
  echo "gmsh not installed: skipping the gmsh formats"
fi
if command -v tetgen > /dev/null; then
  cp "$DATA/example.poly" .
  tetgen -pqA example.poly > /dev/null
  "$TTHEX" info example.1.ele --json tg.json > /dev/null
  check "tetgen: 672 tets in 2 regions" [ "$(json_get tg.json tets) $(json_get tg.json materials)" = "672 {'10': 650, '20': 22}" ]
  check "dice tetgen .ele" "$TTHEX" dice example.1.ele -o tg.vtu > /dev/null
fi
"$TTHEX" info "$DATA/constraint_centrif.inp" --json fc.json > /dev/null
check "FreeCAD deck: 7728 tets, 2 materials, 2 parts reported" [ "$(json_get fc.json tets) $(json_get fc.json materials) $(json_get fc.json components)" = "7728 {'1': 3857, '2': 3871} 2" ]
"$TTHEX" info "$DATA/tetra10_mesh.unv" --json u.json > /dev/null
"$TTHEX" info "$DATA/tetra10_mesh.inp" --json i.json > /dev/null
check "FreeCAD 10-node tet: unv and inp agree" [ "$(json_get u.json volume)" = "$(json_get i.json volume)" ]
check "dice CGAL medit" "$TTHEX" dice "$DATA/sphere_tets.mesh" -o sphere.vtu > /dev/null
finish
