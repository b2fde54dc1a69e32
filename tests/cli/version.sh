#!/usr/bin/env bash
# tthex --version and --help name the version of CMakeLists.txt's
# project(VERSION), and --version ends with a newline.
source "$(dirname "$0")/lib.sh"
want=$(sed -n 's/^project(tthex VERSION \([0-9][0-9.]*\) .*/\1/p' "$TTHEX_SRC/CMakeLists.txt")
check "CMakeLists.txt has a project VERSION" [ -n "$want" ]
"$TTHEX" --version > "$WORK/version.txt"
check "--version prints 'tthex $want'" [ "$(cat "$WORK/version.txt")" = "tthex $want" ]
check "--version ends with a newline" [ "$(tail -c 1 "$WORK/version.txt" | od -An -tx1 | tr -d ' ')" = 0a ]
"$TTHEX" --help > "$WORK/help.txt"
check "--help's first line names the version" [ "$(head -n 1 "$WORK/help.txt")" = "tthex $want -- graded all-hexahedral meshes from solids" ]
finish
