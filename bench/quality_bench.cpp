// Google Benchmark: quality metrics on >= 4M hexes, one thread and all
// cores: every metric (compute_quality) and the scaled Jacobian alone.
//   build/bench/quality_bench --benchmark_counters_tabular=true
// The mesh is a jittered 160^3 grid (4,096,000 hexes), or the hex mesh in
// the file named by $TTHEX_BENCH_MESH (any format read_hex_mesh reads; file
// reading is not timed). bench/quality_vs_vtk.sh runs this next to VTK.
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/quality/report.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <thread>

namespace {

tthex::HexMesh jittered_grid(int n) {
  using namespace tthex;
  HexMesh m;
  const auto nn = static_cast<std::size_t>(n + 1);
  m.reserve(nn * nn * nn, static_cast<std::size_t>(n) * n * n);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  auto id = [n](int i, int j, int k) {
    return NodeId((k * (n + 1) + j) * (n + 1) + i);
  };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.add_node(Point(i + u(rng), j + u(rng), k + u(rng)));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        m.add_hex({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
                   id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1),
                   id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
  return m;
}

const tthex::HexMesh& mesh() {
  static const tthex::HexMesh m = [] {
    if (const char* f = std::getenv("TTHEX_BENCH_MESH"))
      return tthex::read_hex_mesh(f);
    return jittered_grid(160);
  }();
  return m;
}

unsigned threads_arg(const benchmark::State& st) {
  return static_cast<unsigned>(st.range(0));
}

void BM_AllMetrics(benchmark::State& st) {
  const auto& m = mesh();
  for (auto _ : st) {
    auto q = tthex::compute_quality(m, {.threads = threads_arg(st)});
    benchmark::DoNotOptimize(q.data());
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) *
                       static_cast<int64_t>(m.num_cells()));
  st.counters["hexes"] = static_cast<double>(m.num_cells());
}

void BM_ScaledJacobian(benchmark::State& st) {
  const auto& m = mesh();
  for (auto _ : st) {
    auto q = tthex::compute_scaled_jacobian(m, {.threads = threads_arg(st)});
    benchmark::DoNotOptimize(q.data());
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) *
                       static_cast<int64_t>(m.num_cells()));
  st.counters["hexes"] = static_cast<double>(m.num_cells());
}

void BM_Summary(benchmark::State& st) {
  const auto& m = mesh();
  const auto q = tthex::compute_quality(m, {.threads = 0});
  for (auto _ : st) {
    auto s = tthex::summarize(m, q);
    benchmark::DoNotOptimize(s.metrics.data());
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) *
                       static_cast<int64_t>(m.num_cells()));
}

void thread_args(benchmark::internal::Benchmark* b) {
  b->Arg(1);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (hw > 1) b->Arg(static_cast<int64_t>(hw));
  b->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_AllMetrics)->Apply(thread_args);
BENCHMARK(BM_ScaledJacobian)->Apply(thread_args);
BENCHMARK(BM_Summary)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
