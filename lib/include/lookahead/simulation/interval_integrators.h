#pragma once
/// @file
/// The loop integrators of a time grid: one for its nominal interval, one for a shorter last
/// interval, each taking a whole number of fixed steps per interval (no sliver steps).

#include <cstdint>
#include <memory>

#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/integrators/integrator_config.h"

namespace lookahead {

/// The loop integrator for intervals of the given length. A fixed-step loop configured by
/// step_size gets step_count = the number of such steps in the interval instead (the nearest
/// integer when the quotient is one up to 64 eps, otherwise its ceiling): the interval ends are
/// differences of times t0 + i * interval whose rounding grows with t, and with a step size the
/// grid would add a sliver step whenever that rounding exceeds its slack.
/// @throws std::invalid_argument as MakeIntegrator.
std::unique_ptr<Integrator> MakeIntervalIntegrator(const IntegratorConfig& loop, double interval);

/// The settings MakeIntervalIntegrator builds from: `loop` with a fixed-step step_size replaced
/// by the step_count of whole steps in `interval` (the rule above); other settings unchanged.
IntegratorConfig IntervalIntegratorConfig(const IntegratorConfig& loop, double interval);

/// The integrators of MakeIntervalIntegrator for the intervals of a grid: For(i) is the one
/// for interval i (the last one's own when it is shorter than the others).
class IntervalIntegrators {
 public:
  /// MakeIntervalIntegrator(loop, grid.step_size()) for every interval, and one of its own for
  /// the last interval when its length differs from the step size by more than 64 eps |t_N| (a
  /// grid by step size over a span that is no whole number of steps).
  /// @param loop the loop integrator's settings (any scheme; fixed-step ones get a whole number
  ///   of steps per interval).
  /// @param grid the sampling grid, read here only (not referenced: it need not outlive this).
  /// @throws std::invalid_argument as MakeIntegrator.
  IntervalIntegrators(const IntegratorConfig& loop, const FixedStepGrid& grid);

  /// The integrator of interval i, [t_i, t_{i+1}]: the last interval's own for i = N - 1 when
  /// it has one, else the nominal one. Not range-checked.
  /// @param interval i, 0 <= i < N (the grid's step count).
  Integrator& For(std::int64_t interval) {
    return (interval + 1 == intervals_ && last_) ? *last_ : *nominal_;
  }

  /// The counters of both, summed.
  IntegratorStatistics statistics() const;

 private:
  std::int64_t intervals_;
  std::unique_ptr<Integrator> nominal_;
  std::unique_ptr<Integrator> last_;
};

}  // namespace lookahead
