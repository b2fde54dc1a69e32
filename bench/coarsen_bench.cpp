// Coarsening cost per attempt on diced meshes of about 30k, 1M and 4M hexes:
// 10,000 attempts at random nodes each. The cost must not grow with the mesh.
//   build/bench/coarsen_bench --benchmark_counters_tabular=true
// (--benchmark_filter=/cells:8 for the default, /cells:2 for pairs alone;
// /repair:1 with repair smoothing, the default, /repair:0 without)
#include "core/hex_mesh.h"
#include "core/tet_mesh.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/dice.h"
#include "hexmesh/generate.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>

namespace {

// A jittered n^3 grid of cubes split into 6 Kuhn tets, diced: 24 n^3 hexes.
tthex::HexMesh diced_grid(int n) {
  return tthex::dice(tthex::kuhn_tets(n, 0.2, 7));
}

void BM_CoarsenAttempts(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const int attempts = 10000;
  std::size_t merged = 0, hexes = 0, repairs = 0, repaired = 0;
  double repair_seconds = 0;
  for (auto _ : st) {
    st.PauseTiming();
    auto m = std::make_unique<tthex::HexMesh>(diced_grid(n));
    hexes = m->num_cells();
    tthex::Coarsener co(*m, {.max_cells = static_cast<int>(st.range(2)),
                             .repair_margin = st.range(3) ? 0.5 : 0.0});
    std::vector<tthex::NodeId> nodes(attempts);
    if (st.range(1) == 1) {  // random nodes anywhere
      std::mt19937 rng(11);
      std::uniform_int_distribution<std::size_t> pick(0,
                                                      m->num_node_slots() - 1);
      for (auto& v : nodes) v = tthex::NodeId(pick(rng));
    } else {  // a region: the 10,000 nodes nearest the centre, in id order
      const tthex::Point c = tthex::Point::Constant(n / 2.0);
      std::vector<std::pair<double, std::uint32_t>> d;
      for (std::size_t v = 0; v < m->num_node_slots(); ++v)
        d.emplace_back((m->point(tthex::NodeId(v)) - c).squaredNorm(),
                       static_cast<std::uint32_t>(v));
      std::nth_element(d.begin(), d.begin() + attempts, d.end());
      std::sort(d.begin(), d.begin() + attempts,
                [](auto& x, auto& y) { return x.second < y.second; });
      for (int i = 0; i < attempts; ++i) nodes[i] = tthex::NodeId(d[i].second);
    }
    st.ResumeTiming();
    merged = repairs = repaired = 0;
    repair_seconds = 0;
    for (tthex::NodeId v : nodes) {
      if (!m->is_alive(v)) continue;
      const tthex::CoarsenAttempt at = co.coarsen_at(v);
      merged += at.merged;
      repairs += static_cast<std::size_t>(at.repairs_tried);
      repaired += at.repaired;
      repair_seconds += at.repair_seconds;
    }
    st.PauseTiming();
    m.reset();
    st.ResumeTiming();
  }
  st.counters["hexes"] = static_cast<double>(hexes);
  st.counters["merged"] = static_cast<double>(merged);
  st.counters["repairs"] = static_cast<double>(repairs);
  st.counters["repaired"] = static_cast<double>(repaired);
  st.counters["repair_s"] = repair_seconds;  // wall time, part of Time
  st.counters["us/attempt"] =
      benchmark::Counter(static_cast<double>(attempts) * 1e-6,
                         benchmark::Counter::kIsIterationInvariantRate |
                             benchmark::Counter::kInvert);
}
// 24 n^3 hexes: n=11 -> 32k, n=35 -> 1.03M, n=56 -> 4.2M; second argument:
// 0 = a region of 10,000 nodes around the centre (selective coarsening, the
// thesis's use), 1 = 10,000 random nodes (every attempt in cold memory);
// third: the most cells a merge takes (2 = pairs, the thesis; 8 = 2x2x2
// blocks, then 2x2 blocks, then pairs, the default); fourth: repair
// smoothing (1, the default) or not (0).
BENCHMARK(BM_CoarsenAttempts)
    ->ArgsProduct({{11, 35, 56}, {0, 1}, {2, 8}, {0, 1}})
    ->ArgNames({"n", "random", "cells", "repair"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
