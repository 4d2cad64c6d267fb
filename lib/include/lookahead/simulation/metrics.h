#pragma once
/// @file
/// Tracking metrics of a recorded run (the paper's E = int_5^35 |r - x1| dt, Fig. 5).

#include <array>

#include "lookahead/core/types.h"
#include "lookahead/simulation/simulation_result.h"

namespace lookahead {

/// Metrics of one run. The error is e(t) = |r(t) - y(t)|, the Euclidean norm over components
/// (the absolute value for k = 1).
struct TrackingMetrics {
  /// int_a^b e(t) dt by the trapezoid rule on the recorded grid; where a or b falls between
  /// samples, e there is interpolated linearly (the trapezoid rule on the grid with a and b
  /// added). +inf when the run diverged before b.
  double error_integral = 0.0;
  std::array<double, 2> error_window{};  ///< {a, b}
  /// error_integral / (b - a), the time average of e over the window (+inf as above).
  double mean_abs_error = 0.0;
  /// max over all samples of |y|_inf (the whole run, not only the window).
  double max_abs_output = 0.0;
  Vector final_output;  ///< y at the last sample
  Vector final_state;   ///< x at the last sample
  double peak_abs_input = 0.0;       ///< max over all samples of |u|_inf
  double peak_abs_input_rate = 0.0;  ///< max over all samples of |u'|_inf (NaN rates skipped)
  /// min over the samples of the controller's reciprocal condition number of dg/du (NaN
  /// entries skipped; NaN when there is none).
  double min_reciprocal_condition = 0.0;
  /// The run stopped early (SimulationResult::diverged).
  bool diverged = false;
  double divergence_time = 0.0;  ///< NaN when not diverged
};

/// Computes the metrics of result over window = {a, b}.
/// @throws std::invalid_argument naming error_window unless t_initial <= a < b <= t_final of
///   the run (or a, b not finite), or when the result has no samples.
TrackingMetrics ComputeMetrics(const SimulationResult& result, std::array<double, 2> window);

/// ComputeMetrics, except for a run that stopped before b (it diverged): error_integral and
/// mean_abs_error are taken over [a, t_last], the window up to the last sample, and
/// error_window is {a, t_last}; both are NaN when the run stopped at or before a.
/// @throws as ComputeMetrics.
TrackingMetrics ComputeMetricsUpToDivergence(const SimulationResult& result,
                                             std::array<double, 2> window);

}  // namespace lookahead
