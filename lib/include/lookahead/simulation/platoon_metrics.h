#pragma once
/// @file
/// Metrics of a platoon run: spacing and radial errors after convergence, the leader's speed,
/// the closest approach of two robots.

#include <array>

#include "lookahead/simulation/platoon_config.h"
#include "lookahead/simulation/platoon_result.h"

namespace lookahead {

/// Window quantities are maxima over the samples with a <= t <= b; +inf when the run stopped
/// (diverged) before b.
struct PlatoonMetrics {
  std::array<double, 2> window{};  ///< {a, b}
  /// max over pairs and window samples of | |p_i - p_{i-1}| - d |; 0 for a single robot.
  double spacing_error_max = 0.0;
  /// max over robots and window samples of | |p_i - C| - R |.
  double radial_error_max = 0.0;
  /// The leader's mean speed over the window: length of the polyline through its sampled
  /// points divided by the window's duration (chords underestimate the arc by a relative
  /// (omega h)^2 / 24, below 1e-5 at the paper's rate).
  double leader_mean_speed = 0.0;
  /// | leader_mean_speed - |leader_speed| |.
  double leader_speed_error = 0.0;
  /// max over window samples of |p_1(t) - r_1(t)|, r_1(t) the leader's circle point at t.
  double leader_position_error_max = 0.0;
  /// min over all samples and pairs (adjacent or not) of |p_i - p_j|: a collision check
  /// (the robots are 3 cm wide); +inf for a single robot.
  double min_pair_distance = 0.0;
  /// The adjacent-pair distances at the last sample (N - 1 entries).
  Vector final_pair_distances;
  double peak_abs_input = 0.0;       ///< max over all samples and robots of |u_i|_inf
  double peak_abs_input_rate = 0.0;  ///< max of |u_i'|_inf (NaN rates skipped)
  /// The run stopped early (PlatoonResult::diverged).
  bool diverged = false;
  double divergence_time = 0.0;  ///< NaN when not diverged
};

/// Computes the metrics of `result` (made with `config`) over window = {a, b}.
/// @throws std::invalid_argument naming window unless 0 <= a < b <= t_final (finite), or when
///   the result has no samples or does not match the config's robot count.
PlatoonMetrics ComputePlatoonMetrics(const PlatoonResult& result, const PlatoonConfig& config,
                                     std::array<double, 2> window);

}  // namespace lookahead
