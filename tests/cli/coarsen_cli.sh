#!/usr/bin/env bash
# tthex coarsen end to end: the thesis's plate (24 steps, 60 -> 36 hexes,
# scaled Jacobian 1), a graded cylinder and a diced solid with --all, the log,
# the invariants checked on the written files, and bad arguments.
source "$(dirname "$0")/lib.sh"
"$TTHEX" generate plate -o "$WORK/plate.tth" >/dev/null
: > "$WORK/plate.nodes"
for x in 2 4; do for y in 1 2 3 4 5 6 7 8; do echo $(( (11 + y + 1) * 7 + x + 1 )) >> "$WORK/plate.nodes"; done; done
for x in 1 5; do for y in 2 4 6 8; do echo $(( (11 + y) * 7 + x + 1 )) >> "$WORK/plate.nodes"; done; done
"$TTHEX" coarsen "$WORK/plate.tth" -o "$WORK/plate_c.tth" --nodes "$WORK/plate.nodes" \
  --log "$WORK/plate.jsonl" --json "$WORK/plate.json" >/dev/null
check "plate: 24 merges" [ "$(json_get "$WORK/plate.json" merged)" -eq 24 ]
check "plate: 60 -> 36 hexes" [ "$(json_get "$WORK/plate.json" hexes)" -eq 36 ]
check "plate: log has 24 lines" [ "$(wc -l < "$WORK/plate.jsonl")" -eq 24 ]
check "plate: log lines are JSON with outcome" /usr/bin/python3 -c "
import json,sys
for l in open('$WORK/plate.jsonl'):
    d=json.loads(l); assert d['outcome']=='merged' and len(d['elements'])==2 and d['parent_scaled_jacobian']>0.999999
"
"$TTHEX" quality "$WORK/plate_c.tth" --json "$WORK/plate_q.json" >/dev/null
check "plate: scaled Jacobian 1 and DP 1 everywhere" /usr/bin/python3 -c "
import json,sys
m=json.load(open('$WORK/plate_q.json'))['metrics']
for k in ('scaled_jacobian','dp'):
    assert abs(m[k]['min']-1)<1e-12 and abs(m[k]['max']-1)<1e-12, (k, m[k])
"
"$TTHEX" info "$WORK/plate_c.tth" --json "$WORK/plate_i.json" >/dev/null
check "plate: topology ok after round trip" [ "$(json_get "$WORK/plate_i.json" topology_ok)" = True ]
check "plate: volume 60" /usr/bin/python3 -c "
import json; v=json.load(open('$WORK/plate_i.json'))['volume']; assert abs(v-60)<1e-12, v"
# a rim node is refused by the edge check
"$TTHEX" coarsen "$WORK/plate.tth" -o "$WORK/rim.tth" --node $(( 11 * 7 + 5 * 7 + 1 )) --log "$WORK/rim.jsonl" >/dev/null
check "plate: rim node refused by the edge check" grep -q '"rule": "edge-check' "$WORK/rim.jsonl"
check "plate: a refusal with no pair has no elements (no [null, null])" /usr/bin/python3 -c "
import json
d=json.loads(open('$WORK/rim.jsonl').readline()); assert 'elements' not in d and 'null' not in open('$WORK/rim.jsonl').read(), d"

# graded cylinder, --all, in .vtu and .msh
"$TTHEX" generate cylinder -o "$WORK/cyl.tth" >/dev/null
"$TTHEX" info "$WORK/cyl.tth" --json "$WORK/cyl0.json" >/dev/null
"$TTHEX" coarsen "$WORK/cyl.tth" -o "$WORK/cyl_c.tth" --all --passes 2 --json "$WORK/cyl.json" >"$WORK/cyl.txt"
check "cylinder: the refusal table is aligned and sums to the refusals" /usr/bin/python3 -c "
import json,re
rows=[l for l in open('$WORK/cyl.txt') if l.startswith('    refused by ')]
ends={len(l.rstrip()) for l in rows}; counts=sum(int(l.split()[-1]) for l in rows)
j=json.load(open('$WORK/cyl.json'))
assert len(rows)>=3 and len(ends)==1 and counts==j['refused'], (rows, ends, counts)
assert max(len(r) for r in j['refused_by']) > 30  # a long rule name is in it"
"$TTHEX" info "$WORK/cyl_c.tth" --json "$WORK/cyl1.json" >/dev/null
check "cylinder: merged some" [ "$(json_get "$WORK/cyl.json" merged)" -gt 1000 ]
check "cylinder: topology ok" [ "$(json_get "$WORK/cyl1.json" topology_ok)" = True ]
check "cylinder: no inverted" [ "$(json_get "$WORK/cyl1.json" inverted)" -eq 0 ]
check "cylinder: volume unchanged" /usr/bin/python3 -c "
import json; a=json.load(open('$WORK/cyl0.json'))['volume']; b=json.load(open('$WORK/cyl1.json'))['volume']
assert abs(a-b)<=1e-12*abs(a), (a,b)"
"$TTHEX" convert "$WORK/cyl_c.tth" "$WORK/cyl_c2.tth" >/dev/null
check "cylinder: .tth round trip identical" cmp -s "$WORK/cyl_c.tth" "$WORK/cyl_c2.tth"

# a diced solid, with the no-shift option too
"$TTHEX" mesh "$DATA/joint.off" -o "$WORK/joint.tth" --keep-surface --no-smooth >/dev/null
for opt in "" --no-shift; do
  "$TTHEX" coarsen "$WORK/joint.tth" -o "$WORK/joint_c.tth" --region sphere:0,0,0,10 $opt --json "$WORK/jc.json" >/dev/null
  "$TTHEX" info "$WORK/joint_c.tth" --json "$WORK/jci.json" >/dev/null
  check "joint $opt: merged some" [ "$(json_get "$WORK/jc.json" merged)" -gt 100 ]
  check "joint $opt: topology ok" [ "$(json_get "$WORK/jci.json" topology_ok)" = True ]
done

# the coarsened meshes are valid finite-element meshes: patch test
"$TTHEX" generate box --n 40,4,4 -o "$WORK/box.tth" >/dev/null
"$TTHEX" coarsen "$WORK/box.tth" -o "$WORK/box_c.tth" --all --passes 3 >/dev/null
for f in box_c cyl_c joint_c; do
  check "patch test on coarsened $f" "$TTHEX" verify "$WORK/$f.tth" --tol 1e-9 --solver cg
done

# bad arguments
O="$WORK/bad.tth"
expect_exit 2 "no selection" "$O" "give at least one of --node, --nodes, --region, --all" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$O"
expect_refusal "missing node" "$O" "node 99999 does not exist" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$O" --node 99999
expect_refusal "bad region" "$O" "region" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$O" --region box:1,2,3
expect_refusal "bad node list" "$O" "bad\.nodes: line 2" -- bash -c "printf '5\nxyz\n' > '$WORK/bad.nodes'; '$TTHEX' coarsen '$WORK/plate.tth' -o '$O' --nodes '$WORK/bad.nodes'"
expect_refusal "bad quality floor" "$O" "min-quality" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$O" --all --min-quality abc
expect_refusal "zero passes" "$O" "passes" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$O" --all --passes 0
expect_refusal "unknown output format" "$WORK/bad.foo" "bad\.foo" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$WORK/bad.foo" --all
expect_refusal "input is tets" "$O" "" -- "$TTHEX" coarsen "$DATA/cube.off" -o "$O" --all
finish
