#include "common/progress_reporter.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

TEST(ProgressReporterTest, RateLimitsTightLoopsButShowsFirstAndLast) {
  std::ostringstream out;
  {
    ProgressReporter progress("demo", "cases", 100000, out, std::chrono::seconds(3600));
    for (long long i = 1; i <= 100000; ++i) progress.Update(i);
    // Interval of an hour: only the first update and the final one (i == total) are written.
    EXPECT_EQ(progress.lines_written(), 2);
  }
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("\r[demo] cases 1/100000 (", 0), 0u) << text;
  EXPECT_NE(text.find("\r[demo] cases 100000/100000 ("), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
}

TEST(ProgressReporterTest, PrintsAgainAfterTheInterval) {
  std::ostringstream out;
  ProgressReporter progress("demo", "steps", 10, out, std::chrono::milliseconds(1));
  progress.Advance();
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  progress.Advance();
  EXPECT_EQ(progress.lines_written(), 2);
  EXPECT_EQ(progress.done(), 2);
  progress.Finish();
  EXPECT_EQ(progress.lines_written(), 2) << "final state already shown";
  progress.Finish();
  progress.Update(5);
  const std::string text = out.str();
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
}

TEST(ProgressReporterTest, FinishShowsUnshownFinalState) {
  std::ostringstream out;
  ProgressReporter progress("demo", "cases", 10, out, std::chrono::seconds(3600));
  progress.Update(1);
  progress.Update(4);
  EXPECT_EQ(progress.lines_written(), 1);
  progress.Finish();
  EXPECT_EQ(progress.lines_written(), 2);
  EXPECT_NE(out.str().find("cases 4/10"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace lookahead
