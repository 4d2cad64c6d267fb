// The hand-fused baseline of the performance study does the toolkit's work: same trajectory of
// the pendulum_sine case (T = 0.15, alpha = 20) at every loop step, Euler and RK4 lookahead.

#include "tools/common/pendulum_sine_benchmark_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace lookahead {
namespace {

// Largest |toolkit - fused| over all loop steps and the three components of z = (x1, x2, u).
double MaxTrajectoryDifference(const PendulumSineBenchmarkCase& c) {
  std::vector<double> fused;
  RunFusedPendulumSine(c, &fused);
  const SimulationResult toolkit = RunToolkitPendulumSine(c, c.dt);
  EXPECT_FALSE(toolkit.diverged);
  EXPECT_EQ(toolkit.sample_count(), static_cast<std::size_t>(c.LoopSteps() + 1));
  EXPECT_EQ(fused.size(), 3 * toolkit.sample_count());
  double difference = 0.0;
  for (std::size_t i = 0; i < toolkit.sample_count() && 3 * i + 2 < fused.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    difference = std::max(difference, std::abs(toolkit.states(row, 0) - fused[3 * i]));
    difference = std::max(difference, std::abs(toolkit.states(row, 1) - fused[3 * i + 1]));
    difference = std::max(difference, std::abs(toolkit.inputs(row, 0) - fused[3 * i + 2]));
  }
  return difference;
}

// The two runs differ only in rounding: the toolkit's lookahead step is (t + T - t) / N per
// call from its grid, the baseline's T / N, a relative difference of a few eps per step; over
// 3500 loop steps of a contracting loop (alpha = 20) with |z| <= 2 that stays far below
// 1e-12 (~4500 eps).
constexpr double kRoundingTolerance = 1e-12;

TEST(PendulumSineBenchmarkCaseTest, FusedEulerBaselineMatchesToolkitTrajectory) {
  PendulumSineBenchmarkCase c;
  c.lookahead = "euler";
  EXPECT_LE(MaxTrajectoryDifference(c), kRoundingTolerance);
}

TEST(PendulumSineBenchmarkCaseTest, FusedRk4BaselineMatchesToolkitTrajectory) {
  PendulumSineBenchmarkCase c;
  c.lookahead = "rk4";
  EXPECT_LE(MaxTrajectoryDifference(c), kRoundingTolerance);
}

// A different case (fewer lookahead steps, another gain) still matches: the baseline follows
// the case's fields rather than hard-coded numbers.
TEST(PendulumSineBenchmarkCaseTest, FusedBaselineFollowsTheCaseParameters) {
  PendulumSineBenchmarkCase c;
  c.T = 0.2;
  c.alpha = 8.0;
  c.lookahead_steps = 20;
  c.t_final = 5.0;
  EXPECT_LE(MaxTrajectoryDifference(c), kRoundingTolerance);
}

TEST(PendulumSineBenchmarkCaseTest, RejectsAnUnknownLookahead) {
  PendulumSineBenchmarkCase c;
  c.lookahead = "midpoint";
  EXPECT_THROW(RunFusedPendulumSine(c), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
