// The NMPC in the sampled-data loop: the box is never left, failed solves hold the input and
// are counted, the compute statistics describe the solves, bad settings are refused by name.

#include "lookahead/nmpc/nmpc_closed_loop.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "lookahead/control/sinusoid_reference.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

constexpr double kLoopPeriod = 0.1;

IntegratorConfig LoopRk4() {
  IntegratorConfig config;
  config.name = "rk4";
  config.step_count = 4;
  return config;
}

SimulationConfig NmpcLoopConfig() {
  SimulationConfig config;
  config.t_final = 3.0;
  config.output_step = kLoopPeriod;
  config.sample_period = kLoopPeriod;
  config.loop = LoopRk4();
  return config;
}

struct NmpcLoopFixture {
  test::DuffingPlant plant;
  // An amplitude the plant needs |u| of about 2 for: a box of 0.8 must bite.
  SinusoidReference reference{V({0.0}), V({1.2}), 2.0};
  NmpcOptions options;
  NmpcLoopFixture() {
    options.horizon_steps = 10;
    options.output_weight = V({10.0});
    options.input_change_weight = V({0.01});
    // The Gauss-Newton Hessian: L-BFGS takes 30-100 iterations per solve here (about ten
    // times the CPU), and the loop's properties are the same.
    options.hessian = "gauss-newton";
    options.tolerance = 1e-6;
  }
  NmpcSimulationResult Run(const NmpcOptions& settings) {
    NmpcController controller(plant, reference, LoopRk4(), kLoopPeriod, settings);
    return SimulateNmpc(plant, controller, reference, V({0.0, 0.0}), V({0.0}),
                        NmpcLoopConfig());
  }
};

TEST(NmpcClosedLoopTest, BoxIsNeverViolatedAndBites) {
  NmpcLoopFixture fixture;
  const NmpcSimulationResult free = fixture.Run(fixture.options);
  ASSERT_FALSE(free.trajectory.diverged);
  EXPECT_GT(free.trajectory.inputs.cwiseAbs().maxCoeff(), 1.0) << "without the box u leaves it";
  for (const int iterations : {100, 2}) {  // converged, and RTI-like warm-started iterations
    NmpcOptions boxed = fixture.options;
    boxed.input_lower = V({-0.8});
    boxed.input_upper = V({0.8});
    boxed.max_iterations = iterations;
    boxed.accept_iteration_limit = iterations < 100;
    const NmpcSimulationResult run = fixture.Run(boxed);
    ASSERT_FALSE(run.trajectory.diverged);
    EXPECT_LE(run.trajectory.inputs.maxCoeff(), 0.8);
    EXPECT_GE(run.trajectory.inputs.minCoeff(), -0.8);
    EXPECT_GT(run.trajectory.inputs.cwiseAbs().maxCoeff(), 0.79) << "the box is active";
    EXPECT_EQ(run.compute.failures, 0) << run.compute.statuses.front().first;
  }
}

TEST(NmpcClosedLoopTest, FailedSolvesHoldTheInputAndAreCounted) {
  NmpcLoopFixture fixture;
  NmpcOptions starved = fixture.options;
  starved.time_budget = 1e-9;
  const NmpcSimulationResult run = fixture.Run(starved);
  EXPECT_EQ(run.compute.solves, static_cast<int>(run.solves.size()));
  EXPECT_EQ(run.compute.failures, run.compute.solves);
  EXPECT_EQ(run.compute.budget_exceeded, run.compute.solves);
  int statuses = 0;
  for (const auto& [status, count] : run.compute.statuses) statuses += count;
  EXPECT_EQ(statuses, run.compute.solves) << "IPOPT's status of every solve";
  EXPECT_EQ(run.trajectory.inputs.cwiseAbs().maxCoeff(), 0.0) << "u0 held throughout";
}

TEST(NmpcClosedLoopTest, OneSolvePerSampleAndStatisticsOfThem) {
  NmpcLoopFixture fixture;
  const NmpcSimulationResult run = fixture.Run(fixture.options);
  // Samples t_j = j h for j = 0..30, one solve each; every sample recorded (output_step = h).
  EXPECT_EQ(run.solves.size(), 31u);
  EXPECT_EQ(run.trajectory.sample_count(), 31u);
  std::vector<double> micros;
  for (const NmpcSolveRecord& solve : run.solves) micros.push_back(1e6 * solve.cpu_seconds);
  EXPECT_EQ(run.compute.max_cpu_us, *std::max_element(micros.begin(), micros.end()));
  EXPECT_LE(run.compute.median_cpu_us, run.compute.p95_cpu_us);
  EXPECT_LE(run.compute.p95_cpu_us, run.compute.p99_cpu_us);
  EXPECT_LE(run.compute.p99_cpu_us, run.compute.max_cpu_us);
  EXPECT_GT(run.compute.median_cpu_us, 0.0);
  EXPECT_GE(run.compute.mean_iterations, 1.0);
  int held = 0;
  for (const NmpcSolveRecord& solve : run.solves) held += solve.applied ? 0 : 1;
  EXPECT_EQ(run.compute.failures, held);
  EXPECT_LT(held, 3) << "most solves converge";
  // The recorded input of a sample is the solve's u_0, applied from it on.
  EXPECT_NE(run.trajectory.inputs(1, 0), 0.0);
}

TEST(NmpcClosedLoopTest, BadSettingsAreRefusedByName) {
  NmpcLoopFixture fixture;
  NmpcController controller(fixture.plant, fixture.reference, LoopRk4(), kLoopPeriod,
                            fixture.options);
  const auto run = [&](const SimulationConfig& config) {
    SimulateNmpc(fixture.plant, controller, fixture.reference, V({0.0, 0.0}), V({0.0}), config);
  };
  SimulationConfig plain = NmpcLoopConfig();
  plain.sample_period.reset();
  test::ExpectInvalidArgument([&] { run(plain); }, "sample_period = unset");
  SimulationConfig other = NmpcLoopConfig();
  other.sample_period = 0.05;
  test::ExpectInvalidArgument([&] { run(other); }, "sample_period = 0.05");
  SimulationConfig noisy = NmpcLoopConfig();
  noisy.measurement_noise.standard_deviation = 0.1;
  test::ExpectInvalidArgument([&] { run(noisy); }, "measurement_noise.standard_deviation = 0.1");
  SimulationConfig delayed = NmpcLoopConfig();
  delayed.input_delay_samples = 1;
  test::ExpectInvalidArgument([&] { run(delayed); }, "input_delay_samples = 1");
  const test::DuffingPlant another;
  test::ExpectInvalidArgument(
      [&] {
        SimulateNmpc(another, controller, fixture.reference, V({0.0, 0.0}), V({0.0}),
                     NmpcLoopConfig());
      },
      "plant = duffing");
  test::ExpectInvalidArgument(
      [&] {
        SimulateNmpc(fixture.plant, controller, fixture.reference, V({0.0}), V({0.0}),
                     NmpcLoopConfig());
      },
      "x0 size = 1");
}

}  // namespace
}  // namespace lookahead
