// The one rule for parallel loops: contiguous blocks of an index range, run
// on a TBB arena of the options' thread count.
#pragma once

#include <cstddef>
#include <functional>
#include <type_traits>

namespace tthex {

//! The worker count for an options struct's `threads`: 0 means every
//! hardware thread available to the process, any other value is taken as
//! given (1 runs serially on the calling thread).
unsigned resolve_threads(unsigned threads);

//! How many blocks parallel_blocks() cuts [0, n) into: one per worker, but
//! none shorter than `min_block` items, and at least one.
std::size_t parallel_block_count(std::size_t n, unsigned threads,
                                 std::size_t min_block);

namespace parallel_detail {
//! Runs body(b) for every b in [0, blocks) on at most `threads` threads.
void run_blocks(std::size_t blocks, unsigned threads,
                const std::function<void(std::size_t)>& body);
}  // namespace parallel_detail

//! Runs f(lo, hi), or f(block, lo, hi), once for each of the
//! parallel_block_count(n, threads, min_block) contiguous blocks of [0, n)
//! (block b is [n*b/B, n*(b+1)/B)); block < resolve_threads(threads), so
//! per-worker state indexed by it needs resolve_threads(threads) entries.
//! The blocks are a function of (n, threads, min_block) alone, never of
//! the scheduler; f must give results that do not depend on them either
//! (per-item writes, min/max, integer counts): a floating-point sum over
//! blocks would change with the thread count. An exception thrown by f
//! reaches the caller (the other blocks may or may not have run).
template <class F>
void parallel_blocks(std::size_t n, unsigned threads, std::size_t min_block,
                     F&& f) {
  const std::size_t nb = parallel_block_count(n, threads, min_block);
  auto block = [&](std::size_t b) {
    const std::size_t lo = n * b / nb, hi = n * (b + 1) / nb;
    if constexpr (std::is_invocable_v<F&, std::size_t, std::size_t,
                                      std::size_t>)
      f(b, lo, hi);
    else
      f(lo, hi);
  };
  if (nb <= 1) {
    block(0);
    return;
  }
  parallel_detail::run_blocks(nb, resolve_threads(threads), block);
}

}  // namespace tthex
