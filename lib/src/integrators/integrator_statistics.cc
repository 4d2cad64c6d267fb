#include "lookahead/integrators/integrator_statistics.h"

namespace lookahead {

IntegratorStatistics& IntegratorStatistics::operator+=(const IntegratorStatistics& other) {
  calls += other.calls;
  steps += other.steps;
  rhs_evaluations += other.rhs_evaluations;
  sensitivity_rhs_evaluations += other.sensitivity_rhs_evaluations;
  jacobian_evaluations += other.jacobian_evaluations;
  rejected_steps += other.rejected_steps;
  return *this;
}

}  // namespace lookahead
