// core/progress.h's sink: what the Python module's progress callback rests
// on (python/module.cpp).
#include "core/progress.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace tthex {
namespace {

using Calls = std::vector<std::pair<std::string, double>>;

ProgressSink recorder(Calls& calls) {
  return [&calls](std::string_view stage, double done) {
    calls.emplace_back(std::string(stage), done);
  };
}

TEST(Progress, SinkHearsTheFinishEvenOfAShortStage) {
  Calls calls;
  const ProgressSink before = set_progress_sink(recorder(calls));
  {
    Progress p("short", 10);
    for (std::size_t i = 0; i < 10; ++i) p.tick(i);
  }  // the destructor finishes
  set_progress_sink(before);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], std::make_pair(std::string("short"), 1.0));
}

TEST(Progress, FinishIsReportedOnceAndTheSinkIsPerThread) {
  Calls mine, other;
  const ProgressSink before = set_progress_sink(recorder(mine));
  std::thread t([&other] {
    set_progress_sink(recorder(other));
    Progress p("other thread", 1);
    p.finish();
  });
  t.join();
  {
    Progress p("this thread", 1);
    p.finish();
    p.finish();
  }
  // an empty sink restores stderr: nothing more reaches the recorder
  EXPECT_TRUE(static_cast<bool>(set_progress_sink(before)));
  { Progress p("after", 1); }
  ASSERT_EQ(mine.size(), 1u);
  EXPECT_EQ(mine[0].first, "this thread");
  ASSERT_EQ(other.size(), 1u);
  EXPECT_EQ(other[0].first, "other thread");
}

}  // namespace
}  // namespace tthex
