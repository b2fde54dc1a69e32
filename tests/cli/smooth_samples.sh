#!/usr/bin/env bash
# End to end: small samples -> tets -> hexes -> `tthex smooth` with every
# method: no inverted hex, volume unchanged, the file reads back, bad
# arguments refused.
source "$(dirname "$0")/lib.sh"
jq_after() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]][sys.argv[3]])" "$@"; }
for f in "$DATA"/cube.off "$DATA"/cross.off "$DATA"/joint.off "$DATA"/part1.stl; do
  n=$(basename "$f"); n=${n%.*}
  if ! "$TTHEX" mesh "$f" -o "$WORK/$n.tth" >"$WORK/$n.log" 2>&1; then
    bad "mesh $n: $(tail -1 "$WORK/$n.log")"; continue
  fi
  for m in iso skew ar thesis opt; do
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
expect_refusal "unknown method" "$WORK/x.tth" "method" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --method laplace
expect_refusal "weight out of range" "$WORK/x.tth" "weight" -- "$TTHEX" smooth "$WORK/cube.tth" -o "$WORK/x.tth" --weight 2
expect_refusal "missing input" "$WORK/x.tth" "." -- "$TTHEX" smooth "$WORK/none.tth" -o "$WORK/x.tth"
finish
