// The interruption hook: a poll calls the installed check on its own thread at most once per
// interval, a check that asks to stop makes every later poll (worker threads included) say so,
// and nothing is polled without a check or after its scope ends.

#include "lookahead/core/interruption.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace lookahead {
namespace {

TEST(InterruptionTest, WithoutACheckNothingIsRequested) {
  EXPECT_FALSE(InterruptionRequested());
  EXPECT_NO_THROW(PollInterruption("nothing installed"));
  EXPECT_EQ(CurrentInterruption(), nullptr);
}

TEST(InterruptionTest, TheCheckIsCalledOncePerIntervalAndItsStopSticks) {
  int calls = 0;
  bool stop = false;
  {
    const ScopedInterruptionCheck scope(
        [&] {
          ++calls;
          return stop;
        },
        std::chrono::hours(1));
    for (int i = 0; i < 1000; ++i) EXPECT_FALSE(InterruptionRequested());
    EXPECT_EQ(calls, 0);  // the interval has not passed
  }
  {
    const ScopedInterruptionCheck scope(
        [&] {
          ++calls;
          return stop;
        },
        std::chrono::nanoseconds(0));
    EXPECT_FALSE(InterruptionRequested());
    EXPECT_EQ(calls, 1);
    stop = true;
    EXPECT_TRUE(InterruptionRequested());
    EXPECT_TRUE(scope.stopped());
    stop = false;  // asked once: the call stops, whatever the check says next
    EXPECT_TRUE(InterruptionRequested());
    try {
      PollInterruption("Loop");
      ADD_FAILURE() << "no InterruptedError";
    } catch (const InterruptedError& error) {
      EXPECT_STREQ(error.what(), "Loop: interrupted");
    }
  }
  EXPECT_FALSE(InterruptionRequested());  // the scope has ended
}

TEST(InterruptionTest, AWorkerSeesTheStopButNeverCallsTheCheck) {
  int calls = 0;
  const ScopedInterruptionCheck scope(
      [&] {
        ++calls;
        return true;
      },
      std::chrono::nanoseconds(0));
  bool before = true;
  bool after = false;
  std::thread([&, state = CurrentInterruption()] {
    const ForwardedInterruption forwarded(state);
    before = InterruptionRequested();
  }).join();
  EXPECT_FALSE(before);  // the worker does not run the check
  EXPECT_EQ(calls, 0);
  EXPECT_TRUE(InterruptionRequested());  // the owner does, and it asks to stop
  std::thread([&, state = CurrentInterruption()] {
    const ForwardedInterruption forwarded(state);
    after = InterruptionRequested();
  }).join();
  EXPECT_TRUE(after);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace lookahead
