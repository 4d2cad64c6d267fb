// Per-step CPU percentiles by nearest rank, and a run's Newton-flow steps replayed one by one.
#include "lookahead/simulation/step_compute_statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace lookahead {
namespace {

// 1..101 microseconds shuffled: the p-th percentile by nearest rank is ceil(101 p).
TEST(StepComputeStatisticsTest, NearestRankOfAShuffledOddRamp) {
  std::vector<double> seconds;
  for (int i = 1; i <= 101; ++i) seconds.push_back(1e-6 * i);
  std::shuffle(seconds.begin(), seconds.end(), std::mt19937(3));
  const StepComputeStatistics statistics = SummarizeStepCpu(seconds);
  EXPECT_EQ(statistics.steps, 101);
  EXPECT_NEAR(statistics.median_cpu_us, 51.0, 1e-9);
  EXPECT_NEAR(statistics.p95_cpu_us, 96.0, 1e-9);   // ceil(95.95)
  EXPECT_NEAR(statistics.p99_cpu_us, 100.0, 1e-9);  // ceil(99.99)
  EXPECT_NEAR(statistics.max_cpu_us, 101.0, 1e-9);
  EXPECT_EQ(SummarizeStepCpu({}).steps, 0);
}

// Every recorded sample of a sampled-data run is one InputRate call, one lookahead each.
TEST(StepComputeStatisticsTest, EveryRecordedControlStepIsTimedOnce) {
  const InvertedPendulumPlant plant;
  const SinusoidReference reference(Vector::Constant(1, std::numbers::pi / 6),
                                    Vector::Constant(1, std::numbers::pi / 8), 1.0);
  PredictorConfig predictor_config;
  predictor_config.horizon = 0.2;
  Predictor predictor(plant, predictor_config);
  ControllerConfig controller_config;
  controller_config.gain = GainSchedule(8.0);
  NewtonFlowController controller(predictor, reference, controller_config);
  SimulationConfig config;
  config.t_final = 1.0;
  config.sample_period = 0.01;
  const SimulationResult result = Simulate(plant, controller, reference, Vector::Zero(2),
                                           Vector::Zero(1), config);
  predictor.ResetLookaheadStatistics();
  const std::vector<double> cpu = TimeControllerSteps(controller, result);
  ASSERT_EQ(cpu.size(), result.sample_count());
  EXPECT_EQ(predictor.lookahead_statistics().calls,
            static_cast<std::int64_t>(result.sample_count()));
  EXPECT_TRUE(std::all_of(cpu.begin(), cpu.end(), [](double s) { return s >= 0.0; }));
  EXPECT_GT(*std::max_element(cpu.begin(), cpu.end()), 0.0);
}

}  // namespace
}  // namespace lookahead
