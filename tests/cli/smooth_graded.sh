#!/usr/bin/env bash
# Graded meshes end to end (issues 13 and 16): a coarsened diced solid
# smoothed with `tthex smooth` keeps every corner det J positive as
# `tthex quality` counts it, the smoother's summary says what the quality
# report says, and staggered edges are refused in one line.
source "$(dirname "$0")/lib.sh"
py() { /usr/bin/python3 - "$@"; }
"$TTHEX" mesh "$DATA/cross.off" -o "$WORK/raw.tth" --max-volume 0.0005 --no-smooth >"$WORK/mesh.log" 2>&1 \
  || bad "mesh cross: $(tail -1 "$WORK/mesh.log")"
"$TTHEX" coarsen "$WORK/raw.tth" -o "$WORK/graded.tth" --all >"$WORK/coarsen.log" 2>&1 \
  || bad "coarsen --all: $(tail -1 "$WORK/coarsen.log")"
"$TTHEX" quality "$WORK/graded.tth" --json "$WORK/q0.json" >/dev/null 2>&1 || bad "quality graded"
"$TTHEX" info "$WORK/graded.tth" --json "$WORK/info.json" >/dev/null 2>&1 || bad "info graded"
check "coarsened cross: graded (transition elements), no DP <= 0" py "$WORK/info.json" "$WORK/q0.json" <<'PY'
import json, sys
info, q = (json.load(open(f)) for f in sys.argv[1:3])
sys.exit(0 if info['transition'] > 200 and q['dp_nonpositive'] == 0 and q['inverted'] == 0 else 1)
PY
for m in iso thesis opt; do
  joint=(); [ $m = opt ] && joint=(--joint 0)  # the joint polish is opt's step
  if ! "$TTHEX" smooth "$WORK/graded.tth" -o "$WORK/s_$m.tth" --method $m --iterations 5 "${joint[@]}" \
       --json "$WORK/s_$m.json" >"$WORK/s_$m.log" 2>&1; then
    bad "smooth graded $m: $(tail -1 "$WORK/s_$m.log")"; continue
  fi
  "$TTHEX" quality "$WORK/s_$m.tth" --json "$WORK/q_$m.json" >/dev/null 2>&1 || bad "quality s_$m"
  check "smooth graded $m: no corner det J <= 0 (quality report: DP <= 0 0, detj_corner_min > 0, inverted 0)" \
    py "$WORK/q_$m.json" <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))
sys.exit(0 if q['dp_nonpositive'] == 0 and q['inverted'] == 0 and q['metrics']['detj_corner_min']['min'] > 0 else 1)
PY
  check "smooth graded $m: its summary counts what the quality report counts" \
    py "$WORK/s_$m.json" "$WORK/q0.json" "$WORK/q_$m.json" <<'PY'
import json, sys
s, q0, q1 = (json.load(open(f)) for f in sys.argv[1:4])
ok = all(s[w]['inverted'] == q['inverted'] and s[w]['dp_nonpositive'] == q['dp_nonpositive']
         and s[w]['elements'] == q['elements']
         and s[w]['scaled_jacobian_min'] == q['metrics']['scaled_jacobian']['min']
         for w, q in (('before', q0), ('after', q1)))
sys.exit(0 if ok else 1)
PY
done
check "smooth graded opt: the worst scaled Jacobian not lowered" py "$WORK/s_opt.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s['after']['scaled_jacobian_min'] >= s['before']['scaled_jacobian_min'] else 1)
PY
stag="$TTHEX_SRC/tests/data/staggered_edges.tth"
"$TTHEX" info "$stag" --json "$WORK/stag.json" >/dev/null 2>&1 || bad "info staggered_edges.tth"
check "staggered_edges.tth: conforming (topology ok)" [ "$(json_get "$WORK/stag.json" topology_ok)" = True ]
for m in opt iso thesis; do
  expect_refusal "smooth $m: staggered edges" "$WORK/stag_$m.tth" "hanging node 2 depends on itself.*staggered" \
    -- "$TTHEX" smooth "$stag" -o "$WORK/stag_$m.tth" --method $m
done
expect_refusal "export: staggered edges" "$WORK/stag.inp" "hanging node 2 depends on itself.*staggered" \
  -- "$TTHEX" export "$stag" -o "$WORK/stag.inp"
finish
