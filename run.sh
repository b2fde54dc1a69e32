#!/usr/bin/env bash
# Installs what building and running need (not what only the tests need:
# ./test.sh adds that), builds the tthex command line alone, and meshes the
# bundled sample solid end to end (surface -> TetGen tets -> diced hexes ->
# smoothed), printing the summary.
source "$(dirname "${BASH_SOURCE[0]}")/scripts_common.sh"
tthex_install_deps "${TTHEX_RUN_PACKAGES[@]}"
tthex_build tthex >/dev/null
# the page of `tthex view` when the machine has Node (installing Debian's
# npm, hundreds of packages, is left to ./test.sh: the first mesh needs none)
if command -v node >/dev/null 2>&1; then
  tthex_install_web_deps
  tthex_build_web >/dev/null
else
  echo "(no node on this machine: tthex view's page is built by ./test.sh)"
fi
mkdir -p "$TTHEX_ROOT/out"
"$TTHEX_ROOT/build/tthex" mesh "$TTHEX_ROOT/data/joint.off" -o "$TTHEX_ROOT/out/joint.vtu" \
  --tets "$TTHEX_ROOT/out/joint_tets.vtu" --json "$TTHEX_ROOT/out/joint.json" "$@"
echo "wrote out/joint.vtu (open it in ParaView), out/joint_tets.vtu and out/joint.json"
