#!/usr/bin/env bash
# Installs what is missing (what ./run.sh installs, and what only the tests
# need), builds every target (tests and benchmarks too), and runs every test
# (ctest); exits non-zero on any failure.
source "$(dirname "${BASH_SOURCE[0]}")/scripts_common.sh"
tthex_install_deps "${TTHEX_RUN_PACKAGES[@]}" "${TTHEX_TEST_PACKAGES[@]}"
tthex_install_web_deps chromium
tthex_build all
cd "$TTHEX_ROOT/build"
ctest --output-on-failure --timeout 1200 -j"$(nproc)" "$@"
