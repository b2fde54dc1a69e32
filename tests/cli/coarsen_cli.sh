#!/usr/bin/env bash
# tthex coarsen end to end: the thesis's plate (24 steps, 60 -> 36 hexes,
# scaled Jacobian 1), a graded cylinder and a diced solid with --all, the log,
# the invariants checked on the written files, and bad arguments.
source "$(dirname "$0")/lib.sh"
"$TTHEX" generate plate -o "$WORK/plate.tth" >/dev/null
: > "$WORK/plate.nodes"
for x in 2 4; do for y in 1 2 3 4 5 6 7 8; do echo $(( (11 + y + 1) * 7 + x + 1 )) >> "$WORK/plate.nodes"; done; done
for x in 1 5; do for y in 2 4 6 8; do echo $(( (11 + y) * 7 + x + 1 )) >> "$WORK/plate.nodes"; done; done
"$TTHEX" coarsen "$WORK/plate.tth" -o "$WORK/plate_c.tth" --nodes "$WORK/plate.nodes" --n 2 \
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

# C1, siblings of one generation: --all on the plate, in its own numbering
# and in shuffled ones (nodes and hexes renumbered, corners rotated; shuffle
# 4 merged a 4-cube parent with a 2-cube one before the rule, 1 -> 0.894),
# and on a box, keeps scaled Jacobian 1 everywhere
for s in 0 4 7; do
  /usr/bin/python3 - "$WORK/plate.tth" "$WORK/plate_s$s.tth" $s <<'PY'
import random, sys
src, dst, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
L = open(src).read().split('\n')
i = next(k for k, l in enumerate(L) if l.startswith('NODES ')); n = int(L[i].split()[1])
j = next(k for k, l in enumerate(L) if l.startswith('HEXES ')); h = int(L[j].split()[1])
r = random.Random(seed)
perm = list(range(1, n + 1))
if seed: r.shuffle(perm)
nodes = [None] * n
for ln in L[i + 1:i + 1 + n]:
    t = ln.split(); nodes[perm[int(t[0]) - 1] - 1] = ' '.join([str(perm[int(t[0]) - 1])] + t[1:])
hexes = []
for ln in L[j + 1:j + 1 + h]:
    t = ln.split(); c = [str(perm[int(x) - 1]) for x in t[2:10]]
    rot = r.randrange(4) if seed else 0
    hexes.append([t[1]] + c[rot:4] + c[:rot] + c[4 + rot:8] + c[4:4 + rot] + t[10:])
if seed: r.shuffle(hexes)
out = L[:i + 1] + nodes + L[i + 1 + n:j + 1] + [' '.join([str(k + 1)] + x) for k, x in enumerate(hexes)] + L[j + 1 + h:]
open(dst, 'w').write('\n'.join(out))
PY
  "$TTHEX" coarsen "$WORK/plate_s$s.tth" -o "$WORK/plate_s${s}_c.tth" --all --passes 3 --n 2 \
    --json "$WORK/plate_s$s.json" >/dev/null
  "$TTHEX" quality "$WORK/plate_s${s}_c.tth" --json "$WORK/plate_s${s}_q.json" >/dev/null
  check "plate shuffle $s --all: merged some, scaled Jacobian 1 everywhere" /usr/bin/python3 -c "
import json
j=json.load(open('$WORK/plate_s$s.json')); m=json.load(open('$WORK/plate_s${s}_q.json'))['metrics']['scaled_jacobian']
assert j['merged'] >= 12 and abs(m['min']-1) < 1e-12, (j['merged'], m)"
done
"$TTHEX" generate box --n 6,6,4 -o "$WORK/box664.tth" >/dev/null
"$TTHEX" coarsen "$WORK/box664.tth" -o "$WORK/box664_c.tth" --all --passes 3 --n 2 --json "$WORK/box664.json" >/dev/null
"$TTHEX" quality "$WORK/box664_c.tth" --json "$WORK/box664_q.json" >/dev/null
check "box 6x6x4 --all: scaled Jacobian 1 everywhere" /usr/bin/python3 -c "
import json
j=json.load(open('$WORK/box664.json')); m=json.load(open('$WORK/box664_q.json'))['metrics']['scaled_jacobian']
assert j['merged'] >= 20 and abs(m['min']-1) < 1e-12, (j['merged'], m)"

# 4- and 8-element coarsening: a box with --n 8 (the default) merges 2x2x2
# blocks first, the log lists their 8 elements, scaled Jacobian stays 1
"$TTHEX" generate box --n 8,8,8 -o "$WORK/box8.tth" >/dev/null
"$TTHEX" coarsen "$WORK/box8.tth" -o "$WORK/box8_c.tth" --all --passes 3 --log "$WORK/box8.jsonl" \
  --json "$WORK/box8.json" >/dev/null
