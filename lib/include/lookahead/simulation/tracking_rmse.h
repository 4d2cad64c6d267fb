#pragma once
/// @file
/// Root-mean-square tracking error of a recorded run over a time window.

#include <array>

#include "lookahead/simulation/simulation_result.h"

namespace lookahead {

/// sqrt(mean over the samples with window[0] <= t <= window[1] of sum_{j < components}
/// (r_j - y_j)^2): the RMSE of the first `components` outputs (components < 0: all of them;
/// the quadrotor's position is components = 3). NaN when no sample lies in the window.
/// @throws std::invalid_argument if components exceeds the output dimension.
double TrackingRmse(const SimulationResult& result, const std::array<double, 2>& window,
                    Eigen::Index components = -1);

}  // namespace lookahead
