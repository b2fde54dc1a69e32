#!/usr/bin/env bash
# Graded meshes in every format we write: coarsen -> .vtu / .msh / .tth ->
# read back -> the same nodes, hexes, slots, topology and `tthex verify`
# result; gmsh's own re-save (4.1, 2.2, binary) and VTK's keep the slots;
# --drop-transitions gives a mesh that info calls non-conforming and export
# refuses; a broken slot table is refused in one line.
source "$(dirname "$0")/lib.sh"
# the same .tth, byte for byte (materials and their names too)
same_mesh() { cmp -s "$1" "$2"; }
same_keys() {  # same_keys A.json B.json KEY...: equal values
  local a="$1" b="$2"; shift 2
  /usr/bin/python3 -c "
import json,sys
a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2]))
bad=[k for k in sys.argv[3:] if a[k]!=b[k]]
assert not bad, [(k,a[k],b[k]) for k in bad]" "$a" "$b" "$@"
}

"$TTHEX" generate plate -o "$WORK/plate.tth" >/dev/null
"$TTHEX" generate box --n 6,6,3 -o "$WORK/box.tth" >/dev/null
for base in plate box; do
  fz=""; [ $base = plate ] && fz=--free-z
  B="$WORK/${base}_c"
  "$TTHEX" coarsen "$WORK/$base.tth" -o "$B.tth" --all --passes 3 >/dev/null
  "$TTHEX" info "$B.tth" --json "$B.info.json" >/dev/null
  "$TTHEX" verify "$B.tth" $fz --json "$B.verify.json" >/dev/null
  check "$base: graded (transition elements and graded faces)" /usr/bin/python3 -c "
import json; d=json.load(open('$B.info.json')); assert d['transition']>=4 and d['graded_faces']>0 and d['topology_ok'], d"
  for ext in vtu msh; do
    # coarsen writes the format itself; convert reads it back to .tth
    "$TTHEX" coarsen "$WORK/$base.tth" -o "$B.$ext" --all --passes 3 >/dev/null
    "$TTHEX" convert "$B.$ext" "$B.$ext.tth" >/dev/null
    check "$base .$ext: same nodes, hexes and slots as .tth" same_mesh "$B.tth" "$B.$ext.tth"
    "$TTHEX" info "$B.$ext" --json "$B.$ext.info.json" >/dev/null
    check "$base .$ext: same topology" same_keys "$B.info.json" "$B.$ext.info.json" \
      hexes transition nodes interior_faces boundary_faces graded_faces nonconforming_faces topology_ok volume
    "$TTHEX" verify "$B.$ext" $fz --json "$B.$ext.verify.json" >/dev/null
    check "$base .$ext: same verify result" same_keys "$B.verify.json" "$B.$ext.verify.json" \
      hexes transition_elements nodes boundary_nodes fixed_nodes slot_nodes passed
  done
  # gmsh saves the .msh again (its own writer, three encodings)
  for fmt in "" "-format msh22" "-bin"; do
    rm -f "$B.g.msh"
    gmsh "$B.msh" -save $fmt -o "$B.g.msh" >/dev/null 2>&1
    check "$base: gmsh -save $fmt wrote a file" test -s "$B.g.msh"
    "$TTHEX" convert "$B.g.msh" "$B.g.tth" >/dev/null
    if [ "$fmt" = "-format msh22" ]; then
      # gmsh's 2.2 writer numbers the nodes 1..n: the ids change, the slots follow
      "$TTHEX" info "$B.g.msh" --json "$B.g.json" >/dev/null
      check "$base: slots survive gmsh -save $fmt (nodes renumbered)" same_keys "$B.info.json" \
        "$B.g.json" hexes transition nodes interior_faces boundary_faces graded_faces topology_ok volume
    else
      check "$base: slots survive gmsh -save $fmt" same_mesh "$B.tth" "$B.g.tth"
    fi
  done
  # VTK (ParaView's writer: appended, zlib) saves the .vtu again
  /usr/bin/python3 -c "
