#!/usr/bin/env bash
# Malformed tet files of every format: `tthex info` and `tthex dice` exit
# non-zero with one stderr line naming the file and the line, and write no
# output file.
source "$(dirname "$0")/lib.sh"
F="$DATA/formats"
both() {  # both NAME FILE PATTERN
  expect_refusal "info $1" "" "$3" -- "$TTHEX" info "$2"
  expect_refusal "dice $1" "$WORK/out.vtu" "$3" -- "$TTHEX" dice "$2" -o "$WORK/out.vtu"
}
# an element naming a missing node
sed 's/^1, 5, 6, 8, 9$/1, 5, 6, 8, 99/' "$F/g.inp" > "$WORK/missing.inp"
both "inp missing node" "$WORK/missing.inp" "missing\.inp: line [0-9]+: .*missing node 99"
sed 's/^         5         6         8         9$/         5         6         8        99/' "$F/g.unv" > "$WORK/missing.unv"
both "unv missing node" "$WORK/missing.unv" "missing\.unv: line [0-9]+: .*missing node 99"
sed 's/^ 5 6 8 9 2$/ 5 6 8 99 2/' "$F/g.mesh" > "$WORK/missing.mesh"
both "medit missing vertex" "$WORK/missing.mesh" "missing\.mesh: line [0-9]+: .*missing vertex 99"
# non-numeric token, NaN, huge number, negative and duplicate ids
sed 's/^9, 0.5, 0.5, 2$/9, 0.5, abc, 2/' "$F/g.inp" > "$WORK/token.inp"
both "inp non-numeric" "$WORK/token.inp" "token\.inp: line 12: expected coordinate"
sed 's/^9, 0.5, 0.5, 2$/9, 0.5, nan, 2/' "$F/g.inp" > "$WORK/nan.inp"
both "inp NaN" "$WORK/nan.inp" "nan\.inp: line 12: .*(finite|expected)"
sed 's/^9, 0.5, 0.5, 2$/9, 0.5, 1e999, 2/' "$F/g.inp" > "$WORK/huge.inp"
both "inp huge number" "$WORK/huge.inp" "huge\.inp: line 12: .*out of range"
sed 's/^2, 1, 0, 0$/-2, 1, 0, 0/' "$F/g.inp" > "$WORK/neg.inp"
both "inp negative id" "$WORK/neg.inp" "neg\.inp: line 5: negative node id"
sed 's/^2, 1, 0, 0$/1, 1, 0, 0/' "$F/g.inp" > "$WORK/dup.inp"
both "inp duplicate id" "$WORK/dup.inp" "dup\.inp: line 5: duplicate node id 1"
# wrong counts
sed '/Tetrahedra/{n;s/.*/ 5/}' "$F/g.mesh" > "$WORK/count.mesh"
both "medit wrong count" "$WORK/count.mesh" "count\.mesh: line [0-9]+: "
sed 's/^9 3 0 0$/12 3 0 0/' "$F/m.node" > "$WORK/count.node"; cp "$F/m.ele" "$WORK/count.ele"
both "tetgen wrong node count" "$WORK/count.ele" "count\.node: line [0-9]+: unexpected end of file"
sed 's/^CELLS 3 12$/CELLS 3 13/' "$F/m.vtk" > "$WORK/count.vtk"
both "vtk wrong count" "$WORK/count.vtk" "count\.vtk: line [0-9]+: "
# truncated at every section
for k in 3 12 22 26 29; do
  head -n $k "$F/g.unv" > "$WORK/trunc$k.unv"
  both "unv truncated at line $k" "$WORK/trunc$k.unv" "trunc$k\.unv: line [0-9]+: "
done
for k in 4 16 20; do
  head -n $k "$F/g.mesh" > "$WORK/trunc$k.mesh"
  both "medit truncated at line $k" "$WORK/trunc$k.mesh" "trunc$k\.mesh: line [0-9]+: "
done
head -n 14 "$F/g.vtk" > "$WORK/trunc.vtk"
both "vtk truncated" "$WORK/trunc.vtk" "trunc\.vtk: line [0-9]+: "
printf '*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=C3D4\n1, 1, 2,\n' > "$WORK/trunc_el.inp"
both "inp truncated element" "$WORK/trunc_el.inp" "trunc_el\.inp: line 4: .*has 2 nodes"
printf '/PREP7\nNBLOCK,6,SOLID,1,1\n(3i9,6e21.13e3)\n        1        0        0  1.0E+00\n' > "$WORK/trunc.cdb"
both "cdb truncated NBLOCK" "$WORK/trunc.cdb" "trunc\.cdb: line 2: NBLOCK is not closed"
printf 'N,1,0,0,0\nN,2,1,0,0\nN,3,0,1,0\nEN,1,1,2,3,4\n' > "$WORK/missing.ans"
both "ans missing node" "$WORK/missing.ans" "missing\.ans: line 4: element 1 names missing node 4"
# binary garbage
head -c 4000 /dev/urandom > "$WORK/garbage.unv"
both "unv binary garbage" "$WORK/garbage.unv" "garbage\.unv: line [0-9]+: "
head -c 4000 /dev/urandom > "$WORK/garbage.vtk"
both "vtk binary garbage" "$WORK/garbage.vtk" "garbage\.vtk: line [0-9]+: "
head -c 4000 /dev/urandom > "$WORK/garbage.mesh"
both "medit binary garbage" "$WORK/garbage.mesh" "garbage\.mesh: line [0-9]+: "
# degenerate geometry: an inverted tet is reported by info
sed 's/^1, 5, 6, 8, 9$/1, 6, 5, 8, 9/' "$F/g.inp" > "$WORK/inverted.inp"
"$TTHEX" info "$WORK/inverted.inp" --json "$WORK/inv.json" > /dev/null
check "info counts an inverted tet" [ "$(json_get "$WORK/inv.json" inverted)" = 1 ]
finish
