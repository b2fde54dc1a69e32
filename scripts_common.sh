# Shared by run.sh and test.sh: install what is missing (Debian 12), then
# configure and build Release into build/ (reused when present).
set -euo pipefail
TTHEX_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# What building and running tthex needs (./run.sh): the compiler and build
# tools, and the libraries tthex links (libtbb-dev for the thread pools,
# libexodusii-dev for `export x.exo`, cpp-httplib and nlohmann-json for
# `tthex view`).
TTHEX_RUN_PACKAGES=(cmake ninja-build g++ pkg-config libcgal-dev libgmp-dev libmpfr-dev
  libopenmesh-dev libtet1.5-dev libeigen3-dev libboost-dev libtbb-dev zlib1g-dev libexodusii-dev
  libcpp-httplib-dev nlohmann-json3-dev)
# What only the tests, benchmarks and fuzzers need (./test.sh adds them):
# GoogleTest and Google Benchmark, the independent software the results are
# checked against (TetGen's program, gmsh, VTK, CalculiX) with Python to
# drive it, GNU time for the memory figures, clang for the fuzzers, and the
# Python module's build (pybind11-dev, python3-dev) and tests (pytest,
# meshio).
TTHEX_TEST_PACKAGES=(libgtest-dev libgmock-dev libbenchmark-dev tetgen python3 python3-numpy
  python3-vtk9 gmsh python3-gmsh time calculix-ccx clang libclang-rt-14-dev
  clang-format-14 pybind11-dev python3-dev python3-pytest python3-meshio)

# tthex_install_deps PACKAGE...: installs those of them that are missing.
tthex_install_deps() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "installing: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

# tthex_build all|tthex: configures build/ and builds every target (tests,
# benchmarks) or only the command line. `tthex` configures without the tests
# and benchmarks (their packages may be missing) unless build/ already has
# them, so that ./run.sh after ./test.sh keeps them.
tthex_build() {
  local strict="${TTHEX_STRICT:-OFF}" what="$1" opts=()
  [ -n "${CI:-}" ] && strict=ON
  if [ "$what" = all ]; then
    opts=(-DTTHEX_BUILD_TESTS=ON -DTTHEX_BUILD_BENCH=ON)
  elif [ ! -f "$TTHEX_ROOT/build/CMakeCache.txt" ]; then
    opts=(-DTTHEX_BUILD_TESTS=OFF -DTTHEX_BUILD_BENCH=OFF)
  fi
  cmake -S "$TTHEX_ROOT" -B "$TTHEX_ROOT/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DTTHEX_STRICT="$strict" "${opts[@]}" >/dev/null
  if [ "$what" = all ]; then
    cmake --build "$TTHEX_ROOT/build" --parallel "$(nproc)"
  else
    cmake --build "$TTHEX_ROOT/build" --parallel "$(nproc)" --target tthex
  fi
}

# tthex view's page and its browser tests (test.sh; run.sh builds no page):
# node and npm (the machine's own Node 20 when present: Debian's npm package
# conflicts with it, so Debian's nodejs and npm only when node is missing),
# Debian's chromium for the tests (no browser download), view/web's npm ci.
# With packages (./test.sh: chromium) the test-only npm packages come too
# (playwright-core, devDependencies); without (./run.sh) only what building
# the page needs (three.js, esbuild).
tthex_install_web_deps() {
  local extra=("$@") omit=(--omit=dev)
  ((${#extra[@]})) && omit=()
  command -v node >/dev/null 2>&1 || extra+=(nodejs npm)
  ((${#extra[@]})) && tthex_install_deps "${extra[@]}"
  (cd "$TTHEX_ROOT/view/web" && npm ci "${omit[@]}" --no-audit --no-fund --prefer-offline >/dev/null)
}

# tthex_build_web: the page of tthex view (the view_web target: esbuild over
# view/web), when build/ has it (cpp-httplib and node were found); ./run.sh
# builds only tthex otherwise.
tthex_build_web() {
  if ninja -C "$TTHEX_ROOT/build" -t query view_web >/dev/null 2>&1; then
    cmake --build "$TTHEX_ROOT/build" --target view_web
  fi
}
