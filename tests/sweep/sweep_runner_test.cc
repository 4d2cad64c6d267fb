// The threaded sweep: the same rows whatever the number of threads, failing points as rows,
// and a resumed sweep equal to an uninterrupted one, computing only the missing points.

#include "lookahead/sweep/sweep_runner.h"

#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "io/test_directory.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/sweep/sweep_table.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace lookahead {
namespace {

// The pendulum_sine case at (T, alpha), 3 s: the error integral and the final output.
SweepRow PendulumRow(const SweepPoint& point) {
  ClosedLoopCase c;
  c.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  c.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, M_PI / 6.0), Vector::Constant(1, M_PI / 8.0), 1.0);
  c.predictor.horizon = *point.Find("T")->number;
  c.controller.gain = GainSchedule(*point.Find("alpha")->number);
  c.simulation.t_final = 3.0;
  c.error_window = {0.0, 3.0};
  if (c.predictor.horizon > 0.95) throw std::runtime_error("refused on purpose");
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  SweepRow row;
  row.values = {run.metrics.error_integral, run.metrics.final_output(0)};
  if (run.metrics.diverged) row.status = kSweepDiverged;
  return row;
}

SweepGrid Grid() {
  return SweepGrid({ParseSweepAxis("T=lin:0.1:1:7"), ParseSweepAxis("alpha=1,5,20")},
                   SweepCombination::kProduct);
}

std::string Csv(const SweepResult& result) {
  return SweepCsvText(Grid(), {"error_integral", "final_output"}, result.rows);
}

TEST(SweepRunnerTest, OneThreadOrSeveralGiveTheSameRows) {
  SweepRunOptions one;
  one.threads = 1;
  SweepRunOptions three;
  three.threads = 3;
  std::ostringstream progress;
  three.progress = &progress;
  const SweepResult a = RunSweep(Grid(), 2, PendulumRow, one);
  const SweepResult b = RunSweep(Grid(), 2, PendulumRow, three);
  EXPECT_EQ(Csv(a), Csv(b));
  EXPECT_EQ(a.computed, 21u);
  EXPECT_NE(progress.str().find("21/21 points"), std::string::npos);
  // T = 1 throws: a failed row with the message, the sweep goes on.
  EXPECT_EQ(a.rows[20].status, kSweepFailed);
  EXPECT_EQ(a.rows[20].reason, "refused on purpose");
  EXPECT_TRUE(std::isnan(a.rows[20].values[0]));
  EXPECT_EQ(a.rows[0].status, kSweepOk);
}

// A sweep stopped after some points (their rows in the checkpoint, as a kill leaves it)
// and started again computes only the others and gives the uninterrupted rows.
TEST(SweepRunnerTest, ResumedSweepEqualsUninterruptedAndComputesOnlyTheMissingPoints) {
  testing::ScratchDirectory dir;
  SweepRunOptions options;
  options.threads = 2;
  const SweepResult whole = RunSweep(Grid(), 2, PendulumRow, options);
  options.checkpoint = dir.path() / "checkpoint";
  options.fingerprint = "pendulum test grid";
  {
    SweepCheckpoint partial(*options.checkpoint, options.fingerprint, 2, 21);
    for (std::size_t i : {0u, 5u, 6u, 13u}) partial.Append(whole.rows[i]);
  }
  std::atomic<int> calls{0};
  const SweepResult resumed = RunSweep(Grid(), 2, [&](const SweepPoint& point) {
    ++calls;
    return PendulumRow(point);
  }, options);
  EXPECT_EQ(resumed.resumed, 4u);
  EXPECT_EQ(resumed.computed, 17u);
  EXPECT_EQ(calls.load(), 17);
  EXPECT_EQ(Csv(resumed), Csv(whole));
  options.fingerprint = "another grid";
  EXPECT_THROW(RunSweep(Grid(), 2, PendulumRow, options), SweepCheckpointMismatch);
}

