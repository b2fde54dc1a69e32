#include "core/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

using namespace tthex;

TEST(Parallel, ZeroThreadsMeansEveryHardwareThread) {
  EXPECT_GE(resolve_threads(0), 1u);
  EXPECT_EQ(resolve_threads(1), 1u);
  EXPECT_EQ(resolve_threads(3), 3u);
}

TEST(Parallel, BlockCountFollowsThreadsAndMinimumBlock) {
  EXPECT_EQ(parallel_block_count(0, 4, 1), 1u);
  EXPECT_EQ(parallel_block_count(3, 4, 1), 3u);
  EXPECT_EQ(parallel_block_count(100, 4, 1), 4u);
  EXPECT_EQ(parallel_block_count(100, 4, 30), 3u);
  EXPECT_EQ(parallel_block_count(100, 4, 1000), 1u);
  EXPECT_EQ(parallel_block_count(100, 1, 1), 1u);
  EXPECT_EQ(parallel_block_count(100, 4, 0), 4u);  // 0 read as 1
}

// Every index is visited exactly once, in the blocks the header promises
// ([n*b/B, n*(b+1)/B)), for thread counts below, at and above the cores.
TEST(Parallel, BlocksCoverTheRangeOnceAsDocumented) {
  for (std::size_t n : {0u, 1u, 7u, 1000u, 100003u})
    for (unsigned t : {0u, 1u, 2u, 3u, 8u, 64u})
      for (std::size_t min_block : {1u, 512u}) {
        const std::size_t nb = parallel_block_count(n, t, min_block);
        std::vector<std::atomic<int>> hits(n);
        std::vector<std::pair<std::size_t, std::size_t>> got(nb, {~0u, ~0u});
        std::atomic<std::size_t> calls{0};
        parallel_blocks(n, t, min_block,
                        [&](std::size_t b, std::size_t lo, std::size_t hi) {
                          ASSERT_LT(b, nb);
                          ASSERT_LT(b, resolve_threads(t));
                          got[b] = {lo, hi};
                          for (std::size_t i = lo; i < hi; ++i) ++hits[i];
                          ++calls;
                        });
        EXPECT_EQ(calls, nb) << n << " " << t;
        for (std::size_t b = 0; b < nb; ++b)
          EXPECT_EQ(got[b], std::make_pair(n * b / nb, n * (b + 1) / nb))
              << n << " " << t << " block " << b;
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(hits[i], 1) << n << " " << t << " index " << i;
      }
}

TEST(Parallel, TwoArgumentBodyGetsTheSameBlocks) {
  std::mutex mu;
  std::vector<std::pair<std::size_t, std::size_t>> got;
  parallel_blocks(10, 3, 1, [&](std::size_t lo, std::size_t hi) {
    const std::lock_guard<std::mutex> l(mu);
    got.emplace_back(lo, hi);
  });
  std::sort(got.begin(), got.end());
  const std::vector<std::pair<std::size_t, std::size_t>> want = {
      {0, 3}, {3, 6}, {6, 10}};
  EXPECT_EQ(got, want);
}

TEST(Parallel, OneThreadRunsOnTheCallingThread) {
  const auto self = std::this_thread::get_id();
  bool same = false;
  parallel_blocks(1000, 1, 1, [&](std::size_t lo, std::size_t hi) {
    same = std::this_thread::get_id() == self && lo == 0 && hi == 1000;
  });
  EXPECT_TRUE(same);
}

// The arena holds the count even when there are more blocks than threads
// (parallel_blocks() itself never makes more blocks than threads).
TEST(Parallel, NeverMoreConcurrentBlocksThanThreads) {
  for (unsigned t : {1u, 2u}) {
    std::atomic<int> live{0}, peak{0};
    parallel_detail::run_blocks(32, t, [&](std::size_t) {
      const int now = ++live;
      int p = peak;
      while (now > p && !peak.compare_exchange_weak(p, now)) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      --live;
    });
    EXPECT_LE(peak, static_cast<int>(t));
    EXPECT_GE(peak, 1);
  }
}

TEST(Parallel, ExceptionReachesTheCaller) {
  for (unsigned t : {1u, 2u, 4u})
    EXPECT_THROW(parallel_blocks(100, t, 1,
                                 [&](std::size_t lo, std::size_t) {
                                   if (lo == 0) throw std::runtime_error("x");
                                 }),
                 std::runtime_error)
        << t;
}