import vtk,sys
r=vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()
w=vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(r.GetOutput()); w.SetFileName(sys.argv[2])
w.SetCompressorTypeToZLib(); w.SetDataModeToAppended(); w.Write()
t=r.GetOutput().GetCellData().GetArray('transition')
assert t is not None and sum(t.GetValue(i) for i in range(t.GetNumberOfTuples()))>=4
" "$B.vtu" "$B.vtk.vtu"
  "$TTHEX" convert "$B.vtk.vtu" "$B.vtk.tth" >/dev/null
  check "$base: slots survive a VTK re-save (and ParaView sees 'transition')" same_mesh "$B.tth" "$B.vtk.tth"
done

# our own solver decks read back as the graded mesh (both exports, .inp and .k)
for mode in constraints exact; do
  for ext in inp k; do
    D="$WORK/box_c.$mode.$ext"
    "$TTHEX" export "$WORK/box_c.tth" -o "$D" --transition $mode >/dev/null
    "$TTHEX" convert "$D" "$D.tth" >/dev/null
    check "deck $mode .$ext reads back as the graded mesh" same_mesh "$WORK/box_c.tth" "$D.tth"
    "$TTHEX" verify "$D" --json "$D.verify.json" >/dev/null
    check "deck $mode .$ext: same verify result" same_keys "$WORK/box_c.verify.json" "$D.verify.json" \
      hexes transition_elements nodes boundary_nodes fixed_nodes slot_nodes passed
    "$TTHEX" info "$D" --json "$D.info.json" >/dev/null
    check "deck $mode .$ext: info reads it, same topology" same_keys "$WORK/box_c.info.json" \
      "$D.info.json" hexes transition nodes interior_faces boundary_faces graded_faces topology_ok
  done
done
sed 's/^\*\* TTHEX PARENTS/** parents/' "$WORK/box_c.exact.inp" > "$WORK/nopar.inp"
expect_refusal "exact deck without its parents table" "$WORK/nopar.tth" "nopar\.inp: line [0-9]+: .*TTHEX PARENTS comment is missing" -- \
  "$TTHEX" convert "$WORK/nopar.inp" "$WORK/nopar.tth"
expect_refusal "dice refuses a hex deck" "$WORK/d.tth" "holds hexes, a tet mesh was expected" -- \
  "$TTHEX" dice "$WORK/box_c.constraints.inp" -o "$WORK/d.tth"

# without the slots the mesh is non-conforming, and says so
"$TTHEX" convert "$WORK/box_c.tth" "$WORK/drop.vtu" --drop-transitions >/dev/null
"$TTHEX" info "$WORK/drop.vtu" > "$WORK/drop.txt"
"$TTHEX" info "$WORK/drop.vtu" --json "$WORK/drop.json" >/dev/null
check "dropped: info says non-conforming (N faces)" grep -qE "topology +non-conforming \([0-9]+ faces\)" "$WORK/drop.txt"
check "dropped: info never says topology ok" bash -c "! grep -q 'topology  *ok' '$WORK/drop.txt'"
check "dropped: json topology_ok false, nonconforming_faces > 0" /usr/bin/python3 -c "
import json; d=json.load(open('$WORK/drop.json')); assert not d['topology_ok'] and d['nonconforming_faces']>0 and d['transition']==0, d"
expect_refusal "dropped: export refuses" "$WORK/drop.inp" "non-conforming \([0-9]+ faces\)" -- \
  "$TTHEX" export "$WORK/drop.vtu" -o "$WORK/drop.inp"
expect_refusal "dropped: coarsen refuses" "$WORK/drop2.vtu" "non-conforming" -- \
  "$TTHEX" coarsen "$WORK/drop.vtu" -o "$WORK/drop2.vtu" --all
