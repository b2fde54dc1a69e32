// tthex CLI -- per-stage counts and times, printed and as JSON.
#pragma once

#include "tools/cli.h"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace tthex::cli {

//! Collects "stage: seconds" and key counts; prints a table to stdout and
//! writes the same as JSON (--json).
class Summary {
 public:
  void stage(const std::string& name, double seconds, const std::string& what) {
    stages_.push_back({name, seconds, what});
    std::printf("  %-16s %9.3f s   %s\n", name.c_str(), seconds, what.c_str());
    std::fflush(stdout);
  }
  Json& json() { return json_; }
  [[nodiscard]] std::string seconds_json() const {
    Json j;
    double total = 0;
    for (const auto& s : stages_) {
      j.add(s.name, s.seconds);
      total += s.seconds;
    }
    j.add("total", total);
    return j.str(2);
  }
  //! Stages the JSON summary (with the seconds per stage) for path.
  void write_json(Outputs& out, const std::string& path) {
    json_.add_raw("seconds", seconds_json());
    out.text(path, json_.str() + "\n");
  }

 private:
  struct Stage {
    std::string name;
    double seconds;
    std::string what;
  };
  std::vector<Stage> stages_;
  Json json_;
};

}  // namespace tthex::cli
