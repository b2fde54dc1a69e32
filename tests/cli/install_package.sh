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
# no private header is installed, and every installed header's own includes
# are installed too
if find "$tmp/prefix/include/tthex" -name '*_detail.h' | grep .; then
  echo "private headers installed"; exit 1
fi
for h in $(cd "$tmp/prefix/include/tthex" && find . -name '*.h'); do
  for inc in $(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$tmp/prefix/include/tthex/$h"); do
    [ -f "$tmp/prefix/include/tthex/$inc" ] || { echo "$h includes $inc, which is not installed"; exit 1; }
  done
done
# the Python module, when it was built: imported by Debian's python3 from
# where cmake --install put it (lib/python3.X/dist-packages, docs/python.md)
if [ -d "$TTHEX_BUILD/python/tthex" ]; then
  site=$(echo "$tmp"/prefix/lib/python3.*/dist-packages)
  test -f "$site/tthex/__init__.py"
  (cd "$tmp" && PYTHONPATH="$site" /usr/bin/python3 -c "
import sys, tthex
assert tthex.__file__.startswith(sys.argv[1]), tthex.__file__
assert tthex.generate_box(2, 1, 1).num_cells == 2" "$site")
fi
cmake -S "$TTHEX_SRC/tests/install" -B "$tmp/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" >/dev/null
"$tmp/build/consumer"
"$tmp/build/consumer_core"
echo "1 passed, 0 failed"
