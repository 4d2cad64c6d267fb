#include "lookahead/simulation/tracking_rmse.h"

#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {

double TrackingRmse(const SimulationResult& result, const std::array<double, 2>& window,
                    Eigen::Index components) {
  const Eigen::Index p = result.outputs.cols();
  if (components > p) {
    ThrowInvalidArgument("tracking RMSE", "components", std::to_string(components),
                         "at most the output dimension " + std::to_string(p));
  }
  const Eigen::Index m = components < 0 ? p : components;
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < result.sample_count(); ++i) {
    if (result.time[i] < window[0] || result.time[i] > window[1]) continue;
    const auto row = static_cast<Eigen::Index>(i);
    sum += (result.references.row(row).head(m) - result.outputs.row(row).head(m)).squaredNorm();
    ++count;
  }
  return count > 0 ? std::sqrt(sum / count) : std::nan("");
}

}  // namespace lookahead
