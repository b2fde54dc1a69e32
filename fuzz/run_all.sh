#!/usr/bin/env bash
# Builds the libFuzzer targets in build-fuzz/ (clang, ASan+UBSan on the whole
# library) and runs each on its seed corpus for a bounded time.
# Usage: fuzz/run_all.sh [SECONDS_PER_TARGET=20]. Exit status non-zero when a
# target finds a crash, leak, timeout or sanitizer report.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
secs=${1:-20}
build=$src/build-fuzz
mkdir -p "$build"
if ! command -v clang++ > /dev/null; then
  echo "fuzz/run_all.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2
  exit 1
fi
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DTTHEX_BUILD_FUZZ=ON \
  -DTTHEX_SANITIZE=ON -DTTHEX_BUILD_TESTS=OFF -DTTHEX_BUILD_TOOLS=OFF \
  -DTTHEX_BUILD_BENCH=OFF > "$build/cmake.log" 2>&1 || { cat "$build/cmake.log" >&2; exit 1; }
targets=(inp unv cdb ans medit vtk tetgen msh)
ninja -C "$build" -j"${JOBS:-2}" "${targets[@]/#/fuzz_}"
status=0
out=$build/fuzz-results
mkdir -p "$out"
for t in "${targets[@]}"; do
  work=$out/$t
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp "$src/fuzz/corpus/$t/"* "$work/corpus/" 2> /dev/null || true
  set +e
  # a fixed seed: CI explores the same inputs as the runs made here before
  (cd "$work" && "$build/fuzz/fuzz_$t" -seed="${FUZZ_SEED:-1}" -max_total_time="$secs" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" corpus > log.txt 2>&1)
  rc=$?
  set -e
  execs=$(grep -m1 'stat::number_of_executed_units' "$work/log.txt" | awk '{print $2}')
  if [ "$rc" -ne 0 ]; then
    status=1
    echo "fuzz_$t: FAILED (rc $rc) after ${execs:-?} executions; see $work/log.txt and $work/artifacts/"
  else
    echo "fuzz_$t: ${execs:-?} executions in ${secs}s, no findings"
  fi
done
exit $status
