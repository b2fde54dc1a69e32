// tthex -- progress reporting for long stages, and a wall-clock timer.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace tthex {

//! Where the progress of the calling thread's stages goes instead of
//! stderr: called with the stage's name and the fraction done (0-1; 1 when
//! the stage finishes), at most a few times a second. Front ends that are
//! not a terminal (the Python module) install one; it must not throw.
using ProgressSink = std::function<void(std::string_view stage, double done)>;
//! Installs the sink for the stages the calling thread starts from now on
//! (an empty one restores stderr) and returns the one it replaces. Per
//! thread, so two threads that run stages do not see each other's.
ProgressSink set_progress_sink(ProgressSink sink);

//! Prints "stage: 42%" to stderr, at most a few times a second, and only
//! when stderr is a terminal (or TTHEX_PROGRESS=1); or gives it to the
//! thread's ProgressSink when one is installed. Cheap to tick.
class Progress {
 public:
  Progress(std::string stage, std::size_t total);
  ~Progress();
  void tick(std::size_t done) {
    if (enabled_ && (done & 0xfff) == 0) report(done);
  }
  void finish();

 private:
  void report(std::size_t done);
  std::string stage_;
  std::size_t total_;
  bool enabled_;
  bool printed_ = false;
  ProgressSink sink_;  // the constructing thread's, or empty
  std::chrono::steady_clock::time_point last_;
};

class Timer {
 public:
  Timer() : t0_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace tthex
