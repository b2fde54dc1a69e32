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
expect_refusal() { _refusal "" "$@"; }
# expect_exit CODE NAME OUTFILE PATTERN -- CMD...: the same with exit status
# CODE (1 runtime failure, 2 usage error; docs/cli.md).
expect_exit() { local code="$1"; shift; _refusal "$code" "$@"; }
_refusal() {
  local code="$1" name="$2" out="$3" pat="$4"; shift 5
  local err="$WORK/err.txt" rc=0
  "$@" >/dev/null 2>"$err" || rc=$?
  local lines; lines=$(grep -c . "$err" || true)
  if [ "$rc" -eq 0 ]; then bad "$name: exit 0"; return; fi
  if [ -n "$code" ] && [ "$rc" -ne "$code" ]; then
    bad "$name: exit $rc, expected $code: $(head -c 400 "$err")"; return; fi
  if [ "$rc" -ge 128 ]; then bad "$name: crashed (rc=$rc)"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines: $(head -c 400 "$err")"; return; fi
  if ! grep -qiE -e "$pat" "$err"; then bad "$name: message '$(cat "$err")' lacks /$pat/"; return; fi
  if [ -n "$out" ] && [ -e "$out" ]; then bad "$name: output $out left behind"; return; fi
  if [ -n "$out" ] && ls "$(dirname "$out")" | grep -q '\.tmp-'; then bad "$name: temporary left"; return; fi
  ok "$name: $(cat "$err")"
}
finish() { echo "$PASS passed, $FAIL failed"; [ "$FAIL" -eq 0 ]; exit $?; }
# json_get FILE KEY: a top-level number or string from our --json output
json_get() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
# fresh: a new empty folder (for runs that must leave it empty)
fresh() { local d; d=$(mktemp -d "$WORK/o.XXXXXX"); echo "$d"; }
# empty DIR: nothing written into it, temporaries included
empty() { [ -z "$(ls -A "$1")" ] || { echo "     left behind in $1: $(ls -A "$1" | tr '\n' ' ')"; false; }; }
