# Shared by run.sh and test.sh: install what is missing (Debian 12), then
# configure and build Release into build/ (reused when present).
set -euo pipefail
TTHEX_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
TTHEX_PACKAGES=(cmake ninja-build g++ pkg-config libcgal-dev libgmp-dev libmpfr-dev
  libopenmesh-dev libtet1.5-dev tetgen libeigen3-dev libboost-dev libgtest-dev
  libgmock-dev libbenchmark-dev libtbb-dev zlib1g-dev libexodusii-dev python3 python3-numpy python3-vtk9 gmsh python3-gmsh
  time calculix-ccx clang libclang-rt-14-dev)

tthex_install_deps() {
  local missing=()
  for p in "${TTHEX_PACKAGES[@]}" "$@"; do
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

tthex_build() {
  local strict="${TTHEX_STRICT:-OFF}"
  [ -n "${CI:-}" ] && strict=ON
  cmake -S "$TTHEX_ROOT" -B "$TTHEX_ROOT/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DTTHEX_STRICT="$strict" >/dev/null
  cmake --build "$TTHEX_ROOT/build" --parallel "$(nproc)"
}
