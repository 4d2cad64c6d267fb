#include "lookahead/control/newton_flow_controller.h"

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "newton_direction_solver.h"

namespace lookahead {

ControllerConfig::ReferencePreview ParseReferencePreview(const std::string& name) {
  if (name == "t+T") return ControllerConfig::ReferencePreview::kAhead;
  if (name == "t") return ControllerConfig::ReferencePreview::kCurrent;
  ThrowInvalidArgument("ControllerConfig", "preview", "\"" + name + "\"", "one of t+T, t");
}

std::string ReferencePreviewName(ControllerConfig::ReferencePreview preview) {
  return preview == ControllerConfig::ReferencePreview::kAhead ? "t+T" : "t";
}

NewtonFlowController::NewtonFlowController(Predictor& predictor, const Reference& reference,
                                           ControllerConfig config)
    : predictor_(predictor), reference_(reference), config_(config) {
  constexpr const char* kContext = "NewtonFlowController";
  const int k = predictor_.plant().input_dimension();
  RequireDimension(kContext, "reference dimension", reference_.dimension(), k);
  RequireNonNegative(kContext, "min_reciprocal_condition", config_.min_reciprocal_condition);
  reference_value_.resize(k);
  error_.resize(k);
  solver_ = std::make_unique<internal::NewtonDirectionSolver>(k, config_.min_reciprocal_condition);
}

NewtonFlowController::~NewtonFlowController() = default;

double NewtonFlowController::PreviewTime(double t) const {
  return config_.preview == ControllerConfig::ReferencePreview::kAhead
             ? t + predictor_.horizon()
             : t;
}

double NewtonFlowController::last_reciprocal_condition() const {
  return solver_->last_reciprocal_condition();
}

namespace {

// A lookahead that fails inside [t, t + T] is the loop's failure at t: the error carries the
// loop time, and its message keeps where the lookahead stopped.
[[noreturn]] void RethrowAtLoopTime(const SolverError& error, double t) {
  throw SolverError(error.scheme(), error.flag_name(), 0, t, error.step(),
                    "in the lookahead from t = " + FormatNumber(t) + ": " + error.what());
}

}  // namespace

const Prediction& NewtonFlowController::PredictAtLoopTime(double t, const VectorConstRef& x,
                                                          const VectorConstRef& u) {
  try {
    return predictor_.Predict(t, x, u, /*with_state_jacobian=*/false);
  } catch (const SolverError& error) {
    RethrowAtLoopTime(error, t);
  }
}

void NewtonFlowController::InputRate(double t, const VectorConstRef& x, const VectorConstRef& u,
                                     VectorRef u_dot) {
  RequireDimension("NewtonFlowController::InputRate", "u_dot", u_dot.size(), error_.size());
  const Prediction& prediction = PredictAtLoopTime(t, x, u);
  reference_.Value(PreviewTime(t), reference_value_);
  error_ = reference_value_ - prediction.g;
  // u' = alpha(t) (dg/du)^{-1} (r - g): solve, then scale.
  solver_->Solve(t, prediction.dg_du, error_, u_dot);
  u_dot *= config_.gain.Value(t);
}

}  // namespace lookahead
