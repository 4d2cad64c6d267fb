#pragma once
/// @file
/// What a platoon run records, one row per controller sample.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/simulation/simulation_result.h"

namespace lookahead {

/// Samples of a platoon run; row j belongs to time[j], robot i (0-based, 0 = leader) owns
/// columns 3i..3i+2 of states and 2i..2i+1 of the two-column quantities.
struct PlatoonResult {
  /// N, the robots (leader included).
  int robot_count = 0;
  double t_final = 0.0;  ///< the configured end (samples may stop early)
  /// The sample times.
  std::vector<double> time;
  Matrix states;       ///< samples x 3N: (px, py, theta) of the robot bodies
  Matrix points;       ///< samples x 2N: the steered points p_i = h(x_i)
  Matrix inputs;       ///< samples x 2N: u_i, the commanded velocity of p_i (held after t_j)
  /// samples x 2N: the reference r_i each controller matched at the sample (previewed: the
  /// leader's circle point at t + T with preview t+T).
  Matrix references;
  Matrix input_rates;  ///< samples x 2N: u_i' at the sample (NaN where not evaluated)
  /// samples x 2: the leader's circle point at the sample time itself (not previewed), the
  /// place the leader should be.
  Matrix leader_targets;
  Matrix pair_distances;  ///< samples x (N - 1): |p_i - p_{i-1}|, i = 1..N-1
  Matrix radial_errors;   ///< samples x N: |p_i - C| - R (signed: < 0 inside the circle)
  /// The run stopped early: a non-finite state or input, the divergence bound, or an error caught.
  bool diverged = false;
  /// How the run ended, as a tracking run says it (SimulationResult::status): kDiverged for the
  /// divergence bound or a non-finite value, RunStatusOfError of an error caught.
  RunStatus status = RunStatus::kCompleted;
  double divergence_time = 0.0;  ///< NaN when not diverged
  std::string divergence_reason;  ///< empty when not diverged
  IntegratorStatistics loop;       ///< summed over the robots' plant integrations
  IntegratorStatistics lookahead;  ///< summed over the robots' predictors

  /// The number of samples.
  std::size_t sample_count() const { return time.size(); }
  /// p_i at sample j.
  Eigen::Vector2d Point(std::size_t sample, int robot) const {
    return points.block<1, 2>(static_cast<Eigen::Index>(sample), 2 * robot).transpose();
  }
  /// u_i at sample j.
  Eigen::Vector2d Input(std::size_t sample, int robot) const {
    return inputs.block<1, 2>(static_cast<Eigen::Index>(sample), 2 * robot).transpose();
  }
};

}  // namespace lookahead
