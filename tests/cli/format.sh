#!/usr/bin/env bash
# Every C++ source follows the tree's .clang-format (clang-format 14, the
# one Debian 12 ships): a file that does not is named with its first
# differing line. Fix with: clang-format-14 -i FILE.
source "$(dirname "$0")/lib.sh"
CF=$(command -v clang-format-14 || command -v clang-format || true)
check "clang-format is installed (clang-format-14 in the test packages)" [ -n "$CF" ]
check "the tree has a .clang-format" [ -f "$TTHEX_SRC/.clang-format" ]
if [ -n "$CF" ]; then
  n=0; off=()
  while IFS= read -r -d '' f; do
    n=$((n+1))
    "$CF" --style=file --dry-run --Werror "$f" >/dev/null 2>"$WORK/cf.txt" || off+=("${f#"$TTHEX_SRC"/}: $(grep -m1 -o 'warning:.*' "$WORK/cf.txt" || head -n1 "$WORK/cf.txt")")
  done < <(find "$TTHEX_SRC"/{core,surface,tetmesh,hexmesh,tools,view,tests,bench,fuzz} \
             -path "$TTHEX_SRC/view/web" -prune -o \( -name '*.cpp' -o -name '*.h' \) -print0 2>/dev/null)
  check "sources found ($n)" [ "$n" -gt 100 ]
  for o in "${off[@]}"; do bad "not formatted: $o"; done
  [ ${#off[@]} -eq 0 ] && ok "all $n sources formatted"
  # the check must see a misformatted file
  printf 'int  f( ){return 1;}\n' > "$WORK/bad.cpp"
  cp "$TTHEX_SRC/.clang-format" "$WORK/.clang-format"
  check "a misformatted file is caught" bash -c "! '$CF' --style=file --dry-run --Werror '$WORK/bad.cpp' 2>/dev/null"
fi
finish