"$TTHEX" convert "$WORK/box_c.tth" "$WORK/drop.msh" --drop-transitions >/dev/null
check "dropped .msh has no graded elements" bash -c "! grep -q tthex: '$WORK/drop.msh'"

# a mesh whose slots .msh cannot express (a midface node without its face's
# midedge nodes) is refused in one line naming the formats that can
"$TTHEX" generate box --n 2,1,1 -o "$WORK/two.tth" >/dev/null
/usr/bin/python3 - "$WORK/two.tth" <<'EOF'
import sys
t=open(sys.argv[1]).read().split('\n')
i=t.index('NODES 12'); t[i]='NODES 13'; t.insert(i+13, '13 0.5 0.5 0')
j=t.index('HEXES 2'); row=t[j+1].split(); row[2+24]='13'; t[j+1]=' '.join(row)
open(sys.argv[1],'w').write('\n'.join(t))
EOF
expect_refusal ".msh refuses slots it cannot express" "$WORK/two.msh" \
  "two\.msh: \.msh cannot carry this mesh's transition elements \(hex 1 has a midface node .*\.tth or \.vtu, or a solver deck with tthex export.*--drop-transitions" -- \
  "$TTHEX" convert "$WORK/two.tth" "$WORK/two.msh"
"$TTHEX" convert "$WORK/two.tth" "$WORK/two.msh" --drop-transitions >/dev/null
check "--drop-transitions writes it" test -s "$WORK/two.msh"
"$TTHEX" convert "$WORK/two.tth" "$WORK/two.vtu" >/dev/null
"$TTHEX" convert "$WORK/two.vtu" "$WORK/two2.tth" >/dev/null
check ".vtu carries any slot set, as .tth does" same_mesh "$WORK/two.tth" "$WORK/two2.tth"

# the same mesh as ASCII .vtu: the same mesh again, and text to break below
"$TTHEX" convert "$WORK/box_c.tth" "$WORK/box_a.vtu" --ascii >/dev/null
"$TTHEX" convert "$WORK/box_a.vtu" "$WORK/box_a.tth" >/dev/null
check "box: ASCII .vtu (--ascii) reads back as the binary one" same_mesh "$WORK/box_c.vtu.tth" "$WORK/box_a.tth"
check "box: the binary .vtu is the smaller" [ "$(stat -c %s "$WORK/box_c.vtu")" -lt "$(stat -c %s "$WORK/box_a.vtu")" ]
# a slot table that is broken is refused in one line
sed 's/Name="tthex_slots" NumberOfComponents="18"/Name="tthex_slots" NumberOfComponents="17"/' \
  "$WORK/box_a.vtu" > "$WORK/c17.vtu"
expect_refusal "slot table with 17 components" "" "c17\.vtu: line [0-9]+: .*17 components, 18 expected" -- \
  "$TTHEX" info "$WORK/c17.vtu"
/usr/bin/python3 - "$WORK/box_a.vtu" "$WORK/range.vtu" <<'EOF'
import re,sys
t=open(sys.argv[1]).read()
a=t.index('Name="tthex_slots"'); b=t.index('\n',a)+1
row=t[b:t.index('\n',b)].split(); row[0]='99999'
open(sys.argv[2],'w').write(t[:b]+' '.join(row)+t[t.index('\n',b):])
EOF
expect_refusal "slot id out of range" "" "range\.vtu: line [0-9]+: .*cell 1, slot 8: node_id 99999 is no point's node_id" -- \
  "$TTHEX" convert "$WORK/range.vtu" "$WORK/range.tth"
head -c $(( $(stat -c %s "$WORK/box_c.msh") - 300 )) "$WORK/box_c.msh" > "$WORK/trunc.msh"
expect_refusal "truncated graded .msh" "$WORK/trunc.tth" "trunc\.msh: line [0-9]+: " -- \
  "$TTHEX" convert "$WORK/trunc.msh" "$WORK/trunc.tth"
finish
