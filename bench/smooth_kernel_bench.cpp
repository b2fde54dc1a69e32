// Google Benchmark: the arithmetic a smoothing node visit cannot avoid, per
// call on one core. A visit of a node with h hexes evaluates the objective
// with its gradient (4 corner scaled Jacobians per hex), at least one trial
// point (4 more, each with its exp, and a log per hex) and the moved hexes'
// validity (hex_valid_reported). docs/performance.md turns these figures
// into a lower bound on the cost of a visit.
//   build/bench/smooth_kernel_bench --benchmark_min_time=0.5
#include "core/hex_jacobian.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/smooth/smooth_detail.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using tthex::HexPoints;
using tthex::Mat3;

constexpr std::size_t kPool = 4096;  // fits in L2: the kernels, not memory

// Unit cubes with every corner moved by up to 0.2 in each coordinate: valid
// hexes of the quality a diced mesh has.
std::vector<HexPoints> jittered_hexes() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<HexPoints> out(kPool);
  for (HexPoints& x : out)
    for (int a = 0; a < 8; ++a)
      x[a] = tthex::Point((a == 1 || a == 2 || a == 5 || a == 6) + u(rng),
                          (a == 2 || a == 3 || a == 6 || a == 7) + u(rng),
                          (a >= 4) + u(rng));
  return out;
}

std::vector<Mat3> corner_matrices() {
  std::vector<Mat3> out;
  for (const HexPoints& x : jittered_hexes())
    out.push_back(tthex::smooth_detail::corner_matrix(x, 0));
  return out;
}

void BM_SjCornerValue(benchmark::State& st) {
  const auto a = corner_matrices();
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        tthex::smooth_detail::sj_corner(a[i++ % kPool], nullptr));
  }
}
BENCHMARK(BM_SjCornerValue);

void BM_SjCornerGradient(benchmark::State& st) {
  const auto a = corner_matrices();
  Mat3 g;
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        tthex::smooth_detail::sj_corner(a[i++ % kPool], &g));
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_SjCornerGradient);

// the soft-min's weight of a corner, exp(-beta sj) with beta = 60
void BM_ExpWeight(benchmark::State& st) {
  const auto a = corner_matrices();
  std::size_t i = 0;
  for (auto _ : st)
    benchmark::DoNotOptimize(std::exp(-60 * a[i++ % kPool](0, 0)));
}
BENCHMARK(BM_ExpWeight);

// the soft-min itself, one log per hex
void BM_LogSum(benchmark::State& st) {
  const auto a = corner_matrices();
  std::size_t i = 0;
  for (auto _ : st)
    benchmark::DoNotOptimize(std::log(2 + a[i++ % kPool](0, 0)));
}
BENCHMARK(BM_LogSum);

// the check of a moved hex: det J at the centroid, the Gauss points and the
// corners, as the quality report computes it
void BM_HexValidReported(benchmark::State& st) {
  const auto x = jittered_hexes();
  std::size_t i = 0;
  for (auto _ : st)
    benchmark::DoNotOptimize(tthex::hex_valid_reported(x[i++ % kPool]));
}
BENCHMARK(BM_HexValidReported);

// its first half: det J at the centroid and the 8 Gauss points
void BM_HexMinDetjReported(benchmark::State& st) {
  const auto x = jittered_hexes();
  std::size_t i = 0;
  for (auto _ : st)
    benchmark::DoNotOptimize(tthex::hex_min_detj_reported(x[i++ % kPool]));
}
BENCHMARK(BM_HexMinDetjReported);

}  // namespace

BENCHMARK_MAIN();
