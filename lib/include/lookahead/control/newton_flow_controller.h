#pragma once
/// @file
/// The Newton-Raphson flow controller of paper Eq. 15 with the speed-up alpha:
/// u' = alpha(t) (dg/du)^{-1} (r(t + T) - g(u)).

#include <memory>
#include <string>

#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/prediction/predictor.h"

namespace lookahead {

namespace internal {
class NewtonDirectionSolver;
}  // namespace internal

/// Settings of the controller.
struct ControllerConfig {
  /// Which reference value g(u) is matched to.
  enum class ReferencePreview {
    kAhead,    ///< r(t + T), Eq. 15 (default): g(u) estimates y(t + T)
    kCurrent,  ///< r(t), the memoryless law Eq. 4 applied to the lookahead
  };
  GainSchedule gain;  ///< alpha(t), constant 1 by default
  ReferencePreview preview = ReferencePreview::kAhead;
  /// dg/du whose estimated reciprocal condition number is below this (or not finite) is
  /// refused with SingularJacobianError; >= 0.
  double min_reciprocal_condition = 1e-12;
};

/// Parses "t+T" (kAhead) or "t" (kCurrent). @throws std::invalid_argument otherwise.
ControllerConfig::ReferencePreview ParseReferencePreview(const std::string& name);
/// "t+T" or "t".
std::string ReferencePreviewName(ControllerConfig::ReferencePreview preview);

/// Eq. 15 with speed-up. k = 1 divides by dg/du; k > 1 solves with a preallocated partial-pivot
/// LU. Before solving, the reciprocal condition number of dg/du is estimated
/// (PartialPivLU::rcond, an estimate in the 1-norm) and a value below the threshold, zero or not finite
/// throws SingularJacobianError with the time and the estimate.
///
/// Holds scratch (through the predictor too), so it is not thread-safe.
class NewtonFlowController {
 public:
  /// @param predictor computes g and dg/du; referenced: must outlive the controller.
  /// @param reference r(t); referenced: must outlive the controller. Its dimension must equal
  ///   the plant's input dimension k.
  /// @throws std::invalid_argument when the reference has the wrong dimension or
  ///   min_reciprocal_condition is negative or not finite.
  NewtonFlowController(Predictor& predictor, const Reference& reference,
                       ControllerConfig config = {});
  ~NewtonFlowController();
  NewtonFlowController(const NewtonFlowController&) = delete;
  NewtonFlowController& operator=(const NewtonFlowController&) = delete;

  /// Writes u' = alpha(t) (dg/du)^{-1} (r(t + T) - g(u)) at (t, x, u) into u_dot (size k)
  /// (r(t) with ReferencePreview::kCurrent).
  /// @throws SingularJacobianError as described above; what Predictor::Predict throws, except
  ///   that a SolverError of the lookahead is rethrown with time() = t, the loop time of the
  ///   prediction (its message keeps where inside [t, t + T] the lookahead stopped).
  void InputRate(double t, const VectorConstRef& x, const VectorConstRef& u, VectorRef u_dot);

  Predictor& predictor() { return predictor_; }
  const Predictor& predictor() const { return predictor_; }
  const Reference& reference() const { return reference_; }
  const ControllerConfig& config() const { return config_; }
  /// The time at which the reference is read for a prediction made at t.
  double PreviewTime(double t) const;
  /// The last prediction's reciprocal condition estimate of dg/du.
  double last_reciprocal_condition() const;

 private:
  const Prediction& PredictAtLoopTime(double t, const VectorConstRef& x, const VectorConstRef& u);

  Predictor& predictor_;
  const Reference& reference_;
  ControllerConfig config_;
  Vector reference_value_;  // k
  Vector error_;            // k
  std::unique_ptr<internal::NewtonDirectionSolver> solver_;
};

}  // namespace lookahead
