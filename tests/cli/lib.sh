# Helpers for the CLI tests (sourced). Counts checks and prints
# "N passed, M failed" at the end; exits non-zero on any failure.
set -uo pipefail
PASS=0; FAIL=0
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT
DATA="$TTHEX_SRC/data"
ok() { PASS=$((PASS+1)); echo "ok   $*"; }
bad() { FAIL=$((FAIL+1)); echo "FAIL $*"; }
check() { local what="$1"; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }
# expect_refusal NAME OUTFILE PATTERN -- CMD...: non-zero exit, one stderr line
# matching PATTERN, OUTFILE absent, no temporary left in its folder.
expect_refusal() {
  local name="$1" out="$2" pat="$3"; shift 4
  local err="$WORK/err.txt" rc=0
  "$@" >/dev/null 2>"$err" || rc=$?
  local lines; lines=$(grep -c . "$err" || true)
  if [ "$rc" -eq 0 ]; then bad "$name: exit 0"; return; fi
  if [ "$rc" -ge 128 ]; then bad "$name: crashed (rc=$rc)"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines: $(head -c 400 "$err")"; return; fi
  if ! grep -qiE "$pat" "$err"; then bad "$name: message '$(cat "$err")' lacks /$pat/"; return; fi
  if [ -n "$out" ] && [ -e "$out" ]; then bad "$name: output $out left behind"; return; fi
  if [ -n "$out" ] && ls "$(dirname "$out")" | grep -q '\.tmp-'; then bad "$name: temporary left"; return; fi
  ok "$name: $(cat "$err")"
}
finish() { echo "$PASS passed, $FAIL failed"; [ "$FAIL" -eq 0 ]; exit $?; }
# json_get FILE KEY: a top-level number or string from our --json output
json_get() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