TEST(SweepRunnerTest, AnEvaluatorWithTheWrongNumberOfValuesGivesAFailedRow) {
  const SweepPoint point = Grid().Point(3);
  const SweepRow row = EvaluateSweepPoint([](const SweepPoint&) { return SweepRow{}; }, point, 2);
  EXPECT_EQ(row.index, 3u);
  EXPECT_EQ(row.status, kSweepFailed);
  EXPECT_NE(row.reason.find("0 values instead of 2"), std::string::npos);
  SweepRunOptions bad;
  bad.threads = -1;
  EXPECT_THROW(RunSweep(Grid(), 2, PendulumRow, bad), std::invalid_argument);
}

// Threads asked for are started (at most one per point, and recorded as started) or refused:
// a billion threads were silently two and recorded as a billion.
TEST(SweepRunnerTest, ThreadsAreStartedAsAskedOrRefusedByName) {
  EXPECT_NO_THROW(ValidateSweepThreads(0));
  EXPECT_NO_THROW(ValidateSweepThreads(kMaxSweepThreads));
  for (int threads : {-1, kMaxSweepThreads + 1, 1000000000}) {
    try {
      ValidateSweepThreads(threads);
      ADD_FAILURE() << threads << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("threads = " + std::to_string(threads)),
                std::string::npos)
          << error.what();
    }
  }
  SweepRunOptions many;
  many.threads = 100;  // 21 points: 21 threads
  const SweepResult result = RunSweep(Grid(), 2, PendulumRow, many);
  EXPECT_EQ(result.threads, 21);
  EXPECT_EQ(result.workers.size(), 21u);
  many.threads = 1000000000;
  EXPECT_THROW(RunSweep(Grid(), 2, PendulumRow, many), std::invalid_argument);
}

// Each thread's figures add up to the run: every computed point counted once, busy time within
// the thread's life, and the line names them all.
TEST(SweepRunnerTest, WorkerFiguresAccountForEveryComputedPoint) {
  SweepRunOptions options;
  options.threads = 2;
  const SweepResult result = RunSweep(Grid(), 2, PendulumRow, options);
  ASSERT_EQ(result.workers.size(), 2u);
  std::size_t points = 0;
  for (const SweepWorkerStats& worker : result.workers) {
    points += worker.points;
    EXPECT_GE(worker.busy_seconds, 0.0);
    EXPECT_LE(worker.busy_seconds, worker.end_seconds);
    EXPECT_GT(worker.cpu_seconds, 0.0);
  }
  EXPECT_EQ(points, result.computed);
  const std::string line = SweepWorkersLine("sweep", 0, result.workers);
  EXPECT_EQ(line.rfind("[sweep] rank 0: 2 threads, " + std::to_string(result.workers[0].points) +
                           " + " + std::to_string(result.workers[1].points) + " points, busy ",
                       0),
            0u)
      << line;
  EXPECT_NE(line.find("first idle at "), std::string::npos) << line;
  EXPECT_EQ(SweepWorkersLine("sweep", 0, {}), "");
}

// The default follows the CPUs this thread may run on (what taskset or an MPI binding leaves).
TEST(SweepRunnerTest, DefaultThreadsFollowTheAffinityMask) {
  cpu_set_t saved;
  ASSERT_EQ(sched_getaffinity(0, sizeof(saved), &saved), 0);
  int first = -1;
  for (int cpu = 0; cpu < CPU_SETSIZE && first < 0; ++cpu) {
    if (CPU_ISSET(cpu, &saved)) first = cpu;
  }
  ASSERT_GE(first, 0);
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  const int bound = DefaultSweepThreads();
  ASSERT_EQ(sched_setaffinity(0, sizeof(saved), &saved), 0);
  EXPECT_EQ(bound, 1);
  EXPECT_EQ(DefaultSweepThreads(), CPU_COUNT(&saved));
}

}  // namespace
}  // namespace lookahead
