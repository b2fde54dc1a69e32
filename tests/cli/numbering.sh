#!/usr/bin/env bash
# One numbering everywhere (docs/formats.md, "Numbering"): the node picked by
# its node_id in a .vtu (what ParaView shows) is the node --node coarsens and
# the node gmsh and the solver deck name; element ids in the CSV, the worst
# list and the .vtu's element_id agree; messages about a TetGen file name the
# file's own ids.
source "$(dirname "$0")/lib.sh"
"$TTHEX" generate plate -o "$WORK/plate.vtu" --ascii >/dev/null  # the text is edited below
"$TTHEX" convert "$WORK/plate.vtu" "$WORK/plate.msh" >/dev/null
# the node at (2, 2, 1), as ParaView shows it: point data node_id
ID=$(/usr/bin/python3 -c "
import vtk,sys
r=vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update(); g=r.GetOutput()
ids=g.GetPointData().GetArray('node_id')
for i in range(g.GetNumberOfPoints()):
    if g.GetPoint(i)==(2.0,2.0,1.0): print(int(ids.GetValue(i)))
" "$WORK/plate.vtu")
check "picked node_id $ID (1-based: the 7 x 11 x 2 plate's node (2, 2, 1) is 2 + 2*7 + 77 + 1 = 94)" [ "$ID" = 94 ]
"$TTHEX" coarsen "$WORK/plate.vtu" -o "$WORK/by_id.tth" --node "$ID" --log "$WORK/by_id.jsonl" >/dev/null
"$TTHEX" coarsen "$WORK/plate.vtu" -o "$WORK/by_xyz.tth" --region sphere:2,2,1,1e-6 --log "$WORK/by_xyz.jsonl" >/dev/null
check "--node <node_id> merges at that node" /usr/bin/python3 -c "
import json; d=json.loads(open('$WORK/by_id.jsonl').readline()); assert d['node']==$ID and d['outcome']=='merged', d"
check "--node <node_id> coarsens the node at its coordinates" cmp -s "$WORK/by_id.tth" "$WORK/by_xyz.tth"
check "the coarsen log names the same node" cmp -s "$WORK/by_id.jsonl" "$WORK/by_xyz.jsonl"
# gmsh names that node by the same tag
check "gmsh's node tag of (2, 2, 1) is $ID" /usr/bin/python3 -c "
import gmsh
gmsh.initialize(); gmsh.option.setNumber('General.Terminal', 0); gmsh.open('$WORK/plate.msh')
tags, xyz, _ = gmsh.model.mesh.getNodes()
t=[int(tags[i]) for i in range(len(tags)) if tuple(xyz[3*i:3*i+3])==(2.0,2.0,1.0)]
gmsh.finalize(); assert t==[$ID], t"
"$TTHEX" export "$WORK/plate.vtu" -o "$WORK/plate.inp" >/dev/null
check "the .inp labels that node $ID" grep -qE "^$ID, 2\.?, 2\.?, 1\.?$" "$WORK/plate.inp"
"$TTHEX" export "$WORK/plate.vtu" -o "$WORK/plate.k" >/dev/null
check "the .k labels that node $ID" /usr/bin/python3 -c "
ok=[l for l in open('$WORK/plate.k') if l[:8].strip()=='$ID' and [float(l[8+16*k:24+16*k]) for k in range(3)]==[2,2,1]]
assert len(ok)==1"

# element ids: CSV, worst list, .vtu element_id and the message ids agree
/usr/bin/python3 - "$WORK/plate.vtu" "$WORK/bent.vtu" <<'EOF'
import sys
t=open(sys.argv[1]).read()
# move node (3, 5, 0) to make the hexes around it the worst
t=t.replace('\n3 5 0\n', '\n3.4 5.3 0\n', 1)
open(sys.argv[2],'w').write(t)
EOF
"$TTHEX" quality "$WORK/bent.vtu" --json "$WORK/q.json" --cells "$WORK/q.csv" >/dev/null
check "CSV ids are 1..n in file order" /usr/bin/python3 -c "
import csv; r=list(csv.reader(open('$WORK/q.csv')))[1:]; assert [int(x[0]) for x in r]==list(range(1,61)), r[:3]"
check "worst ids are the cells with that element_id, at their centroids" /usr/bin/python3 -c "
import json,vtk,csv
w=json.load(open('$WORK/q.json'))['worst_scaled_jacobian']
r=vtk.vtkXMLUnstructuredGridReader(); r.SetFileName('$WORK/bent.vtu'); r.Update(); g=r.GetOutput()
eid=g.GetCellData().GetArray('element_id')
rows={int(x[0]):x for x in list(csv.reader(open('$WORK/q.csv')))[1:]}
hdr=list(csv.reader(open('$WORK/q.csv')))[0]
sj=hdr.index('scaled_jacobian')
for e in w[:4]:
    c=[i for i in range(g.GetNumberOfCells()) if eid.GetValue(i)==e['id']]
    assert len(c)==1, e
    pts=g.GetCell(c[0]).GetPoints()
    cen=[sum(pts.GetPoint(k)[d] for k in range(8))/8 for d in range(3)]
    assert max(abs(a-b) for a,b in zip(cen,e['centroid']))<1e-12, (cen,e)
    assert abs(float(rows[e['id']][sj])-e['scaled_jacobian'])<1e-12
assert w[0]['scaled_jacobian']<0.99
"

# a TetGen file numbered from 1 whose tet 3 is flat and whose node 6 is unused
printf '6 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 0\n6 5 5 5\n' > "$WORK/t.node"
printf '3 4 0\n1 1 2 3 4\n2 2 5 3 4\n3 1 2 5 3\n' > "$WORK/t.ele"
"$TTHEX" info "$WORK/t.ele" > "$WORK/t_info.txt"
check "info names the flat tet by the file's id 3" grep -q "zero-volume tets (ids\? 3)" "$WORK/t_info.txt"
check "info names the unused node by the file's id 6" grep -qE "unused nodes \(ids? 6\)" "$WORK/t_info.txt"
expect_refusal "dice names the flat tet 3 and the unused node 6 as info does" "$WORK/t.tth" \
  "zero-volume tets \(ids? 3\).*unused nodes \(ids? 6\)|unused nodes \(ids? 6\).*zero-volume tets \(ids? 3\)" -- \
  "$TTHEX" dice "$WORK/t.ele" -o "$WORK/t.tth"
finish
