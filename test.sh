#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest); exits
# non-zero on any failure.
source "$(dirname "${BASH_SOURCE[0]}")/scripts_common.sh"
tthex_install_deps
tthex_build
cd "$TTHEX_ROOT/build"
ctest --output-on-failure --timeout 1200 -j"$(nproc)" "$@"
