// tthex -- progress reporting for long stages, and a wall-clock timer.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace tthex {

//! Prints "stage: 42%" to stderr, at most a few times a second, and only
//! when stderr is a terminal (or TTHEX_PROGRESS=1). Cheap to tick.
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
