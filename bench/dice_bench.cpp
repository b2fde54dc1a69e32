// Google Benchmark: the dicing stage alone, adjacency and the topology check
// on a >= 1M-tet mesh (a jittered grid of Kuhn-split cubes; no file I/O).
//   build/bench/dice_bench --benchmark_counters_tabular=true
#include "core/hex_mesh.h"
#include "core/tet_mesh.h"
#include "hexmesh/dice.h"
#include "hexmesh/generate.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

tthex::TetMesh grid_tets(int n) { return tthex::kuhn_tets(n, 0.2, 1); }

const tthex::TetMesh& tets() {
  static const tthex::TetMesh m = grid_tets(56);  // 1,053,696 tets
  return m;
}

void BM_Dice(benchmark::State& st) {
  const auto& t = tets();
  std::size_t hexes = 0;
  for (auto _ : st) {
    tthex::HexMesh h = tthex::dice(t, {.build_adjacency = false});
    hexes = h.num_cells();
    benchmark::DoNotOptimize(h);
  }
  st.counters["tets"] = static_cast<double>(t.num_tets());
  st.counters["hexes/s"] =
      benchmark::Counter(static_cast<double>(hexes),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Dice)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildAdjacency(benchmark::State& st) {
  tthex::HexMesh h = tthex::dice(tets(), {.build_adjacency = false});
  for (auto _ : st) h.build_adjacency();
  st.counters["hexes/s"] =
      benchmark::Counter(static_cast<double>(h.num_cells()),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BuildAdjacency)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CheckTopology(benchmark::State& st) {
  tthex::HexMesh h = tthex::dice(tets());
  for (auto _ : st) benchmark::DoNotOptimize(tthex::check_topology(h));
  st.counters["hexes/s"] =
      benchmark::Counter(static_cast<double>(h.num_cells()),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CheckTopology)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
