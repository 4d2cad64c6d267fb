#pragma once
/// @file
/// The rows of a SimulationResult filled sample by sample: (t, x, u, h(x), r(t)), the input rate
/// and the reciprocal condition of dg/du, with all storage sized once for the largest count.

#include <cstdint>

#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// Records the samples of one closed-loop run into a SimulationResult (the Newton-flow loop of
/// Simulate and the NMPC loop both use it).
class SampleRecorder {
 public:
  /// Sizes the result's time, states, inputs, outputs, references, input rates and reciprocal
  /// conditions for `capacity` samples.
  /// @param plant gives h(x) and the dimensions; referenced, must outlive the recorder.
  /// @param reference gives r(t); referenced, must outlive the recorder.
  /// @param capacity the largest number of samples the run records.
  /// @param result the result to fill; referenced, must outlive the recorder.
  SampleRecorder(const Plant& plant, const Reference& reference, std::int64_t capacity,
                 SimulationResult& result);

  /// Records (t, x, u, h(x), r(t)) with a NaN input rate and reciprocal condition.
  /// @param t the sample's time.
  /// @param x the state, size n.
  /// @param u the input, size k.
  /// @return the sample's row.
  Eigen::Index Record(double t, const VectorConstRef& x, const VectorConstRef& u);

  /// Sets the input rate of a recorded row and the reciprocal condition number of the dg/du it
  /// was solved with.
  /// @param row a row returned by Record.
  /// @param rate the input rate u', size k.
  /// @param reciprocal_condition the reciprocal condition estimate of dg/du.
  void SetInputRate(Eigen::Index row, const VectorConstRef& rate, double reciprocal_condition);

  /// Shrinks every row storage to the samples recorded.
  void Finish();

 private:
  const Plant& plant_;
  const Reference& reference_;
  SimulationResult& result_;
  Vector output_;
  Vector reference_value_;
};

}  // namespace lookahead
