#!/usr/bin/env bash
# End to end: small samples -> tets -> hexes -> `tthex smooth` with every
# method: no inverted hex, volume unchanged, the file reads back, bad
# arguments refused.
source "$(dirname "$0")/lib.sh"
jq_after() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]][sys.argv[3]])" "$@"; }
for f in "$DATA"/cube.off "$DATA"/cross.off "$DATA"/joint.off "$DATA"/part1.stl; do
  n=$(basename "$f"); n=${n%.*}
  if ! "$TTHEX" mesh "$f" -o "$WORK/$n.tth" --keep-surface --no-smooth >"$WORK/$n.log" 2>&1; then
    bad "mesh $n: $(tail -1 "$WORK/$n.log")"; continue
  fi
  for m in iso skew ar thesis opt cond; do
    it=5; [ "$n" = joint ] && it=2
    if ! "$TTHEX" smooth "$WORK/$n.tth" -o "$WORK/${n}_$m.vtu" --method $m --iterations $it \
         --json "$WORK/$n.$m.json" >"$WORK/$n.$m.log" 2>&1; then
      bad "smooth $n $m: $(tail -1 "$WORK/$n.$m.log")"; continue
    fi
    check "smooth $n $m: no inverted hex" [ "$(jq_after "$WORK/$n.$m.json" after inverted)" -eq 0 ]
    check "smooth $n $m: volume unchanged" /usr/bin/python3 -c "
import json,sys; r=json.load(open('$WORK/$n.$m.json'))['volume_change_rel']; sys.exit(0 if abs(r) < 1e-12 else 1)"
    check "smooth $n $m: prints before/after" grep -q "after   scaled Jacobian min" "$WORK/$n.$m.log"
  done
  check "smooth $n opt: mean scaled Jacobian improves" /usr/bin/python3 -c "
import json,sys; j=json.load(open('$WORK/$n.opt.json'))
sys.exit(0 if j['after']['scaled_jacobian_mean'] > j['before']['scaled_jacobian_mean'] else 1)"
  "$TTHEX" info "$WORK/${n}_opt.vtu" --json "$WORK/$n.info.json" >/dev/null
  check "info ${n}_opt.vtu: topology ok" [ "$(json_get "$WORK/$n.info.json" topology_ok)" = True ]
