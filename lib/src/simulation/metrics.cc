#include "lookahead/simulation/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// e(t_i) = |r(t_i) - y(t_i)|_2.
double SampleError(const SimulationResult& result, Eigen::Index i) {
  return (result.references.row(i) - result.outputs.row(i)).norm();
}

// int_a^b e(t) dt: the trapezoid rule over [a, b] on the grid with a and b inserted; e is
// linear between samples. The samples must cover [a, b].
double ErrorIntegral(const SimulationResult& result, double a, double b) {
  const std::vector<double>& time = result.time;
  double integral = 0.0;
  for (std::size_t i = 0; i + 1 < time.size(); ++i) {
    const double left = std::max(time[i], a);
    const double right = std::min(time[i + 1], b);
    if (!(right > left)) continue;
    const double width = time[i + 1] - time[i];
    const double e0 = SampleError(result, static_cast<Eigen::Index>(i));
    const double e1 = SampleError(result, static_cast<Eigen::Index>(i + 1));
    const double e_left = e0 + (e1 - e0) * ((left - time[i]) / width);
    const double e_right = e0 + (e1 - e0) * ((right - time[i]) / width);
    integral += 0.5 * (right - left) * (e_left + e_right);
  }
  return integral;
}

}  // namespace

TrackingMetrics ComputeMetrics(const SimulationResult& result, std::array<double, 2> window) {
  constexpr const char* kContext = "ComputeMetrics";
  const double a = window[0];
  const double b = window[1];
  const std::string shown = "[" + FormatNumber(a) + ", " + FormatNumber(b) + "]";
  if (!(std::isfinite(a) && std::isfinite(b) && result.t_initial <= a && a < b &&
        b <= result.t_final)) {
    ThrowInvalidArgument(kContext, "error_window", shown,
                         "inside the run [" + FormatNumber(result.t_initial) + ", " +
                             FormatNumber(result.t_final) + "] with a < b");
  }
  if (result.time.empty()) ThrowInvalidArgument(kContext, "result samples", "0", ">= 1");

  TrackingMetrics metrics;
  metrics.error_window = window;
  metrics.diverged = result.diverged;
  metrics.divergence_time = result.divergence_time;
  const auto samples = static_cast<Eigen::Index>(result.time.size());
  metrics.final_output = result.outputs.row(samples - 1).transpose();
  metrics.final_state = result.states.row(samples - 1).transpose();
  metrics.max_abs_output = result.outputs.cwiseAbs().maxCoeff();
  metrics.peak_abs_input = result.inputs.cwiseAbs().maxCoeff();
  double peak_rate = 0.0;
  for (Eigen::Index i = 0; i < result.input_rates.size(); ++i) {
    const double value = std::abs(result.input_rates.data()[i]);
    if (!std::isnan(value)) peak_rate = std::max(peak_rate, value);
  }
  metrics.peak_abs_input_rate = peak_rate;
  metrics.min_reciprocal_condition = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index i = 0; i < result.reciprocal_conditions.size(); ++i) {
    const double value = result.reciprocal_conditions(i);
    if (std::isnan(value)) continue;
    if (!(metrics.min_reciprocal_condition <= value)) metrics.min_reciprocal_condition = value;
  }

  const std::vector<double>& time = result.time;
  if (time.back() < b || time.front() > a) {
    // The samples do not cover the window: the run diverged before b.
    metrics.error_integral = kInfinity;
    metrics.mean_abs_error = kInfinity;
    return metrics;
  }
  metrics.error_integral = ErrorIntegral(result, a, b);
  metrics.mean_abs_error = metrics.error_integral / (b - a);
  return metrics;
}

TrackingMetrics ComputeMetricsUpToDivergence(const SimulationResult& result,
                                             std::array<double, 2> window) {
  TrackingMetrics metrics = ComputeMetrics(result, window);
  const double a = window[0];
  const double last = result.time.back();
  if (!(last < window[1]) || !(result.time.front() <= a)) return metrics;
  // The run stopped inside or before the window: the window ends at its last sample.
  constexpr double kNothingRun = std::numeric_limits<double>::quiet_NaN();
  metrics.error_window = {a, last};
  metrics.error_integral = last > a ? ErrorIntegral(result, a, last) : kNothingRun;
  metrics.mean_abs_error = last > a ? metrics.error_integral / (last - a) : kNothingRun;
  return metrics;
}

}  // namespace lookahead
