// ComputeMetrics: the trapezoid error integral against closed-form integrals, the other
// metrics, and the window check.

#include "lookahead/simulation/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace lookahead {
namespace {

// A recorded run on [0, t_final] with N intervals: reference r(t) per column, output 0.
SimulationResult SyntheticRun(double t_final, int intervals, int k,
                              const std::function<double(double, int)>& reference) {
  SimulationResult result;
  result.t_initial = 0.0;
  result.t_final = t_final;
  result.states = Matrix::Zero(intervals + 1, 2);
  result.inputs = Matrix::Zero(intervals + 1, k);
  result.outputs = Matrix::Zero(intervals + 1, k);
  result.references = Matrix::Zero(intervals + 1, k);
  result.input_rates = Matrix::Zero(intervals + 1, k);
  for (int i = 0; i <= intervals; ++i) {
    const double t = t_final * i / intervals;
    result.time.push_back(t);
    for (int j = 0; j < k; ++j) result.references(i, j) = reference(t, j);
  }
  result.divergence_time = std::numeric_limits<double>::quiet_NaN();
  return result;
}

// e = |sin t| on [0, pi] (r = sin t, y = 0): int = 2. The composite trapezoid error is
// (b - a) h^2 |e''(xi)| / 12 <= pi h^2 / 12, and it is an underestimate (e concave).
TEST(MetricsTest, TrapezoidIntegralOfSine) {
  const int N = 1000;
  const SimulationResult run =
      SyntheticRun(M_PI, N, 1, [](double t, int) { return std::sin(t); });
  const TrackingMetrics m = ComputeMetrics(run, {0.0, M_PI});
  const double h = M_PI / N;
  const double bound = M_PI * h * h / 12.0;
  EXPECT_LT(std::abs(m.error_integral - 2.0), bound);
  EXPECT_LT(m.error_integral, 2.0);
  // The bound is tight to within a factor 2 (the error is pi h^2 / 12 times a mean of sin).
  EXPECT_GT(2.0 - m.error_integral, 0.5 * bound * 2.0 / M_PI);
  EXPECT_NEAR(m.mean_abs_error, m.error_integral / M_PI, 1e-15);
  EXPECT_FALSE(m.diverged);
}

// A window whose ends fall between samples: e interpolated linearly there, so the trapezoid
// bound holds with the same h (the end pieces are shorter trapezoids). Closed form
// int_0.5^2.5 sin = cos 0.5 - cos 2.5.
TEST(MetricsTest, WindowBetweenSamples) {
  const int N = 997;  // 0.5 and 2.5 are not on the grid
  const SimulationResult run =
      SyntheticRun(M_PI, N, 1, [](double t, int) { return std::sin(t); });
  const TrackingMetrics m = ComputeMetrics(run, {0.5, 2.5});
  const double h = M_PI / N;
  EXPECT_LT(std::abs(m.error_integral - (std::cos(0.5) - std::cos(2.5))), 2.0 * h * h / 12.0);
  EXPECT_EQ(m.error_window[0], 0.5);
  EXPECT_EQ(m.error_window[1], 2.5);
}

// k = 2 uses the Euclidean norm: r = (3 sin t, 4 sin t), y = 0 -> e = 5 sin t, int_0^pi = 10.
TEST(MetricsTest, EuclideanNormForSeveralOutputs) {
  const int N = 1000;
  const SimulationResult run = SyntheticRun(
      M_PI, N, 2, [](double t, int j) { return (j == 0 ? 3.0 : 4.0) * std::sin(t); });
  const TrackingMetrics m = ComputeMetrics(run, {0.0, M_PI});
  const double h = M_PI / N;
  EXPECT_LT(std::abs(m.error_integral - 10.0), 5.0 * M_PI * h * h / 12.0);
}

TEST(MetricsTest, PeaksAndFinalValues) {
  SimulationResult run = SyntheticRun(1.0, 4, 1, [](double, int) { return 1.0; });
  run.outputs.col(0) << 0.0, -3.0, 1.0, 0.5, 0.9;
  run.inputs.col(0) << 0.0, 2.0, -7.0, 1.0, 1.0;
  run.input_rates.col(0) << 40.0, -50.0, 1.0, std::nan(""), 0.0;
  run.states.row(4) << 0.9, 0.1;
  const TrackingMetrics m = ComputeMetrics(run, {0.0, 1.0});
  EXPECT_EQ(m.max_abs_output, 3.0);
  EXPECT_EQ(m.peak_abs_input, 7.0);
  EXPECT_EQ(m.peak_abs_input_rate, 50.0);  // the NaN rate is skipped
  EXPECT_EQ(m.final_output(0), 0.9);
  EXPECT_EQ(m.final_state(0), 0.9);
  EXPECT_EQ(m.final_state(1), 0.1);
  // e = (1, 4, 0, 0.5, 0.1) at spacing 0.25: trapezoid 0.25 (0.5 + 4 + 0 + 0.5 + 0.05) exactly.
  EXPECT_DOUBLE_EQ(m.error_integral, 0.25 * (0.5 + 4.0 + 0.0 + 0.5 + 0.05));
}

// A run that diverged at t = 6 of [0, 10]: the samples stop there. ComputeMetrics has no
// integral over [2, 8] (+inf); up to the divergence it is int_2^6 t dt = 16 exactly (e = t is
// linear, so the trapezoid rule is exact), the mean 16 / 4, the window [2, 6].
TEST(MetricsTest, UpToTheDivergenceTheWindowEndsAtTheLastSample) {
  SimulationResult run = SyntheticRun(10.0, 100, 1, [](double t, int) { return t; });
  const int kept = 61;  // samples at 0, 0.1, ..., 6
  run.time.resize(kept);
  for (Matrix* m : {&run.states, &run.inputs, &run.outputs, &run.references, &run.input_rates}) {
    m->conservativeResize(kept, Eigen::NoChange);
  }
  run.diverged = true;
  run.divergence_time = 6.0;
  EXPECT_TRUE(std::isinf(ComputeMetrics(run, {2.0, 8.0}).error_integral));
  const TrackingMetrics m = ComputeMetricsUpToDivergence(run, {2.0, 8.0});
  EXPECT_NEAR(m.error_integral, 16.0, 1e-12);
  EXPECT_NEAR(m.mean_abs_error, 4.0, 1e-12);
  EXPECT_EQ(m.error_window[1], run.time.back());
  EXPECT_TRUE(m.diverged);
  // Stopped before the window: nothing of it was run.
  EXPECT_TRUE(std::isnan(ComputeMetricsUpToDivergence(run, {7.0, 8.0}).error_integral));
  // A run that covers the window: the same as ComputeMetrics.
  EXPECT_EQ(ComputeMetricsUpToDivergence(run, {1.0, 5.0}).error_integral,
            ComputeMetrics(run, {1.0, 5.0}).error_integral);
}

TEST(MetricsTest, RejectsWindowOutsideTheRun) {
  const SimulationResult run = SyntheticRun(10.0, 100, 1, [](double, int) { return 1.0; });
  for (const std::array<double, 2> window : {std::array<double, 2>{-1.0, 5.0},
                                             std::array<double, 2>{5.0, 11.0},
                                             std::array<double, 2>{6.0, 5.0},
                                             std::array<double, 2>{5.0, 5.0}}) {
    try {
      ComputeMetrics(run, window);
      ADD_FAILURE() << "no throw for [" << window[0] << ", " << window[1] << "]";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("error_window"), std::string::npos)
          << error.what();
    }
  }
}

}  // namespace
}  // namespace lookahead
