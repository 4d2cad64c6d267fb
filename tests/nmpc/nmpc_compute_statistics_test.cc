// Percentiles by nearest rank, counts of failures and statuses.

#include "lookahead/nmpc/nmpc_compute_statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace lookahead {
namespace {

// 1..100 microseconds in a shuffled order: the p-th percentile by nearest rank is p itself.
TEST(NmpcComputeStatisticsTest, NearestRankPercentilesOfAShuffledRamp) {
  std::vector<NmpcSolveRecord> solves;
  for (int i = 1; i <= 100; ++i) {
    NmpcSolveRecord solve;
    solve.cpu_seconds = 1e-6 * i;
    solve.iterations = i % 7;
    solve.applied = i % 10 != 0;
    solve.budget_exceeded = i % 20 == 0;
    solve.status = solve.applied ? "Solve_Succeeded" : "Maximum_CpuTime_Exceeded";
    solves.push_back(solve);
  }
  std::shuffle(solves.begin(), solves.end(), std::mt19937(5));
  const NmpcComputeStatistics statistics = SummarizeNmpcSolves(solves);
  EXPECT_EQ(statistics.solves, 100);
  EXPECT_NEAR(statistics.median_cpu_us, 50.5, 1e-9);
  EXPECT_NEAR(statistics.p95_cpu_us, 95.0, 1e-9);
  EXPECT_NEAR(statistics.p99_cpu_us, 99.0, 1e-9);
  EXPECT_NEAR(statistics.max_cpu_us, 100.0, 1e-9);
  EXPECT_EQ(statistics.failures, 10);
  EXPECT_EQ(statistics.budget_exceeded, 5);
  EXPECT_EQ(statistics.max_iterations, 6);
  ASSERT_EQ(statistics.statuses.size(), 2u);
  int total = 0;
  for (const auto& [status, count] : statistics.statuses) {
    total += count;
    if (status == "Maximum_CpuTime_Exceeded") {
      EXPECT_EQ(count, 10);
    }
  }
  EXPECT_EQ(total, 100);
}

TEST(NmpcComputeStatisticsTest, NoSolvesGiveZeros) {
  const NmpcComputeStatistics statistics = SummarizeNmpcSolves({});
  EXPECT_EQ(statistics.solves, 0);
  EXPECT_EQ(statistics.max_cpu_us, 0.0);
}

}  // namespace
}  // namespace lookahead
