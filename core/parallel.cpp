#include "core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <climits>
#include <map>
#include <memory>
#include <mutex>

namespace tthex {

unsigned resolve_threads(unsigned threads) {
  if (threads != 0) return threads;
  // the CPUs this process may run on (affinity mask), not the machine's
  return static_cast<unsigned>(std::max(1, tbb::info::default_concurrency()));
}

std::size_t parallel_block_count(std::size_t n, unsigned threads,
                                 std::size_t min_block) {
  const std::size_t useful =
      std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_block));
  return std::min<std::size_t>(resolve_threads(threads), useful);
}

namespace parallel_detail {

namespace {

// One arena per slot count, made at first use and kept: a new arena costs
// a few hundred microseconds, about as much as starting the threads, and a
// sweep asks for one per colour. Never destroyed (no arena may outlive
// TBB's teardown at exit); execute() may be called from any thread.
tbb::task_arena& arena_for(int slots) {
  static std::mutex mu;
  static auto* arenas = new std::map<int, std::unique_ptr<tbb::task_arena>>;
  const std::lock_guard<std::mutex> lock(mu);
  auto& a = (*arenas)[slots];
  if (!a) a = std::make_unique<tbb::task_arena>(slots);
  return *a;
}

}  // namespace

void run_blocks(std::size_t blocks, unsigned threads,
                const std::function<void(std::size_t)>& body) {
  // An arena of `threads` slots (no more than there are blocks) honours the
  // caller's count; TBB's global pool would use every core. The blocks are
  // the caller's: grain 1 and the static partitioner only decide which
  // thread runs which block.
  const std::size_t slots = std::min<std::size_t>(
      {threads, blocks, static_cast<std::size_t>(INT_MAX)});
  arena_for(static_cast<int>(std::max<std::size_t>(1, slots))).execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t b = r.begin(); b != r.end(); ++b) body(b);
        },
        tbb::static_partitioner());
  });
}

}  // namespace parallel_detail

}  // namespace tthex
