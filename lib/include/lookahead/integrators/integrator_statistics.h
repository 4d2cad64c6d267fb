#pragma once
/// @file
/// Work counters every integrator keeps, accumulated over calls until reset, and the error
/// estimate of the schemes that make one.

#include <cstdint>

namespace lookahead {

/// Work counters of an integrator (Integrator::statistics()), summed over Advance calls.
struct IntegratorStatistics {
  std::int64_t calls = 0;                 ///< Advance calls over a non-empty interval.
  std::int64_t steps = 0;                 ///< accepted steps
  std::int64_t rhs_evaluations = 0;       ///< evaluations of f (sensitivity RHS counted apart)
  std::int64_t sensitivity_rhs_evaluations = 0;  ///< evaluations of the variational RHS
  std::int64_t jacobian_evaluations = 0;  ///< evaluations of df/dx, df/du
  std::int64_t rejected_steps = 0;        ///< steps rejected by error control
  /// reference-mp only: the largest relative max-norm difference of (x, dx/dx0, dx/du) between
  /// its result and its check run over the calls (its error estimate); 0 for other schemes.
  double error_estimate = 0.0;

  /// Adds other's counters to these; error_estimate becomes the larger of the two.
  IntegratorStatistics& operator+=(const IntegratorStatistics& other);
};

}  // namespace lookahead
