#include "core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tthex {

Progress::Progress(std::string stage, std::size_t total)
    : stage_(std::move(stage)), total_(total) {
  const char* env = std::getenv("TTHEX_PROGRESS");
  enabled_ = (env && std::strcmp(env, "1") == 0) ||
             (!env && ::isatty(STDERR_FILENO) == 1);
  last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::report(std::size_t done) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double pct =
      total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_)
             : 0.0;
  std::fprintf(stderr, "\r%s: %5.1f%%", stage_.c_str(), pct);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (printed_) {
    std::fprintf(stderr, "\r%s: done  \n", stage_.c_str());
    printed_ = false;
  }
}

}  // namespace tthex
