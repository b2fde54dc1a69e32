#include "core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tthex {

namespace {
thread_local ProgressSink t_sink;
}  // namespace

ProgressSink set_progress_sink(ProgressSink sink) {
  std::swap(sink, t_sink);
  return sink;
}

Progress::Progress(std::string stage, std::size_t total)
    : stage_(std::move(stage)), total_(total), sink_(t_sink) {
  const char* env = std::getenv("TTHEX_PROGRESS");
  enabled_ = sink_ || (env && std::strcmp(env, "1") == 0) ||
             (!env && ::isatty(STDERR_FILENO) == 1);
  printed_ = static_cast<bool>(sink_);  // a sink always hears the finish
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
  printed_ = true;
  if (sink_) {
    sink_(stage_, pct / 100);
    return;
  }
  std::fprintf(stderr, "\r%s: %5.1f%%", stage_.c_str(), pct);
  std::fflush(stderr);
}

void Progress::finish() {
  if (printed_ && sink_) {
    sink_(stage_, 1.0);
    printed_ = false;
  } else if (printed_) {
    std::fprintf(stderr, "\r%s: done  \n", stage_.c_str());
    printed_ = false;
  }
}

}  // namespace tthex
