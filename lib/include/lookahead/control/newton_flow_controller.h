#pragma once
/// @file
/// The Newton-Raphson flow controller of paper Eq. 15 with the speed-up alpha:
/// u' = alpha(t) (dg/du)^{-1} (r(t + T) - g(u)), and its variants (the feed-forward law,
/// regularised Newton steps, input limits by an integral control barrier function).

#include <memory>
#include <string>
#include <vector>

#include "lookahead/control/control_law.h"
#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/input_limits.h"
#include "lookahead/control/newton_step.h"
#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/prediction/predictor.h"

namespace lookahead {

namespace internal {
class NewtonDirectionSolver;
}  // namespace internal
class IntegralBarrierFilter;

/// Settings of the controller.
struct ControllerConfig {
  /// Which reference value g(u) is matched to.
  enum class ReferencePreview {
    kAhead,    ///< r(t + T), Eq. 15 (default): g(u) estimates y(t + T)
    kCurrent,  ///< r(t), the memoryless law Eq. 4 applied to the lookahead
  };
  GainSchedule gain;  ///< alpha(t), constant 1 by default
  /// Which reference value g(u) is matched to (default r(t + T)).
  ReferencePreview preview = ReferencePreview::kAhead;
  /// dg/du whose estimated reciprocal condition number is below this (or not finite) is
  /// refused with SingularJacobianError; >= 0. Read by the LU step only.
  double min_reciprocal_condition = 1e-12;
  /// The flow law (default: the paper's Eq. 15).
  ControlLaw law = ControlLaw::kPaper;
  /// How the Newton direction is solved (default: LU, the paper's).
  NewtonStepConfig newton;
  /// Input limits kept by the integral control barrier function filter (default: none).
  InputLimits input_limits;
};

/// Checks min_reciprocal_condition, the Newton step settings and the input limits against k.
/// @throws std::invalid_argument naming the field.
void ValidateControllerConfig(const ControllerConfig& config, int input_dimension);

/// Parses "t+T" (kAhead) or "t" (kCurrent). @throws std::invalid_argument otherwise.
ControllerConfig::ReferencePreview ParseReferencePreview(const std::string& name);

/// The preview names, from the one table ParseReferencePreview and ReferencePreviewName read:
/// "t+T", "t".
const std::vector<std::string>& ReferencePreviewNames();
/// "t+T" or "t".
std::string ReferencePreviewName(ControllerConfig::ReferencePreview preview);

/// Eq. 15 with speed-up. k = 1 divides by dg/du; k > 1 solves with a preallocated partial-pivot
/// LU. Before solving, the reciprocal condition number of dg/du is estimated
/// (PartialPivLU::rcond, an estimate in the 1-norm) and a value below the threshold, zero or not finite
/// throws SingularJacobianError with the time and the estimate.
///
/// Variants (ControllerConfig), with e = r(t + T) - g, G_u = dg/du, G_x = dg/dx:
/// - law kFeedforward: u' = G_u^{-1} (alpha e + r'(t + T) - G_x f(x, u)) (predictions with
///   dg/dx; r' from Reference::Derivative), so that e' = -alpha e in continuous time;
/// - newton kDamped / kPseudoInverse: G_u^{-1} replaced by the damped least-squares or the
///   cut-off pseudo-inverse (NewtonStepConfig), which never refuse a finite G_u; the
///   reciprocal condition number s_min / s_max is recorded;
/// - input_limits: the rate above (the nominal phi) replaced by IntegralBarrierFilter's closest
///   rate keeping dc_i/du u' + dc_i/dx f >= -gamma c_i.
/// The defaults run the paper's arithmetic unchanged.
///
/// Holds scratch (through the predictor too), so it is not thread-safe.
class NewtonFlowController {
 public:
  /// @param predictor computes g and dg/du; referenced: must outlive the controller.
  /// @param reference r(t); referenced: must outlive the controller. Its dimension must equal
  ///   the plant's input dimension k.
  /// @throws std::invalid_argument when the reference has the wrong dimension or the config is
  ///   refused by ValidateControllerConfig.
  /// @param config gain, preview, law, Newton step and input limits (ValidateControllerConfig).
  NewtonFlowController(Predictor& predictor, const Reference& reference,
                       ControllerConfig config = {});
  ~NewtonFlowController();
  NewtonFlowController(const NewtonFlowController&) = delete;
  NewtonFlowController& operator=(const NewtonFlowController&) = delete;

  /// Writes u' = alpha(t) (dg/du)^{-1} (r(t + T) - g(u)) at (t, x, u) into u_dot (size k)
  /// (r(t) with ReferencePreview::kCurrent), or the configured variant of it.
  /// @throws SingularJacobianError as described above; what Predictor::Predict throws, except
  ///   that a SolverError of the lookahead is rethrown with time() = t, the loop time of the
  ///   prediction (its message keeps where inside [t, t + T] the lookahead stopped).
  void InputRate(double t, const VectorConstRef& x, const VectorConstRef& u, VectorRef u_dot);

  /// The predictor it was built with.
  Predictor& predictor() { return predictor_; }
  /// The predictor it was built with.
  const Predictor& predictor() const { return predictor_; }
  /// The reference r(t) tracked.
  const Reference& reference() const { return reference_; }
  /// The settings it was built with.
  const ControllerConfig& config() const { return config_; }
  /// The time at which the reference is read for a prediction made at t.
  double PreviewTime(double t) const;
  /// The last prediction's reciprocal condition estimate of dg/du.
  double last_reciprocal_condition() const;

 private:
  const Prediction& PredictAtLoopTime(double t, const VectorConstRef& x, const VectorConstRef& u,
                                      bool with_state_jacobian);
  // The feed-forward right-hand side alpha e + r'(t + T) - G_x f into rhs_ (f_ evaluated).
  void FeedforwardRightHandSide(double t, const VectorConstRef& x, const VectorConstRef& u,
                                const Prediction& prediction);

  Predictor& predictor_;
  const Reference& reference_;
  ControllerConfig config_;
  Vector reference_value_;  // k
  Vector error_;            // k
  Vector reference_rate_;   // k, feed-forward
  Vector rhs_;              // k, feed-forward
  Vector f_;                // n, f(x, u) for the feed-forward law and state constraints
  std::unique_ptr<internal::NewtonDirectionSolver> solver_;
  std::unique_ptr<IntegralBarrierFilter> barrier_;  // null without input limits
};

}  // namespace lookahead
