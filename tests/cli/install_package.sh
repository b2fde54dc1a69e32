#!/usr/bin/env bash
# cmake --install the build, then configure, build and run an outside project
# against the installed package with find_package(tthex).
set -euo pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$TTHEX_BUILD" --prefix "$tmp/prefix" >/dev/null
test -f "$tmp/prefix/lib/cmake/tthex/tthexConfig.cmake"
test -f "$tmp/prefix/include/tthex/core/hex_mesh.h"
test -x "$tmp/prefix/bin/tthex"
cmake -S "$TTHEX_SRC/tests/install" -B "$tmp/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" >/dev/null
"$tmp/build/consumer"
"$tmp/build/consumer_core"
echo "1 passed, 0 failed"