done
# `tthex mesh` smooths with opt by default: the issue-5 floor on the joint's
# own triangles (--keep-surface; the samples above are kept too, for speed)
"$TTHEX" mesh "$DATA/joint.off" -o "$WORK/jd.tth" --keep-surface --json "$WORK/jd.json" >"$WORK/jd.log" 2>&1 || bad "mesh joint (default smoothing): $(tail -1 "$WORK/jd.log")"
check "mesh joint: smoothed by default with opt" [ "$(json_get "$WORK/jd.json" smooth_method)" = opt ]
check "mesh joint: smoothed min scaled Jacobian >= 0.2, raw < 0.2, none inverted" /usr/bin/python3 -c "
import json,sys; j=json.load(open('$WORK/jd.json'))
q=j['quality']; ok=q['scaled_jacobian_min']>=0.2 and j['smooth_min_scaled_jacobian_before']<0.2 and j['inverted']==0 and abs(j['smooth_volume_change_rel'])<1e-12
sys.exit(0 if ok else 1)"
expect_refusal "no-smooth with smooth" "$WORK/x.tth" "no-smooth" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --no-smooth --smooth opt
expect_refusal "negative polish" "$WORK/x.tth" "polish" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --polish -1
expect_refusal "non-numeric polish" "$WORK/x.tth" "polish" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --polish abc
expect_refusal "negative joint polish budget" "$WORK/x.tth" "joint" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --joint -1
expect_refusal "non-numeric joint polish budget" "$WORK/x.tth" "joint" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --joint many
expect_refusal "joint target above 1" "$WORK/x.tth" "joint-target" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --joint-target 1.5
expect_refusal "joint target NaN" "$WORK/x.tth" "joint-target" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --joint-target nan
expect_exit 2 "mesh: unknown centroid placement" "$WORK/x.tth" "centroid: expected volume or shape, got 'incentre'" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --centroid incentre
expect_refusal "no-smooth with iterations" "$WORK/x.tth" "no-smooth" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --no-smooth --iterations 3
expect_exit 2 "mesh: max dihedral below a regular tet's" "$WORK/x.tth" "max-dihedral: must be 0 or in \(70.6, 180\), got '60'" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --max-dihedral 60
expect_exit 2 "mesh: max dihedral 180" "$WORK/x.tth" "max-dihedral: .*got '180'" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --max-dihedral 180
expect_refusal "mesh: non-numeric max dihedral" "$WORK/x.tth" "max-dihedral" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --max-dihedral wide
expect_refusal "unknown method" "$WORK/x.tth" "method" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --method laplace
expect_refusal "weight out of range" "$WORK/x.tth" "weight" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --weight 2
expect_refusal "missing input" "$WORK/x.tth" "." -- "$TTHEX" smooth "$WORK/none.tth" -o "$WORK/x.tth"
# --slide-curved: the boundary moves, so it is measured; without it (the
# default) the input triangles are kept and there is no fidelity stage
"$TTHEX" mesh "$DATA/part1.stl" -o "$WORK/ps.tth" --slide-curved 20 --json "$WORK/ps.json" >"$WORK/ps.log" 2>&1 || bad "mesh part1 --slide-curved 20: $(tail -1 "$WORK/ps.log")"
check "mesh part1 --slide-curved 20: curved nodes slid, boundary within 1e-3 diagonal, every feature kept, volume within 0.01 %, min >= 0.2, none inverted" /usr/bin/python3 -c "
import json,sys; j=json.load(open('$WORK/ps.json'))
ok=j['smooth_curved_nodes']>1000 and 0<j['hausdorff_rel']<=1e-3 and j['feature_edges_kept']==j['feature_edges'] and abs(j['volume_change_pct'])<0.01 and j['quality']['scaled_jacobian_min']>=0.2 and j['inverted']==0
sys.exit(0 if ok else 1)"
"$TTHEX" mesh "$DATA/part1.stl" -o "$WORK/pk.tth" --json "$WORK/pk.json" >"$WORK/pk.log" 2>&1 || bad "mesh part1: $(tail -1 "$WORK/pk.log")"
check "mesh part1 (default): no curved node slid, no fidelity stage, volume unchanged; the slid mesh's mean is higher" /usr/bin/python3 -c "
import json,sys; k=json.load(open('$WORK/pk.json')); d=json.load(open('$WORK/ps.json'))
ok=k['smooth_curved_nodes']==0 and 'hausdorff' not in k and abs(k['smooth_volume_change_rel'])<1e-12 and d['quality']['scaled_jacobian_mean']>k['quality']['scaled_jacobian_mean']
sys.exit(0 if ok else 1)"
"$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/cs.tth" --slide-curved 20 --json "$WORK/cs.json" >/dev/null 2>&1 || bad "smooth cube --slide-curved"
check "smooth cube --slide-curved: a cube has no curved node" [ "$(json_get "$WORK/cs.json" surface_nodes)$(json_get "$WORK/cs.json" curve_nodes)" = 00 ]
expect_exit 2 "smooth: --slide-curved with --no-slide" "$WORK/x.tth" "no-slide" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --no-slide --slide-curved 10
expect_exit 2 "smooth: --slide-curved 90" "$WORK/x.tth" "slide-curved" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --slide-curved 90
expect_exit 2 "smooth: --slide-curved -1" "$WORK/x.tth" "slide-curved" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --slide-curved -1
expect_exit 2 "mesh: --keep-surface with --slide-curved" "$WORK/x.tth" "keep-surface" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --keep-surface --slide-curved 10
expect_exit 2 "mesh: --no-smooth with --slide-curved" "$WORK/x.tth" "no-smooth" -- "$TTHEX" mesh "$DATA/cube.off" -o "$WORK/x.tth" --no-smooth --slide-curved 10
finish
