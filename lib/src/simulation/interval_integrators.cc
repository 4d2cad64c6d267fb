#include "lookahead/simulation/interval_integrators.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lookahead {

IntegratorConfig IntervalIntegratorConfig(const IntegratorConfig& loop, double interval) {
  IntegratorConfig config = loop;
  if (IsFixedStepIntegratorName(config.name) && config.step_size) {
    const double quotient = interval / *config.step_size;
    const double nearest = std::round(quotient);
    const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, quotient);
    const double count = std::abs(quotient - nearest) <= slack ? nearest : std::ceil(quotient);
    config.step_size.reset();
    config.step_count = static_cast<int>(std::max(1.0, count));
  }
  return config;
}

std::unique_ptr<Integrator> MakeIntervalIntegrator(const IntegratorConfig& loop, double interval) {
  return MakeIntegrator(IntervalIntegratorConfig(loop, interval));
}

IntervalIntegrators::IntervalIntegrators(const IntegratorConfig& loop, const FixedStepGrid& grid)
    : intervals_(grid.step_count()), nominal_(MakeIntervalIntegrator(loop, grid.step_size())) {
  const double last = grid.time(intervals_) - grid.time(intervals_ - 1);
  if (std::abs(last - grid.step_size()) >
      64.0 * std::numeric_limits<double>::epsilon() * std::abs(grid.time(intervals_))) {
    last_ = MakeIntervalIntegrator(loop, last);
  }
}

IntegratorStatistics IntervalIntegrators::statistics() const {
  IntegratorStatistics total = nominal_->statistics();
  if (last_) total += last_->statistics();
  return total;
}

}  // namespace lookahead
