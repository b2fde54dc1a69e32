// Google Benchmark: the dicing stage alone, adjacency and the topology check
// on a >= 1M-tet mesh (a jittered grid of Kuhn-split cubes; no file I/O).
//   build/bench/dice_bench --benchmark_counters_tabular=true
#include "core/hex_mesh.h"
#include "core/tet_mesh.h"
#include "hexmesh/dice.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

tthex::TetMesh grid_tets(int n) {
  using namespace tthex;
  TetMesh m;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  auto id = [n](int i, int j, int k) {
    return NodeId((k * (n + 1) + j) * (n + 1) + i);
  };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        Point p(i, j, k);
        if (i > 0 && i < n && j > 0 && j < n && k > 0 && k < n)
          p += Point(u(rng), u(rng), u(rng));
        m.add_node(p);
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                           {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          int x[3] = {i, j, k};
          TetCorners t;
          t[0] = id(x[0], x[1], x[2]);
          for (int s = 0; s < 3; ++s) {
            ++x[p[s]];
            t[s + 1] = id(x[0], x[1], x[2]);
          }
          if (tet_volume(m.point(t[0]), m.point(t[1]), m.point(t[2]),
                         m.point(t[3])) < 0)
            std::swap(t[2], t[3]);
          m.add_tet(t);
        }
  return m;
}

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
  st.counters["hexes/s"] = benchmark::Counter(
      static_cast<double>(hexes), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Dice)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildAdjacency(benchmark::State& st) {
  tthex::HexMesh h = tthex::dice(tets(), {.build_adjacency = false});
  for (auto _ : st) h.build_adjacency();
  st.counters["hexes/s"] = benchmark::Counter(
      static_cast<double>(h.num_cells()),
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BuildAdjacency)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CheckTopology(benchmark::State& st) {
  tthex::HexMesh h = tthex::dice(tets());
  for (auto _ : st) benchmark::DoNotOptimize(tthex::check_topology(h));
  st.counters["hexes/s"] = benchmark::Counter(
      static_cast<double>(h.num_cells()),
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CheckTopology)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
