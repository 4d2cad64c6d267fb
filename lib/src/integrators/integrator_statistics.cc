#include "lookahead/integrators/integrator_statistics.h"

#include <algorithm>

namespace lookahead {

IntegratorStatistics& IntegratorStatistics::operator+=(const IntegratorStatistics& other) {
  calls += other.calls;
  steps += other.steps;
  rhs_evaluations += other.rhs_evaluations;
  sensitivity_rhs_evaluations += other.sensitivity_rhs_evaluations;
  jacobian_evaluations += other.jacobian_evaluations;
  rejected_steps += other.rejected_steps;
  error_estimate = std::max(error_estimate, other.error_estimate);
  return *this;
}

}  // namespace lookahead
