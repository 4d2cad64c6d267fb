#include "lookahead/simulation/platoon_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {

PlatoonMetrics ComputePlatoonMetrics(const PlatoonResult& result, const PlatoonConfig& config,
                                     std::array<double, 2> window) {
  constexpr const char* kContext = "ComputePlatoonMetrics";
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double a = window[0];
  const double b = window[1];
  if (!std::isfinite(a) || !std::isfinite(b) || !(0.0 <= a) || !(a < b) ||
      !(b <= result.t_final)) {
    ThrowInvalidArgument(kContext, "window", "[" + FormatNumber(a) + ", " + FormatNumber(b) + "]",
                         "0 <= a < b <= t_final = " + FormatNumber(result.t_final));
  }
  if (result.sample_count() == 0) {
    ThrowInvalidArgument(kContext, "result", "no samples", "at least one sample");
  }
  if (result.robot_count != config.robot_count) {
    ThrowInvalidArgument(kContext, "result.robot_count", std::to_string(result.robot_count),
                         "config.robot_count = " + std::to_string(config.robot_count));
  }
  const int n = result.robot_count;
  PlatoonMetrics m;
  m.window = window;
  m.diverged = result.diverged;
  m.divergence_time = result.divergence_time;
  m.final_pair_distances = result.pair_distances.bottomRows(1).transpose();

  // Whole run: collision check over every pair, peaks of |u| and |u'|.
  m.min_pair_distance = kInf;
  m.peak_abs_input = 0.0;
  m.peak_abs_input_rate = 0.0;
  for (std::size_t j = 0; j < result.sample_count(); ++j) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < i; ++k) {
        m.min_pair_distance =
            std::min(m.min_pair_distance, (result.Point(j, i) - result.Point(j, k)).norm());
      }
    }
    const auto row = static_cast<Eigen::Index>(j);
    m.peak_abs_input = std::max(m.peak_abs_input, result.inputs.row(row).cwiseAbs().maxCoeff());
    for (Eigen::Index c = 0; c < result.input_rates.cols(); ++c) {
      const double rate = result.input_rates(row, c);
      if (std::isfinite(rate)) m.peak_abs_input_rate = std::max(m.peak_abs_input_rate, std::abs(rate));
    }
  }

  // The window: a run that stopped before b has no converged values.
  const double t_last = result.time.back();
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, b);
  if (result.diverged || t_last < b - slack) {
    m.spacing_error_max = kInf;
    m.radial_error_max = kInf;
    m.leader_mean_speed = kInf;
    m.leader_speed_error = kInf;
    m.leader_position_error_max = kInf;
    return m;
  }
  double path_length = 0.0;
  double first_time = kInf;
  double last_time = -kInf;
  std::size_t previous = 0;
  bool have_previous = false;
  for (std::size_t j = 0; j < result.sample_count(); ++j) {
    const double t = result.time[j];
    if (t < a - slack || t > b + slack) continue;
    const auto row = static_cast<Eigen::Index>(j);
    if (n > 1) {
      m.spacing_error_max = std::max(
          m.spacing_error_max,
          (result.pair_distances.row(row).array() - config.spacing).abs().maxCoeff());
    }
    m.radial_error_max =
        std::max(m.radial_error_max, result.radial_errors.row(row).cwiseAbs().maxCoeff());
    const Eigen::Vector2d target = result.leader_targets.row(row).transpose();
    m.leader_position_error_max =
        std::max(m.leader_position_error_max, (result.Point(j, 0) - target).norm());
    if (have_previous) path_length += (result.Point(j, 0) - result.Point(previous, 0)).norm();
    first_time = std::min(first_time, t);
    last_time = std::max(last_time, t);
    previous = j;
    have_previous = true;
  }
  // Mean speed over the sampled part of the window (a single sample gives no speed).
  m.leader_mean_speed =
      last_time > first_time ? path_length / (last_time - first_time)
                             : std::numeric_limits<double>::quiet_NaN();
  m.leader_speed_error = std::abs(m.leader_mean_speed - std::abs(config.leader_speed));
  if (n == 1) m.min_pair_distance = kInf;
  return m;
}

}  // namespace lookahead