"$TTHEX" quality "$WORK/box8_c.tth" --json "$WORK/box8_q.json" >/dev/null
"$TTHEX" info "$WORK/box8_c.tth" --json "$WORK/box8_i.json" >/dev/null
check "box 8x8x8 --n 8: 2x2x2 blocks merged, SJ 1, volume and topology kept" /usr/bin/python3 -c "
import json, collections
n=collections.Counter(len(json.loads(l)['elements']) for l in open('$WORK/box8.jsonl') if '\"merged\"' in l)
j=json.load(open('$WORK/box8.json')); q=json.load(open('$WORK/box8_q.json'))['metrics']['scaled_jacobian']
i=json.load(open('$WORK/box8_i.json'))
assert n[8] >= 27 and j['hexes'] == 512 - sum((k-1)*c for k, c in n.items()), (n, j['hexes'])
assert abs(q['min']-1) < 1e-12 and i['topology_ok'] and abs(i['volume']-512) < 1e-9, (q, i)"
check "patch test on the block-coarsened box" "$TTHEX" verify "$WORK/box8_c.tth" --tol 1e-9 --solver cg
"$TTHEX" coarsen "$WORK/box8.tth" -o "$WORK/box8_2.tth" --all --passes 3 --n 2 --log "$WORK/box8_2.jsonl" >/dev/null
check "box --n 2: pairs only" /usr/bin/python3 -c "
import json
assert all(len(json.loads(l)['elements']) == 2 for l in open('$WORK/box8_2.jsonl') if '\"merged\"' in l)"
expect_exit 2 "bad --n" "$WORK/bad.tth" "n" -- "$TTHEX" coarsen "$WORK/box8.tth" -o "$WORK/bad.tth" --all --n 3

# graded cylinder, --all, in .vtu and .msh
"$TTHEX" generate cylinder -o "$WORK/cyl.tth" >/dev/null
"$TTHEX" info "$WORK/cyl.tth" --json "$WORK/cyl0.json" >/dev/null
"$TTHEX" coarsen "$WORK/cyl.tth" -o "$WORK/cyl_c.tth" --all --passes 2 --n 2 --json "$WORK/cyl.json" >"$WORK/cyl.txt"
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

# the default quality floor keeps what the mesh had (the worse of 0.2 and the
# input's minimum); --min-quality overrides it
"$TTHEX" quality "$WORK/joint.tth" --json "$WORK/jq0.json" >/dev/null
"$TTHEX" coarsen "$WORK/joint.tth" -o "$WORK/joint_f.tth" --all --json "$WORK/jf.json" >/dev/null
"$TTHEX" quality "$WORK/joint_f.tth" --json "$WORK/jq1.json" >/dev/null
check "joint: default floor is the input's minimum, and kept" /usr/bin/python3 -c "
import json
q0=json.load(open('$WORK/jq0.json'))['metrics']['scaled_jacobian']['min']
q1=json.load(open('$WORK/jq1.json'))['metrics']['scaled_jacobian']['min']
j=json.load(open('$WORK/jf.json'))
assert q0 < 0.2 and abs(j['quality_floor']-q0) < 1e-9 and q1 >= q0 - 1e-9 and j['merged'] > 100, (q0, q1, j['quality_floor'])"
"$TTHEX" coarsen "$WORK/joint.tth" -o "$WORK/joint_f0.tth" --all --min-quality 0.01 --json "$WORK/jf0.json" >/dev/null
check "joint: --min-quality overrides the floor" /usr/bin/python3 -c "
import json; j=json.load(open('$WORK/jf0.json')); assert j['quality_floor'] == 0.01, j['quality_floor']"

# coarsening to a goal: passes until it, and the JSON says what stopped the run
"$TTHEX" coarsen "$WORK/joint.tth" -o "$WORK/joint_g.tth" --region box:-1,0,-1,1,1,1 \
  --target-ratio 0.97 --json "$WORK/jg.json" >/dev/null
check "joint: --target-ratio reached in the region" /usr/bin/python3 -c "
import json; j=json.load(open('$WORK/jg.json')); g=j['goal']
assert j['stopped']=='goal' and g['hexes_after'] <= 0.97*g['hexes_before'] and g['hexes_after'] > 0.9*g['hexes_before'], j"
"$TTHEX" coarsen "$WORK/joint.tth" -o "$WORK/joint_g2.tth" --all --target-hexes 1 \
  --keep box:-1,-1,-1,1,0,1 --json "$WORK/jg2.json" >/dev/null
"$TTHEX" info "$WORK/joint_g2.tth" --json "$WORK/jg2i.json" >/dev/null
check "joint: an unreachable --target-hexes ends at the floor, topology ok" /usr/bin/python3 -c "
import json; j=json.load(open('$WORK/jg2.json')); i=json.load(open('$WORK/jg2i.json'))
assert j['stopped']=='quality-floor' and j['passes'] > 1 and j['merged'] > 100 and i['topology_ok'], j"
expect_exit 2 "two goals" "$WORK/bad.tth" "target" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$WORK/bad.tth" --all --target-ratio 0.5 --target-hexes 10
expect_refusal "bad keep region" "$WORK/bad.tth" "keep" -- "$TTHEX" coarsen "$WORK/plate.tth" -o "$WORK/bad.tth" --all --keep sphere:1,2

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
